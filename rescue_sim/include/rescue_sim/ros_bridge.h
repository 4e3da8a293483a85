// ROS side of the simulator: core outputs -> messages on the stack's topic names. Used by the nodelet (publishers)
// and by record_scenario (bag writer); both get the same topics from BridgeSink.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <rescue_msgs/McuState.h>
#include <rescue_msgs/RadioLinks.h>
#include <rescue_msgs/RfidDetection.h>
#include <rescue_msgs/WheelEncoders.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include "rescue_sim/robot_description.h"
#include "rescue_sim/simulator.h"

namespace rescue_sim {

ros::Time toRosTime(double stamp);
sensor_msgs::LaserScan toMsg(const LaserScanOut& o);
sensor_msgs::Imu toMsg(const ImuOut& o);
rescue_msgs::WheelEncoders toMsg(const WheelOut& o);
rescue_msgs::McuState mcuState(const std::string& agent, double stamp, int tags_left, double front_flipper,
                               double rear_flipper, double laser_tilt);
rescue_msgs::RfidDetection toMsg(const RfidOut& o);
rescue_msgs::RfidDetection toMsg(const TagDropOut& o);
sensor_msgs::Image toMsg(const ImageOut& o);
// An ideal pinhole (no distortion) with the horizontal field of view fov (rad), principal point at the centre.
sensor_msgs::CameraInfo cameraInfo(const ImageOut& o, double fov);
rescue_msgs::RadioLinks toMsg(double stamp, const std::vector<RadioLinkOut>& links);
nav_msgs::Odometry toMsg(const TruthOut& o);
geometry_msgs::TransformStamped truthTransform(const TruthOut& o);
// <agent>/odom -> <agent>/base_link from ground truth (start pose removed), for agents without a pose tracker yet.
geometry_msgs::TransformStamped truthOdomTransform(const TruthOut& o, const AgentSpec& spec);
nav_msgs::OccupancyGrid toMsg(const OccupancyMap& map, double stamp);
// Static mounts of every agent's sensors (base_link -> laser, imu, cameras, antenna, releaser) as the simulator has
// them (from the agents' URDFs): for bags recorded without a master (record_scenario), where no
// robot_state_publisher runs. A live simulation leaves these transforms to robot_state_publisher.
std::vector<geometry_msgs::TransformStamped> sensorMounts(const Simulator& sim);
// Places every agent's sensors as its URDF says (applyDescription): the robot_description parameter of the agent's
// namespace (/<agent>/robot_description, what its robot_state_publisher broadcasts, calibration included) when
// use_parameters and it is set, else rescue_description's urdf/<zerg|lurker|responder>.urdf. Returns, per agent,
// where its description came from; throws std::runtime_error (naming the agent and the link) on a bad one.
std::vector<std::string> applyDescriptions(Scenario* scenario, bool use_parameters);
// Map -> <agent>/odom at each agent's start pose: the known-start assumption until RFID-SLAM corrects it.
std::vector<geometry_msgs::TransformStamped> startTransforms(const Simulator& sim);
// Tags, victims, fake evidence, zones and the height field as rviz markers in frame map.
visualization_msgs::MarkerArray worldMarkers(const Simulator& sim);

// Adapts the core's outputs to a Writer with `template <class M> void write(const std::string& topic, const M&,
// const ros::Time&)`. Topic names (per agent namespace): scan, scan_tilt, imu/data, wheel_encoders, mcu_state,
// joint_states (Lurker),
// rfid/detections, camera_color/image_raw, camera_thermal/image_raw, camera_side/image_raw (Lurker); ground truth:
// /sim/<agent>/ground_truth and tf map -> sim/<agent>; /sim/tag_drops, /sim/radio, /clock.
template <typename Writer>
class BridgeSink : public SimSink {
 public:
  BridgeSink(Writer& writer, const Simulator& sim, bool images, bool truth_tf, bool side_images = true)
      : w_(writer), sim_(sim), images_(images), side_images_(side_images), truth_tf_(truth_tf) {}
  // Agents whose odom -> base_link the simulator publishes from ground truth, like a perfect odometry.
  void setTruthOdometry(const std::set<std::string>& agents) { truth_odom_ = agents; }
  // Agents whose devices are emulated (rescue_drivers' emulators between the simulator and the real drivers): their
  // device topics move to /<agent>/device/..., where the emulators read them, and the drivers publish the usual names.
  void setDeviceAgents(const std::set<std::string>& agents) { device_agents_ = agents; }
  // The topic of an agent's device output: /<agent>/<name>, or /<agent>/device/<name> when it is emulated.
  std::string deviceTopic(const std::string& agent, const std::string& name) const {
    return "/" + agent + (device_agents_.count(agent) ? "/device/" : "/") + name;
  }
  bool wantsImages() const override { return images_; }
  bool wantsSideImages() const override { return side_images_; }
  void clock(double stamp) override {
    rosgraph_msgs::Clock c;
    c.clock = toRosTime(stamp);
    w_.write("/clock", c, c.clock);
  }
  void laser(const LaserScanOut& o) override {
    w_.write(deviceTopic(o.agent, o.spec->name), toMsg(o), toRosTime(o.stamp));
  }
  void imu(const ImuOut& o) override { w_.write(deviceTopic(o.agent, "imu/data"), toMsg(o), toRosTime(o.stamp)); }
  void wheels(const WheelOut& o) override {
    w_.write(deviceTopic(o.agent, "wheel_encoders"), toMsg(o), toRosTime(o.stamp));
    mcu(o.agent, o.stamp, 0.0, 0.0);
  }
  void lurker(const LurkerStateOut& o) override {
    mcu(o.agent, o.stamp, o.front_flipper, o.rear_flipper);
    // The movable joints, as the MCU driver publishes them for robot_state_publisher (rescue_description's names).
    sensor_msgs::JointState js;
    js.header.stamp = toRosTime(o.stamp);
    js.name = {"front_flipper_joint", "rear_flipper_joint"};
    js.position = {o.front_flipper, o.rear_flipper};
    if (const LaserSpec* tilt = tiltingLaser(sim_.agentSpec(sim_.agentIndex(o.agent)))) {
      js.name.push_back("laser_tilt_joint");
      js.position.push_back(tilt->tilt);
    }
    w_.write(deviceTopic(o.agent, "joint_states"), js, toRosTime(o.stamp));
  }
  void rfid(const RfidOut& o) override {
    w_.write(deviceTopic(o.agent, "rfid/detections"), toMsg(o), toRosTime(o.stamp));
  }
  void tagDropped(const TagDropOut& o) override { w_.write("/sim/tag_drops", toMsg(o), toRosTime(o.stamp)); }
  void image(const ImageOut& o) override {
    if (o.camera == "camera_side" ? side_images_ : images_) {
      w_.write("/" + o.agent + "/" + o.camera + "/image_raw", toMsg(o), toRosTime(o.stamp));
      // The colour and thermal cameras' pinhole models (the side camera's is the visual odometry's own config).
      if (o.camera != "camera_side")
        w_.write("/" + o.agent + "/" + o.camera + "/camera_info", cameraInfo(o, sim_.scenario().camera.fov),
                 toRosTime(o.stamp));
    }
  }
  void radio(double stamp, const std::vector<RadioLinkOut>& l) override {
    w_.write("/sim/radio", toMsg(stamp, l), toRosTime(stamp));
  }
  void truth(const TruthOut& o) override {
    w_.write("/sim/" + o.agent + "/ground_truth", toMsg(o), toRosTime(o.stamp));
    tf2_msgs::TFMessage tf;
    if (truth_tf_) tf.transforms.push_back(truthTransform(o));
    if (truth_odom_.count(o.agent))
      tf.transforms.push_back(truthOdomTransform(o, sim_.agentSpec(sim_.agentIndex(o.agent))));
    if (!tf.transforms.empty()) w_.write("/tf", tf, toRosTime(o.stamp));
  }

 private:
  void mcu(const std::string& agent, double stamp, double front, double rear) {
    const int i = sim_.agentIndex(agent);
    const LaserSpec* tilting = i >= 0 ? tiltingLaser(sim_.agentSpec(i)) : nullptr;
    const double tilt = tilting ? tilting->tilt : 0.0;  // the servo angle (McuState.laser_tilt_angle)
    w_.write(deviceTopic(agent, "mcu_state"),
             mcuState(agent, stamp, i >= 0 ? sim_.tagsRemaining(i) : 0, front, rear, tilt), toRosTime(stamp));
  }
  Writer& w_;
  const Simulator& sim_;
  bool images_, side_images_, truth_tf_;
  std::set<std::string> truth_odom_, device_agents_;
};

}  // namespace rescue_sim
