// MCU driver (CardS12; session rescue_drivers/mcu_host.h, protocol doc/mcu_protocol.md). Sensor frames become
// rescue_msgs/WheelEncoders on "wheel_encoders" (Zerg) and rescue_msgs/McuState on "mcu_state", stamped through the
// MCU's microsecond clock synchronised to ROS time. Commands go out at ~command_rate: the side speeds of the latest
// "cmd_vel" (zero once it is older than ~cmd_vel_timeout), the Lurker's relays from "lurker_cmd", the laser tilt from
// "laser_tilt" (std_msgs/Float64, rad), and a tag release on the "deploy_tag" service (rescue_msgs/DeployTag; the
// UID of the dropped tag is the RFID reader's to read). The MCU's watchdog stops every motor when the commands stop
// arriving; the driver reports a trip (log, diagnostics, McuState.watchdog_tripped) once the robot was being driven,
// and re-arms the motors from rest once commands flow again. The flippers' and the laser tilt's angles also go out as
// sensor_msgs/JointState on "joint_states" (the URDF's joint names) for robot_state_publisher. A silent or vanished MCU
// is reopened with back-off.
#include <cmath>
#include <limits>
#include <memory>

#include <geometry_msgs/Twist.h>
#include <sensor_msgs/JointState.h>
#include <pluginlib/class_list_macros.hpp>
#include <std_msgs/Float64.h>

#include <rescue_msgs/DeployTag.h>
#include <rescue_msgs/LurkerCommand.h>
#include <rescue_msgs/McuState.h>
#include <rescue_msgs/WheelEncoders.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_drivers/mcu_host.h"
#include "rescue_drivers/node_options.h"
#include "serial_driver.h"

namespace rescue_drivers {

class McuNodelet : public SerialDriverNodelet {
 public:
  ~McuNodelet() override { stopDevice(); }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, mcuParameters());
    frame_ = rescue_common::prefixedFrame(rescue_common::tfPrefix(pnh, nh.getNamespace()), o_.frame_id);
    session_.reset(new mcu::HostSession(
        o_.mcu,
        [this](const mcu::SensorFrame& s, double stamp, const std::array<double, 4>& speed) {
          publish(s, stamp, speed);
        },
        [this](mcu::Event e) { onEvent(e); }));
    if (!session_->lurker()) enc_pub_ = nh.advertise<rescue_msgs::WheelEncoders>("wheel_encoders", 100);
    state_pub_ = nh.advertise<rescue_msgs::McuState>("mcu_state", 20);
    joints_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 20);
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &McuNodelet::onCmdVel, this);
    if (session_->lurker()) lurker_sub_ = nh.subscribe("lurker_cmd", 10, &McuNodelet::onLurker, this);
    tilt_sub_ = nh.subscribe("laser_tilt", 10, &McuNodelet::onTilt, this);
    release_srv_ = nh.advertiseService("deploy_tag", &McuNodelet::onRelease, this);
    setupDiagnostics(
        nh, pnh, "mcu " + o_.serial.port, "mcu",
        [this](diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) { diagnose(st, dev); });
    o_.serial.silence_on_host_clock = o_.mcu.device_clock_is_ros_time;  // an emulated MCU: silence in sim time
    startDevice("mcu", o_.serial, *session_);
  }

 private:
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& m) {
    if (!session_->setTwist(m->linear.x, m->angular.z)) NODELET_WARN_THROTTLE(5.0, "mcu: non-finite cmd_vel ignored");
  }
  void onLurker(const rescue_msgs::LurkerCommand::ConstPtr& m) {
    session_->setRelays(m->left_track, m->right_track, m->front_flipper, m->rear_flipper);
  }
  void onTilt(const std_msgs::Float64::ConstPtr& m) {
    if (!session_->setServo(m->data)) NODELET_WARN_THROTTLE(5.0, "mcu: non-finite laser_tilt ignored");
  }
  bool onRelease(rescue_msgs::DeployTag::Request&, rescue_msgs::DeployTag::Response& res) {
    // The releaser cannot know the UID: the RFID reader reads the tag as it lands.
    const mcu::HostSession::Release r = session_->release();
    res.success = r.success;
    res.remaining = static_cast<uint16_t>(r.remaining);
    res.message = r.message;
    return true;
  }

  void onEvent(mcu::Event e) {
    const mcu::HostStats s = session_->stats();
    if (e == mcu::Event::WATCHDOG_TRIPPED)
      NODELET_ERROR(
          "mcu: the MCU's watchdog stopped the motors (no command for %u ms)%s", s.ident.watchdog_ms,
          o_.mcu.rearm_after_trip ? "; re-arming from rest" : "; ~rearm_after_trip is off: motors stay stopped");
    else
      NODELET_WARN("mcu: command_rate %.1f Hz is too slow for the MCU's %u ms watchdog", o_.mcu.command_rate,
                   s.ident.watchdog_ms);
  }

  void publish(const mcu::SensorFrame& s, double stamp_s, const std::array<double, 4>& speed) {
    const ros::Time stamp(stamp_s);
    const mcu::HostStats hs = session_->stats();
    if (enc_pub_) {
      rescue_msgs::WheelEncodersPtr m(new rescue_msgs::WheelEncoders);
      m->header.stamp = stamp;
      m->header.frame_id = frame_;
      m->ticks_per_meter = hs.ident.ticks_per_meter;
      for (int w = 0; w < 4; ++w) {
        m->ticks[w] = s.ticks[w];
        m->wheel_stamps[w] = stamp;
        m->velocity[w] = speed[w];
      }
      enc_pub_.publish(m);
    }
    rescue_msgs::McuStatePtr st(new rescue_msgs::McuState);
    st->header.stamp = stamp;
    st->header.frame_id = frame_;
    st->battery_voltage = 1e-3f * s.battery_mv;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    st->front_flipper_angle = s.front_flipper_mrad == mcu::kAbsent ? nan : 1e-3f * s.front_flipper_mrad;
    st->rear_flipper_angle = s.rear_flipper_mrad == mcu::kAbsent ? nan : 1e-3f * s.rear_flipper_mrad;
    for (int k = 0; k < 4; ++k) st->touch_bits[k] = s.touch[k];
    st->laser_tilt_angle = 1e-3f * s.servo_mrad;
    st->tags_remaining = s.tags_remaining;
    st->motors_enabled = s.flags & mcu::MOTORS_ENABLED;
    st->watchdog_tripped = s.flags & mcu::WATCHDOG_TRIPPED;
    st->frames_dropped = static_cast<uint32_t>(hs.parser.bad_crc + hs.parser.bad_length + hs.undecodable);
    state_pub_.publish(st);
    // The movable joints for robot_state_publisher (base_link -> flippers, laser_tilt).
    sensor_msgs::JointStatePtr js(new sensor_msgs::JointState);
    js->header.stamp = stamp;
    auto joint = [&](const std::string& name, float angle) {
      if (name.empty() || !std::isfinite(angle)) return;
      js->name.push_back(name);
      js->position.push_back(angle);
    };
    joint(o_.front_flipper_joint, st->front_flipper_angle);
    joint(o_.rear_flipper_joint, st->rear_flipper_angle);
    joint(o_.laser_tilt_joint, st->laser_tilt_angle);
    if (!js->name.empty()) joints_pub_.publish(js);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st, const SerialDeviceStatus& dev) {
    const mcu::HostStats s = session_->stats();
    using S = diagnostic_msgs::DiagnosticStatus;
    if (dev.connected) {
      if (s.have_frame && s.estop)
        st.summary(S::ERROR, "e-stop pressed: motors held");
      else if (s.tripped)
        st.summary(S::ERROR, "watchdog tripped: motors stopped");
      else if (!s.motors_enabled)
        st.summary(S::WARN, "motors held");
      else if (s.battery_v < o_.battery_low)
        st.summary(S::WARN, "battery low");
      else if (s.parser.bad_crc + s.parser.bad_length + s.undecodable > 0)
        st.summary(S::WARN, "running; corrupt frames dropped");
      else
        st.summary(S::OK, "running");
    }
    st.add("robot", o_.mcu.robot);
    st.add("battery (V)", s.battery_v);
    st.add("sensor frames", s.frames);
    st.add("sensor frames lost (sequence gaps)", s.lost_frames);
    st.add("sensor frames dropped: no ROS time yet", s.no_clock);
    st.add("frames dropped: bad CRC", s.parser.bad_crc);
    st.add("frames dropped: bad length", s.parser.bad_length);
    st.add("frames dropped: undecodable", s.undecodable);
    st.add("commands refused by the MCU", s.device_errors);
    st.add("commands ignored (non-finite)", s.bad_commands);
    st.add("watchdog (ms)", s.ident.watchdog_ms);  // the MCU's own, from its handshake
    st.add("watchdog trips", s.trips);
    st.add("re-arm attempts", s.rearms);
    st.add("last device error", s.last_error);
  }

  McuNodeOptions o_;
  std::string frame_;
  std::unique_ptr<mcu::HostSession> session_;
  ros::Publisher enc_pub_, state_pub_, joints_pub_;
  ros::Subscriber cmd_sub_, lurker_sub_, tilt_sub_;
  ros::ServiceServer release_srv_;
};

}  // namespace rescue_drivers

PLUGINLIB_EXPORT_CLASS(rescue_drivers::McuNodelet, nodelet::Nodelet)
