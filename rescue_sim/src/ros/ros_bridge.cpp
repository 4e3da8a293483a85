#include "rescue_sim/ros_bridge.h"

#include "rescue_sim/robot_description.h"

#include <cmath>
#include <fstream>
#include <ros/package.h>
#include <ros/param.h>
#include <sstream>
#include <stdexcept>

#include <tf2/LinearMath/Quaternion.h>

namespace rescue_sim {
namespace {

geometry_msgs::Quaternion quat(double roll, double pitch, double yaw) {
  tf2::Quaternion q;
  q.setRPY(roll, pitch, yaw);
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

visualization_msgs::Marker marker(const std::string& ns, int id, int type, double x, double y, double z, double sx,
                                  double sy, double sz, float r, float g, float b, float a) {
  visualization_msgs::Marker m;
  m.header.frame_id = "map";
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.position.x = x;
  m.pose.position.y = y;
  m.pose.position.z = z;
  m.pose.orientation.w = 1.0;
  m.scale.x = sx;
  m.scale.y = sy;
  m.scale.z = sz;
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = a;
  return m;
}

}  // namespace

ros::Time toRosTime(double stamp) {
  // Round to whole nanoseconds from the integer step count's double, so equal stamps stay equal.
  const int64_t ns = std::llround(stamp * 1e9);
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(ns));
  return t;
}

sensor_msgs::LaserScan toMsg(const LaserScanOut& o) {
  sensor_msgs::LaserScan m;
  m.header.stamp = toRosTime(o.stamp);
  m.header.frame_id = o.agent + "/" + laserFrame(*o.spec);  // the URDF link it was simulated at
  m.angle_min = static_cast<float>(-0.5 * o.spec->fov);
  m.angle_max = static_cast<float>(0.5 * o.spec->fov);
  m.angle_increment = static_cast<float>(o.spec->fov / (o.spec->beams - 1));
  m.scan_time = static_cast<float>(1.0 / o.spec->rate);
  m.time_increment = 0.0f;  // the simulator takes a scan in one instant
  m.range_min = static_cast<float>(o.spec->range_min);
  m.range_max = static_cast<float>(o.spec->range_max);
  m.ranges = o.ranges;
  return m;
}

sensor_msgs::Imu toMsg(const ImuOut& o) {
  sensor_msgs::Imu m;
  m.header.stamp = toRosTime(o.stamp);
  m.header.frame_id = o.agent + "/imu";
  m.orientation = quat(o.roll, o.pitch, o.yaw);
  m.angular_velocity.x = o.gyro[0];
  m.angular_velocity.y = o.gyro[1];
  m.angular_velocity.z = o.gyro[2];
  m.linear_acceleration.x = o.accel[0];
  m.linear_acceleration.y = o.accel[1];
  m.linear_acceleration.z = o.accel[2];
  // Nominal noise of the simulated device (diagonal), as a real driver reports its datasheet values.
  m.orientation_covariance = {0.0035 * 0.0035, 0, 0, 0, 0.0035 * 0.0035, 0, 0, 0, 0.0087 * 0.0087};
  m.angular_velocity_covariance = {2.5e-5, 0, 0, 0, 2.5e-5, 0, 0, 0, 2.5e-5};
  m.linear_acceleration_covariance = {2.5e-3, 0, 0, 0, 2.5e-3, 0, 0, 0, 2.5e-3};
  return m;
}

rescue_msgs::WheelEncoders toMsg(const WheelOut& o) {
  rescue_msgs::WheelEncoders m;
  m.header.stamp = toRosTime(o.stamp);
  m.header.frame_id = o.agent + "/base_link";
  for (int i = 0; i < 4; ++i) {
    m.ticks[i] = o.ticks[i];
    m.wheel_stamps[i] = m.header.stamp;
    m.velocity[i] = o.velocity[i];
  }
  m.ticks_per_meter = o.ticks_per_meter;
  return m;
}

rescue_msgs::McuState mcuState(const std::string& agent, double stamp, int tags_left, double front, double rear,
                               double laser_tilt) {
  rescue_msgs::McuState m;
  m.header.stamp = toRosTime(stamp);
  m.header.frame_id = agent + "/base_link";
  m.battery_voltage = 24.0f;
  m.front_flipper_angle = static_cast<float>(front);
  m.rear_flipper_angle = static_cast<float>(rear);
  m.laser_tilt_angle = static_cast<float>(laser_tilt);
  m.tags_remaining = static_cast<uint8_t>(std::max(0, std::min(255, tags_left)));
  m.motors_enabled = true;
  m.watchdog_tripped = false;
  return m;
}

rescue_msgs::RfidDetection toMsg(const RfidOut& o) {
  rescue_msgs::RfidDetection m;
  m.header.stamp = toRosTime(o.stamp);
  // The reader knows only that the tag is inside its antenna footprint: identity pose in the antenna frame.
  m.header.frame_id = o.agent + "/rfid_antenna";
  m.uid = o.uid;
  m.agent = o.agent;
  m.pose.pose.orientation.w = 1.0;
  m.rssi = std::numeric_limits<float>::quiet_NaN();
  m.self_deployed = o.self_deployed;
  return m;
}

rescue_msgs::RfidDetection toMsg(const TagDropOut& o) {
  rescue_msgs::RfidDetection m;
  m.header.stamp = toRosTime(o.stamp);
  m.header.frame_id = "map";  // ground truth: the true position of the dropped tag
  m.uid = o.uid;
  m.agent = o.agent;
  m.pose.pose.position.x = o.x;
  m.pose.pose.position.y = o.y;
  m.pose.pose.orientation.w = 1.0;
  m.rssi = std::numeric_limits<float>::quiet_NaN();
  m.self_deployed = true;
  return m;
}

sensor_msgs::Image toMsg(const ImageOut& o) {
  sensor_msgs::Image m;
  m.header.stamp = toRosTime(o.stamp);
  m.header.frame_id = o.agent + "/" + o.camera;
  m.width = o.width;
  m.height = o.height;
  m.encoding = o.channels == 3 ? "bgr8" : "mono8";
  m.step = o.width * o.channels;
  m.data = o.data;
  return m;
}

sensor_msgs::CameraInfo cameraInfo(const ImageOut& o, double fov) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = toRosTime(o.stamp);
  m.header.frame_id = o.agent + "/" + o.camera;
  m.width = o.width;
  m.height = o.height;
  const double cx = 0.5 * o.width, cy = 0.5 * o.height, f = cx / std::tan(0.5 * fov);
  m.distortion_model = "plumb_bob";
  m.D.assign(5, 0.0);
  m.K = {f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0};
  m.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  m.P = {f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return m;
}

rescue_msgs::RadioLinks toMsg(double stamp, const std::vector<RadioLinkOut>& links) {
  rescue_msgs::RadioLinks m;
  m.header.stamp = toRosTime(stamp);
  m.header.frame_id = "map";
  for (const RadioLinkOut& l : links) {
    rescue_msgs::RadioLink r;
    r.a = l.a;
    r.b = l.b;
    r.signal_dbm = static_cast<float>(l.signal_dbm);
    r.distance = static_cast<float>(l.distance);
    r.walls = static_cast<uint16_t>(l.walls);
    r.connected = l.connected;
    m.links.push_back(r);
  }
  return m;
}

nav_msgs::Odometry toMsg(const TruthOut& o) {
  nav_msgs::Odometry m;
  m.header.stamp = toRosTime(o.stamp);
  m.header.frame_id = "map";
  m.child_frame_id = "sim/" + o.agent;
  const Pose3D& p = o.truth.pose;
  m.pose.pose.position.x = p.x;
  m.pose.pose.position.y = p.y;
  m.pose.pose.position.z = p.z;
  m.pose.pose.orientation = quat(p.roll, p.pitch, p.yaw);
  m.twist.twist.linear.x = o.truth.v;
  m.twist.twist.angular.z = o.truth.omega;
  return m;  // covariance zero: this is the truth
}

geometry_msgs::TransformStamped truthTransform(const TruthOut& o) {
  const nav_msgs::Odometry m = toMsg(o);
  geometry_msgs::TransformStamped t;
  t.header = m.header;
  t.child_frame_id = m.child_frame_id;
  t.transform.translation.x = m.pose.pose.position.x;
  t.transform.translation.y = m.pose.pose.position.y;
  t.transform.translation.z = m.pose.pose.position.z;
  t.transform.rotation = m.pose.pose.orientation;
  return t;
}

geometry_msgs::TransformStamped truthOdomTransform(const TruthOut& o, const AgentSpec& spec) {
  const Pose3D& p = o.truth.pose;
  const double dx = p.x - spec.x, dy = p.y - spec.y, c = std::cos(spec.theta), s = std::sin(spec.theta);
  geometry_msgs::TransformStamped t;
  t.header.stamp = toRosTime(o.stamp);
  t.header.frame_id = o.agent + "/odom";
  t.child_frame_id = o.agent + "/base_link";
  t.transform.translation.x = c * dx + s * dy;
  t.transform.translation.y = -s * dx + c * dy;
  t.transform.translation.z = p.z;
  t.transform.rotation = quat(p.roll, p.pitch, p.yaw - spec.theta);
  return t;
}

nav_msgs::OccupancyGrid toMsg(const OccupancyMap& map, double stamp) {
  nav_msgs::OccupancyGrid g;
  g.header.stamp = toRosTime(stamp);
  g.header.frame_id = "map";
  g.info.map_load_time = g.header.stamp;
  g.info.resolution = static_cast<float>(map.resolution());
  g.info.width = map.width();
  g.info.height = map.height();
  g.info.origin.position.x = map.originX();
  g.info.origin.position.y = map.originY();
  g.info.origin.orientation.w = 1.0;
  g.data.resize(static_cast<size_t>(map.width()) * map.height());
  for (int j = 0; j < map.height(); ++j)
    for (int i = 0; i < map.width(); ++i) {
      const auto c = map.cell(i, j);
      g.data[j * map.width() + i] = c == OccupancyMap::FREE ? 0 : c == OccupancyMap::OCCUPIED ? 100 : -1;
    }
  return g;
}

std::vector<geometry_msgs::TransformStamped> sensorMounts(const Simulator& sim) {
  std::vector<geometry_msgs::TransformStamped> v;
  auto add = [&](const AgentSpec& a, const std::string& frame, const Mount& m) {
    geometry_msgs::TransformStamped t;
    t.header.frame_id = a.name + "/base_link";
    t.child_frame_id = a.name + "/" + frame;
    t.transform.translation.x = m.x;
    t.transform.translation.y = m.y;
    t.transform.translation.z = m.z;
    t.transform.rotation = quat(m.roll, m.pitch, m.yaw);
    v.push_back(t);
  };
  for (size_t i = 0; i < sim.agentCount(); ++i) {
    const AgentSpec& a = sim.agentSpec(i);
    add(a, "imu", a.imu);
    add(a, "rfid_antenna", a.rfid_antenna);
    add(a, "tag_releaser", a.tag_releaser);
    for (const LaserSpec& l : a.lasers) {
      Mount m;
      m.x = l.x, m.y = l.y, m.z = l.z, m.pitch = l.pitch, m.yaw = l.yaw;
      add(a, laserFrame(l), m);
    }
    if (a.type != AgentSpec::PEDESTRIAN) {
      add(a, "camera_color", a.camera_color);
      add(a, "camera_thermal", a.camera_thermal);
    }
    if (a.type == AgentSpec::LURKER) add(a, "camera_side", a.camera_side);
  }
  for (auto& t : v) t.header.stamp = toRosTime(sim.scenario().start_time);
  return v;
}

std::vector<std::string> applyDescriptions(Scenario* scenario, bool use_parameters) {
  std::vector<std::string> sources;
  for (AgentSpec& a : scenario->agents) {
    std::string xml, source;
    const std::string param = "/" + a.name + "/robot_description";
    if (use_parameters && ros::param::get(param, xml)) {
      source = "parameter " + param;
    } else {
      const std::string dir = ros::package::getPath("rescue_description");
      if (dir.empty()) throw std::runtime_error("rescue_description is not on ROS_PACKAGE_PATH: no robot descriptions");
      source = dir + "/urdf/" +
               (a.type == AgentSpec::LURKER       ? "lurker"
                : a.type == AgentSpec::PEDESTRIAN ? "responder"
                                                  : "zerg") +
               ".urdf";
      std::ifstream in(source);
      if (!in) throw std::runtime_error(a.name + "'s robot description " + source + " cannot be read");
      std::stringstream ss;
      ss << in.rdbuf();
      xml = ss.str();
    }
    applyDescription(xml, source, &a);
    sources.push_back(a.name + ": " + source);
  }
  return sources;
}

std::vector<geometry_msgs::TransformStamped> startTransforms(const Simulator& sim) {
  std::vector<geometry_msgs::TransformStamped> v;
  for (size_t i = 0; i < sim.agentCount(); ++i) {
    const AgentSpec& a = sim.agentSpec(i);
    geometry_msgs::TransformStamped t;
    t.header.stamp = toRosTime(sim.scenario().start_time);
    t.header.frame_id = "map";
    t.child_frame_id = a.name + "/odom";
    t.transform.translation.x = a.x;
    t.transform.translation.y = a.y;
    t.transform.rotation = quat(0.0, 0.0, a.theta);
    v.push_back(t);
  }
  return v;
}

visualization_msgs::MarkerArray worldMarkers(const Simulator& sim) {
  using visualization_msgs::Marker;
  visualization_msgs::MarkerArray arr;
  int id = 0;
  for (const Tag& t : sim.tags()) {
    const bool dropped = !t.dropped_by.empty();
    Marker m = marker("rfid_tags", id++, Marker::CYLINDER, t.x, t.y, 0.02, 0.12, 0.12, 0.04, dropped ? 0.1f : 0.6f,
                      0.8f, dropped ? 1.0f : 0.6f, 1.0f);
    arr.markers.push_back(m);
  }
  id = 0;
  for (const VictimSpec& v : sim.scenario().victims) {
    Marker m = marker("victims", id++, Marker::SPHERE, v.x, v.y, 0.3, 0.5, 0.5, 0.5, 1.0f, 0.1f, 0.1f, 0.9f);
    arr.markers.push_back(m);
    Marker label = marker("victim_labels", static_cast<int>(v.id), Marker::TEXT_VIEW_FACING, v.x, v.y, 0.9, 0, 0, 0.3,
                          1.0f, 1.0f, 1.0f, 1.0f);
    label.text = "victim " + std::to_string(v.id);
    arr.markers.push_back(label);
  }
  id = 0;
  for (const FakeSpec& f : sim.scenario().fakes) {
    Marker m = marker("fake_evidence", id++, Marker::CUBE, f.x, f.y, 0.2, 0.35, 0.35, 0.35, 1.0f, 0.6f, 0.0f, 0.8f);
    arr.markers.push_back(m);
  }
  id = 0;
  auto zone = [&](const Rect& r, const char* ns, float red, float green, float blue) {
    arr.markers.push_back(marker(ns, id++, Marker::CUBE, 0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), 0.01, r.x1 - r.x0,
                                 r.y1 - r.y0, 0.02, red, green, blue, 0.35f));
  };
  for (const SlipperyZone& z : sim.scenario().slippery) zone(z.area, "slippery_zones", 0.2f, 0.4f, 1.0f);
  for (const MagneticZone& z : sim.scenario().magnetic) zone(z.area, "magnetic_zones", 0.9f, 0.2f, 0.9f);
  // The height field as a list of cubes on a 10 cm grid, coloured by height.
  Marker h = marker("height_field", 0, Marker::CUBE_LIST, 0, 0, 0, 0.1, 0.1, 0.02, 0.5f, 0.5f, 0.5f, 1.0f);
  for (const HeightPrimitive& p : sim.heights().primitives())
    for (double x = p.x0 + 0.05; x < p.x1; x += 0.1)
      for (double y = p.y0 + 0.05; y < p.y1; y += 0.1) {
        geometry_msgs::Point q;
        q.x = x;
        q.y = y;
        q.z = sim.heights().height(x, y);
        std_msgs::ColorRGBA c;
        const float f = static_cast<float>(std::min(1.0, q.z / 0.6));
        c.r = 0.3f + 0.7f * f;
        c.g = 0.8f - 0.5f * f;
        c.b = 0.2f;
        c.a = 1.0f;
        h.points.push_back(q);
        h.colors.push_back(c);
      }
  if (!h.points.empty()) arr.markers.push_back(h);
  for (auto& m : arr.markers) m.header.stamp = toRosTime(sim.time());
  return arr;
}

}  // namespace rescue_sim
