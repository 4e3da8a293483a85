#include "rescue_sim/robot_description.h"

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

namespace rescue_sim {
namespace {

Eigen::Isometry3d toEigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

Mount toMount(const Eigen::Isometry3d& t) {
  Mount m;
  m.x = t.translation().x(), m.y = t.translation().y(), m.z = t.translation().z();
  const Eigen::Matrix3d& r = t.linear();
  // R = Rz(yaw) Ry(pitch) Rx(roll); pitch in [-pi/2, pi/2].
  m.pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  m.roll = std::atan2(r(2, 1), r(2, 2));
  m.yaw = std::atan2(r(1, 0), r(0, 0));
  return m;
}

constexpr double kTolerance = 1e-6;  // rad: a mount within this of level counts as level

}  // namespace

std::map<std::string, Mount> mountsFromUrdf(const std::string& urdf_xml) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("not a valid URDF (urdfdom could not parse it)");
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root || root->name != "base_link")
    throw std::runtime_error("the URDF's root link is '" + (root ? root->name : std::string()) +
                             "', not base_link (REP 105)");
  std::map<std::string, Mount> out;
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> walk =
      [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& base_to_link) {
        out[link->name] = toMount(base_to_link);
        for (const urdf::LinkSharedPtr& child : link->child_links)
          walk(child, base_to_link * toEigen(child->parent_joint->parent_to_joint_origin_transform));
      };
  walk(root, Eigen::Isometry3d::Identity());
  return out;
}

std::string laserFrame(const LaserSpec& laser) {
  return laser.name == "scan" ? "laser" : laser.name == "scan_tilt" ? "laser_tilt" : laser.name;
}

const LaserSpec* tiltingLaser(const AgentSpec& agent) {
  for (const LaserSpec& l : agent.lasers)
    if (laserFrame(l) == "laser_tilt") return &l;
  return nullptr;
}

void applyDescription(const std::string& urdf_xml, const std::string& source, AgentSpec* agent) {
  std::map<std::string, Mount> mounts;
  try {
    mounts = mountsFromUrdf(urdf_xml);
  } catch (const std::exception& e) {
    throw std::runtime_error(agent->name + "'s robot description " + source + ": " + e.what());
  }
  auto need = [&](const std::string& link, const std::string& what) -> const Mount& {
    const auto it = mounts.find(link);
    if (it == mounts.end())
      throw std::runtime_error(agent->name + "'s robot description " + source + " has no link '" + link +
                               "' (the frame of its " + what + ")");
    return it->second;
  };
  auto level = [&](const Mount& m, const std::string& link, bool pitch_allowed) {
    if (std::abs(m.roll) > kTolerance || (!pitch_allowed && std::abs(m.pitch) > kTolerance))
      throw std::runtime_error(agent->name + "'s robot description " + source + ": link '" + link +
                               "' is mounted rolled" + (pitch_allowed ? "" : " or pitched") +
                               "; the simulator models it level" + (pitch_allowed ? " or pitched only" : ""));
  };
  for (LaserSpec& l : agent->lasers) {
    const std::string frame = laserFrame(l);
    const Mount& m = need(frame, "laser " + l.name);
    level(m, frame, true);
    l.x = m.x, l.y = m.y, l.z = m.z;
    l.pitch = m.pitch + l.tilt;
    l.yaw = m.yaw;
  }
  agent->imu = need("imu", "IMU");
  // The simulated IMU reports the body's attitude and acceleration (no lever arm): aligned with base_link only.
  level(agent->imu, "imu", false);
  if (std::abs(agent->imu.yaw) > kTolerance)
    throw std::runtime_error(agent->name + "'s robot description " + source +
                             ": link 'imu' is turned; the simulator models the IMU aligned with base_link");
  agent->rfid_antenna = need("rfid_antenna", "RFID antenna");
  if (mounts.count("tag_releaser")) agent->tag_releaser = mounts.at("tag_releaser");
  if (agent->type != AgentSpec::PEDESTRIAN) {
    agent->camera_color = need("camera_color", "colour camera");
    agent->camera_thermal = need("camera_thermal", "thermal camera");
    level(agent->camera_color, "camera_color", false);
    level(agent->camera_thermal, "camera_thermal", false);
  }
  if (agent->type == AgentSpec::LURKER) agent->camera_side = need("camera_side", "side camera (visual odometry)");
}

}  // namespace rescue_sim
