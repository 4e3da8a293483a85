// Xsens MTi/MTx/MTi-600 driver (Xbus; session rescue_drivers/xbus_host.h): the device configured for ~message_format
// (MTData2 of newer devices, or the legacy MTData of the thesis's MTi/MTx) at ~rate, an optional filter profile
// (~filter_profile: the device's scenario id, e.g. one with magnetic-disturbance adaptation, AMD, indoors); its
// samples as sensor_msgs/Imu on "imu/data" (orientation covariance from the datasheet: roll/pitch 0.5 deg, yaw 1 deg)
// and sensor_msgs/MagneticField on "imu/mag". Frames with a bad checksum are dropped and counted; a device that stops
// sending or disappears is reopened with back-off.
#include <cmath>
#include <memory>

#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/node_options.h"
#include "rescue_drivers/xbus_host.h"
#include "serial_driver.h"

namespace rescue_drivers {

class XsensNodelet : public SerialDriverNodelet {
 public:
  ~XsensNodelet() override { stopDevice(); }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, xsensParameters());
    frame_ = rescue_common::prefixedFrame(rescue_common::tfPrefix(pnh, nh.getNamespace()), o_.frame_id);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu/data", 100);
    mag_pub_ = nh.advertise<sensor_msgs::MagneticField>("imu/mag", 100);
    session_.reset(new xbus::HostSession(o_.xbus, [this](const xbus::Sample& s, double stamp) { publish(s, stamp); }));
    setupDiagnostics(
        nh, pnh, "xsens " + o_.serial.port, "device",
        [this](diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) { diagnose(st, dev); });
    o_.serial.silence_on_host_clock = o_.xbus.device_clock_is_ros_time;  // an emulated device: silence in sim time
    startDevice("xsens", o_.serial, *session_);
  }

 private:
  void publish(const xbus::Sample& s, double stamp) {
    sensor_msgs::ImuPtr imu(new sensor_msgs::Imu);
    imu->header.stamp = ros::Time(stamp);
    imu->header.frame_id = frame_;
    imu->orientation.w = s.quaternion[0];
    imu->orientation.x = s.quaternion[1];
    imu->orientation.y = s.quaternion[2];
    imu->orientation.z = s.quaternion[3];
    const double rp = o_.sigma_roll_pitch_deg * M_PI / 180.0, yw = o_.sigma_yaw_deg * M_PI / 180.0;
    imu->orientation_covariance = {rp * rp, 0, 0, 0, rp * rp, 0, 0, 0, yw * yw};
    if (s.has_rate_of_turn) {
      imu->angular_velocity.x = s.rate_of_turn[0], imu->angular_velocity.y = s.rate_of_turn[1],
      imu->angular_velocity.z = s.rate_of_turn[2];
    } else {
      imu->angular_velocity_covariance[0] = -1;  // not provided (REP 145)
    }
    if (s.has_acceleration) {
      imu->linear_acceleration.x = s.acceleration[0], imu->linear_acceleration.y = s.acceleration[1],
      imu->linear_acceleration.z = s.acceleration[2];
    } else {
      imu->linear_acceleration_covariance[0] = -1;
    }
    imu_pub_.publish(imu);
    if (s.has_magnetic) {
      sensor_msgs::MagneticFieldPtr mag(new sensor_msgs::MagneticField);
      mag->header = imu->header;
      // The device reports the field normalised to the local field at calibration (a.u.), not in tesla.
      mag->magnetic_field.x = s.magnetic[0], mag->magnetic_field.y = s.magnetic[1],
      mag->magnetic_field.z = s.magnetic[2];
      mag_pub_.publish(mag);
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) {
    const xbus::HostStats s = session_->stats();
    if (dev.connected) {
      if (s.parser.bad_checksum + s.bad_samples > 0)
        st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "measuring; corrupt frames dropped");
      else
        st.summary(diagnostic_msgs::DiagnosticStatus::OK, "measuring");
    }
    st.add("message format", o_.xbus.message_format);
    st.add("samples published", s.samples);
    st.add("samples dropped: no ROS time yet", s.no_clock);
    st.add("samples lost (packet counter gaps)", s.lost_samples);
    st.add("frames dropped: bad checksum", s.parser.bad_checksum);
    st.add("samples dropped: undecodable", s.bad_samples);
    st.add("device errors", s.device_errors);
    st.add("last device error", s.last_error);
  }

  XsensNodeOptions o_;
  std::string frame_;
  std::unique_ptr<xbus::HostSession> session_;
  ros::Publisher imu_pub_, mag_pub_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::XsensNodelet, nodelet::Nodelet)
