// The options of every rescue_drivers nodelet: the port and back-off of the runner (serial_device.h), the protocol
// session's options, the node's own fields, and the parameter sets declaring each key once; test_node_options
// checks that each config/*.yaml equals these defaults. ROS-free.
#pragma once

#include <string>

#include "rescue_common/parameters.h"
#include "rescue_drivers/iso15693_host.h"
#include "rescue_drivers/joystick.h"
#include "rescue_drivers/mcu_host.h"
#include "rescue_drivers/scip2_host.h"
#include "rescue_drivers/serial_device.h"
#include "rescue_drivers/xbus_host.h"

namespace rescue_drivers {

struct HokuyoNodeOptions {
  SerialDeviceOptions serial{"/dev/ttyACM0"};
  scip2::HostOptions scip;
  std::string scan_mode = "continuous";  // continuous (MD stream) | polled (GD at poll_rate)
  std::string frame_id = "laser";        // prefixed with the agent's namespace
};
rescue_common::ParameterSet<HokuyoNodeOptions> hokuyoParameters();

struct XsensNodeOptions {
  SerialDeviceOptions serial{"/dev/ttyUSB1"};
  xbus::HostOptions xbus;
  double sigma_roll_pitch_deg = 0.5;  // datasheet accuracy, into the orientation covariance
  double sigma_yaw_deg = 1.0;
  std::string frame_id = "imu";
};
rescue_common::ParameterSet<XsensNodeOptions> xsensParameters();

struct RfidReaderNodeOptions {
  SerialDeviceOptions serial{"/dev/ttyUSB0"};
  iso15693::ReaderOptions reader;
  std::string odom_frame = "odom";  // the detections carry the pose odom -> base_link (prefixed)
  std::string base_frame = "base_link";
};
rescue_common::ParameterSet<RfidReaderNodeOptions> rfidReaderParameters();

struct McuNodeOptions {
  SerialDeviceOptions serial{"/dev/ttyUSB2"};
  mcu::HostOptions mcu;
  double battery_low = 22.0;           // V: diagnostics warn below (2 x 12 V lead batteries)
  std::string frame_id = "base_link";  // prefixed with the agent's namespace
  // sensor_msgs/JointState on joint_states for robot_state_publisher: the URDF's joint names (rescue_description);
  // empty: the robot has no such joint. The flippers are published only when the MCU reports them.
  std::string front_flipper_joint = "front_flipper_joint";
  std::string rear_flipper_joint = "rear_flipper_joint";
  std::string laser_tilt_joint = "";  // the Lurker's launch sets laser_tilt_joint
};
rescue_common::ParameterSet<McuNodeOptions> mcuParameters();

struct JoyNodeOptions {
  std::string device = "/dev/input/js0";
  double autorepeat_rate = 20.0;  // Hz: the last state again while nothing changes (0: only on change)
  double reconnect_min = 0.5;     // s
  double reconnect_max = 4.0;     // s
  std::string frame_id = "joy";
};
rescue_common::ParameterSet<JoyNodeOptions> joyParameters();

struct TeleopNodeOptions {
  joystick::TeleopOptions teleop;
  bool lurker = false;       // also publish rescue_msgs/LurkerCommand on lurker_cmd
  double joy_timeout = 0.5;  // s without Joy while driving before one stop command
};
rescue_common::ParameterSet<TeleopNodeOptions> teleopParameters();

struct ThermalEyeNodeOptions {
  std::string source = "/dev/video0";  // V4L2 device, video file or image pattern (thermal::parseSource)
  std::string calibration_file;        // camera_calibration_parsers file; empty: nominal from the field of view
  std::string camera_name = "thermaleye";
  std::string frame_id = "camera_thermal";  // prefixed with the agent's namespace
  int grab_width = 0, grab_height = 0;      // px asked of a V4L2 grabber (0: the grabber's own)
  double fps = 30.0;                        // asked of a V4L2 grabber
  int width = 160, height = 120;            // px, the sensor's resolution: every frame is brought to it
  double min_spread = 2.0;                  // grey levels: a frame with a smaller deviation is "no signal"
  double replay_rate = 30.0;                // Hz at which a file source is played (a device paces itself)
  bool loop = true;                         // a file source starts again at its end
  double latency = 0.033;                   // s from exposure to the host (analog signal + grabber: about a frame)
  double frame_timeout = 1.0;               // s without a good frame before a device counts as gone
  double hfov_deg = 50.0, vfov_deg = 37.0;  // datasheet field of view, for the nominal model
  double reconnect_min = 0.5, reconnect_max = 8.0;  // s
};
rescue_common::ParameterSet<ThermalEyeNodeOptions> thermalEyeParameters();

}  // namespace rescue_drivers
