#include "rescue_drivers/node_options.h"

namespace rescue_drivers {

namespace {
template <class O>
void addSerial(rescue_common::ParameterSet<O>& p, SerialDeviceOptions O::*serial) {
  p.add("port", serial, &SerialDeviceOptions::port);
  p.add("baud", serial, &SerialDeviceOptions::baud).range(300, 4000000).unit("baud");
  p.add("reconnect_min", serial, &SerialDeviceOptions::reconnect_min).positive().unit("s");
  p.add("reconnect_max", serial, &SerialDeviceOptions::reconnect_max).positive().unit("s");
}
}  // namespace

rescue_common::ParameterSet<HokuyoNodeOptions> hokuyoParameters() {
  using O = HokuyoNodeOptions;
  using H = scip2::HostOptions;
  rescue_common::ParameterSet<O> p("hokuyo");
  addSerial(p, &O::serial);
  p.add("scan_mode", &O::scan_mode).oneOf({"continuous", "polled"});
  p.add("poll_rate", &O::scip, &H::poll_rate).positive().unit("Hz");
  p.add("cluster", &O::scip, &H::cluster).range(1, 99).unit("steps");
  p.add("frame_id", &O::frame_id);
  p.add("scan_timeout", &O::scip, &H::scan_timeout).positive().unit("s");
  p.add("time_sync_window", &O::scip, &H::time_sync_window).min(1).unit("scans");
  p.add("device_clock_is_ros_time", &O::scip, &H::device_clock_is_ros_time);
  return p;
}

rescue_common::ParameterSet<XsensNodeOptions> xsensParameters() {
  using O = XsensNodeOptions;
  using X = xbus::HostOptions;
  rescue_common::ParameterSet<O> p("xsens");
  addSerial(p, &O::serial);
  p.add("message_format", &O::xbus, &X::message_format).oneOf({"mtdata2", "mtdata_quaternion", "mtdata_euler"});
  p.add("rate", &O::xbus, &X::rate).range(1, 400).unit("Hz");
  p.add("filter_profile", &O::xbus, &X::filter_profile).range(0, 65535);
  p.add("data_timeout", &O::xbus, &X::data_timeout).positive().unit("s");
  p.add("sigma_roll_pitch_deg", &O::sigma_roll_pitch_deg).min(0.0).unit("deg");
  p.add("sigma_yaw_deg", &O::sigma_yaw_deg).min(0.0).unit("deg");
  p.add("time_sync_window", &O::xbus, &X::time_sync_window).min(1).unit("samples");
  p.add("device_clock_is_ros_time", &O::xbus, &X::device_clock_is_ros_time);
  p.add("frame_id", &O::frame_id);
  return p;
}

rescue_common::ParameterSet<RfidReaderNodeOptions> rfidReaderParameters() {
  using O = RfidReaderNodeOptions;
  using R = iso15693::ReaderOptions;
  rescue_common::ParameterSet<O> p("rfid_reader");
  addSerial(p, &O::serial);
  p.add("inventory_rate", &O::reader, &R::inventory_rate).positive().unit("Hz");
  p.add("reply_timeout", &O::reader, &R::reply_timeout).positive().unit("s");
  p.add("retries", &O::reader, &R::retries).range(0, 10);
  p.add("service_timeout", &O::reader, &R::service_timeout).positive().unit("s");
  p.add("memory_bytes", &O::reader, &R::memory_bytes).range(4, 65536).unit("bytes");
  p.add("odom_frame", &O::odom_frame);
  p.add("base_frame", &O::base_frame);
  return p;
}

rescue_common::ParameterSet<McuNodeOptions> mcuParameters() {
  using O = McuNodeOptions;
  using M = mcu::HostOptions;
  rescue_common::ParameterSet<O> p("mcu");
  addSerial(p, &O::serial);
  p.add("robot", &O::mcu, &M::robot).oneOf({"zerg", "lurker"});
  p.add("command_rate", &O::mcu, &M::command_rate).positive().unit("Hz");
  p.add("cmd_vel_timeout", &O::mcu, &M::cmd_vel_timeout).positive().unit("s");
  p.add("track_width", &O::mcu, &M::track_width).positive().unit("m");
  p.add("max_speed", &O::mcu, &M::max_speed).positive().unit("m/s");
  p.add("data_timeout", &O::mcu, &M::data_timeout).positive().unit("s");
  p.add("release_timeout", &O::mcu, &M::release_timeout).positive().unit("s");
  p.add("rearm_after_trip", &O::mcu, &M::rearm_after_trip);
  p.add("time_sync_window", &O::mcu, &M::time_sync_window).min(1).unit("frames");
  p.add("device_clock_is_ros_time", &O::mcu, &M::device_clock_is_ros_time);
  p.add("battery_low", &O::battery_low).min(0.0).unit("V");
  p.add("frame_id", &O::frame_id);
  p.add("front_flipper_joint", &O::front_flipper_joint);
  p.add("rear_flipper_joint", &O::rear_flipper_joint);
  p.add("laser_tilt_joint", &O::laser_tilt_joint);
  return p;
}

rescue_common::ParameterSet<JoyNodeOptions> joyParameters() {
  using O = JoyNodeOptions;
  rescue_common::ParameterSet<O> p("joy");
  p.add("device", &O::device);
  p.add("autorepeat_rate", &O::autorepeat_rate).min(0.0).unit("Hz");
  p.add("reconnect_min", &O::reconnect_min).positive().unit("s");
  p.add("reconnect_max", &O::reconnect_max).positive().unit("s");
  p.add("frame_id", &O::frame_id);
  return p;
}

rescue_common::ParameterSet<TeleopNodeOptions> teleopParameters() {
  using O = TeleopNodeOptions;
  using T = joystick::TeleopOptions;
  rescue_common::ParameterSet<O> p("teleop");
  p.add("deadman_button", &O::teleop, &T::deadman_button).min(0).unit("button");
  p.add("axis_linear", &O::teleop, &T::axis_linear).min(0).unit("axis");
  p.add("axis_angular", &O::teleop, &T::axis_angular).min(0).unit("axis");
  p.add("scale_linear", &O::teleop, &T::scale_linear).unit("m/s");
  p.add("scale_angular", &O::teleop, &T::scale_angular).unit("rad/s");
  p.add("deadzone", &O::teleop, &T::deadzone).range(0.0, 0.99);
  p.add("flipper_front_up", &O::teleop, &T::flipper_front_up).min(0).unit("button");
  p.add("flipper_front_down", &O::teleop, &T::flipper_front_down).min(0).unit("button");
  p.add("flipper_rear_up", &O::teleop, &T::flipper_rear_up).min(0).unit("button");
  p.add("flipper_rear_down", &O::teleop, &T::flipper_rear_down).min(0).unit("button");
  p.add("track_threshold", &O::teleop, &T::track_threshold).range(0.0, 1.0);
  p.add("lurker", &O::lurker);
  p.add("joy_timeout", &O::joy_timeout).positive().unit("s");
  return p;
}

rescue_common::ParameterSet<ThermalEyeNodeOptions> thermalEyeParameters() {
  using O = ThermalEyeNodeOptions;
  rescue_common::ParameterSet<O> p("thermaleye");
  p.add("source", &O::source);
  p.add("calibration_file", &O::calibration_file);
  p.add("camera_name", &O::camera_name);
  p.add("frame_id", &O::frame_id);
  p.add("grab_width", &O::grab_width).min(0).unit("px");
  p.add("grab_height", &O::grab_height).min(0).unit("px");
  p.add("fps", &O::fps).positive().unit("Hz");
  p.add("width", &O::width).min(1).unit("px");
  p.add("height", &O::height).min(1).unit("px");
  p.add("min_spread", &O::min_spread).min(0.0).unit("grey levels");
  p.add("replay_rate", &O::replay_rate).positive().unit("Hz");
  p.add("loop", &O::loop);
  p.add("latency", &O::latency).min(0.0).unit("s");
  p.add("frame_timeout", &O::frame_timeout).positive().unit("s");
  p.add("hfov_deg", &O::hfov_deg).range(1.0, 179.0).unit("deg");
  p.add("vfov_deg", &O::vfov_deg).range(1.0, 179.0).unit("deg");
  p.add("reconnect_min", &O::reconnect_min).positive().unit("s");
  p.add("reconnect_max", &O::reconnect_max).positive().unit("s");
  return p;
}

}  // namespace rescue_drivers
