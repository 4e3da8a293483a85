// A generic robot's sensors into the stack's conventions: sensor_msgs/LaserScan on "scan_in" -> "scan",
// sensor_msgs/Imu on "imu_in" -> "imu/data", rescue_msgs/RfidDetection on "rfid_in" -> "rfid/detections", each with
// its frame_id under the agent's prefix (a robot's "laser" becomes "<agent>/laser", a frame its URDF gives under the
// same prefix through rescue_description's robot_state_publisher) and, for tag reads, the agent's name. The robot's
// own tf tree (its drivers' odom -> base_link) stays as it is: the stack lives in the agent's prefixed frames.
// A message with an empty frame_id takes ~default_frame_<kind>; a scan whose geometry is unusable is dropped.
#include <cmath>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>

#include <rescue_msgs/RfidDetection.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_slam/node_options.h"

namespace rescue_slam {

class SensorRelayNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, sensorRelayParameters());
    prefix_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("scan", 20);
    scan_sub_ = nh.subscribe("scan_in", 20, &SensorRelayNodelet::onScan, this);
    if (o_.imu) {
      imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu/data", 200);
      imu_sub_ = nh.subscribe("imu_in", 200, &SensorRelayNodelet::onImu, this);
    }
    if (o_.rfid) {
      rfid_pub_ = nh.advertise<rescue_msgs::RfidDetection>("rfid/detections", 100);
      rfid_sub_ = nh.subscribe("rfid_in", 100, &SensorRelayNodelet::onRfid, this);
    }
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix_.empty() ? "sensor_relay" : prefix_);
    diagnostics_->add("sensor relay", this, &SensorRelayNodelet::diagnose);
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    NODELET_INFO("sensor_relay: %s%s%s into frames %s/...", scan_sub_.getTopic().c_str(),
                 o_.imu ? (", " + imu_sub_.getTopic()).c_str() : "",
                 o_.rfid ? (", " + rfid_sub_.getTopic()).c_str() : "", prefix_.c_str());
  }

 private:
  std::string frame(const std::string& in, const std::string& fallback) const {
    std::string f = in.empty() ? fallback : in;
    while (!f.empty() && f.front() == '/') f.erase(0, 1);
    // Already under the agent's prefix (a driver that knows its namespace): unchanged.
    if (!prefix_.empty() && f.compare(0, prefix_.size() + 1, prefix_ + "/") == 0) return f;
    return rescue_common::prefixedFrame(prefix_, f);
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(m->angle_min) || !std::isfinite(m->angle_increment) || m->angle_increment == 0.0f ||
        m->ranges.empty() || !(m->range_max > m->range_min)) {
      ++bad_scans_;
      NODELET_WARN_THROTTLE(5.0, "sensor_relay: dropped a scan with unusable geometry (%lu so far)", bad_scans_);
      return;
    }
    sensor_msgs::LaserScanPtr out(new sensor_msgs::LaserScan(*m));
    out->header.frame_id = frame(m->header.frame_id, o_.default_frame_scan);
    scan_pub_.publish(out);
    ++scans_;
  }

  void onImu(const sensor_msgs::Imu::ConstPtr& m) {
    sensor_msgs::ImuPtr out(new sensor_msgs::Imu(*m));
    out->header.frame_id = frame(m->header.frame_id, o_.default_frame_imu);
    imu_pub_.publish(out);
    std::lock_guard<std::mutex> lock(mutex_);
    ++imus_;
  }

  void onRfid(const rescue_msgs::RfidDetection::ConstPtr& m) {
    rescue_msgs::RfidDetectionPtr out(new rescue_msgs::RfidDetection(*m));
    out->header.frame_id = frame(m->header.frame_id, o_.default_frame_rfid);
    out->agent = prefix_;
    rfid_pub_.publish(out);
    std::lock_guard<std::mutex> lock(mutex_);
    ++tags_;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    using S = diagnostic_msgs::DiagnosticStatus;
    if (scans_ == 0)
      stat.summary(S::ERROR, "no laser scan on " + scan_sub_.getTopic());
    else if (bad_scans_ > 0)
      stat.summary(S::WARN, "some scans dropped");
    else
      stat.summary(S::OK, "relaying");
    stat.add("scans", scans_);
    stat.add("scans dropped", bad_scans_);
    stat.add("IMU samples", imus_);
    stat.add("tag reads", tags_);
  }

  SensorRelayNodeOptions o_;
  std::string prefix_;
  std::mutex mutex_;
  unsigned long scans_ = 0, bad_scans_ = 0, imus_ = 0, tags_ = 0;
  ros::Publisher scan_pub_, imu_pub_, rfid_pub_;
  ros::Subscriber scan_sub_, imu_sub_, rfid_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::SensorRelayNodelet, nodelet::Nodelet)
