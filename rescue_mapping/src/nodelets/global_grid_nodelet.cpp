// The global occupancy grid at the station (thesis 4.4 / Fig. 4.5, SPEC 4.4): every robot's laser scans are kept as
// keyframes with their odometry poses, and the grid is rendered again from the station's corrected trajectories
// ("/station/<agent>/corrected_path", nav_msgs/Path, from RFID-SLAM) every ~render_period: each keyframe goes in at
// corrected base pose x (odometry base pose)^-1 x (odometry laser pose) at its stamp. Out: "global_grid"
// (nav_msgs/OccupancyGrid, map frame, latched) and, under ~save_prefix, map_server PGM + YAML and a PNG.
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_common/se2.h"
#include "rescue_common/team.h"
#include "rescue_mapping/map_images.h"
#include "rescue_mapping/node_options.h"
#include "rescue_mapping/occupancy_grid.h"

namespace rescue_mapping {

namespace {
Eigen::Vector3d pose2d(const geometry_msgs::Transform& t) {
  return Eigen::Vector3d(t.translation.x, t.translation.y, tf2::getYaw(t.rotation));
}
using rescue_common::composePose;
using rescue_common::inversePose;
}  // namespace

class GlobalGridNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const GlobalGridNodeOptions o = rescue_common::loadParameters(pnh, globalGridParameters());
    options_.resolution = o.resolution;
    options_.p_occupied = o.p_occupied;
    options_.p_free = o.p_free;
    render_period_ = o.render_period;
    keyframe_distance_ = o.keyframe_distance;
    keyframe_angle_ = o.keyframe_angle;
    max_range_ = o.max_range;
    save_prefix_ = o.save_prefix;
    map_frame_ = o.map_frame;
    const std::string& path_ns = o.path_namespace;
    // The robots with a planar laser: ~robots, or the robots of the team file (responders carry no laser).
    std::vector<std::string> robots = o.robots;
    if (robots.empty() && !o.team_file.empty())
      for (const rescue_common::TeamMember& m : rescue_common::loadTeamFile(o.team_file))
        if (m.isRobot()) robots.push_back(m.name);
    if (robots.empty())
      throw std::runtime_error("global_grid: no robots to map (~robots, or ~team_file with robots in it)");
    tf_buffer_.reset(new tf2_ros::Buffer(ros::Duration(60.0)));
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    for (const auto& r : robots) {
      Robot& rb = robots_[r];
      rb.scan_sub = nh.subscribe<sensor_msgs::LaserScan>("/" + r + "/scan", 20,
                                                         [this, r](const sensor_msgs::LaserScan::ConstPtr& s) {
                                                           std::lock_guard<std::mutex> l(mutex_);
                                                           auto& q = robots_[r].queue;
                                                           q.push_back(s);
                                                           while (q.size() > 100) q.pop_front(), ++missing_tf_;
                                                         });
      rb.path_sub = nh.subscribe<nav_msgs::Path>(path_ns + "/" + r + "/corrected_path", 2,
                                                 [this, r](const nav_msgs::Path::ConstPtr& p) {
                                                   std::lock_guard<std::mutex> l(mutex_);
                                                   robots_[r].path = p;
                                                 });
    }
    grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("global_grid", 1, true);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID("station");
    diagnostics_->add("global grid", this, &GlobalGridNodelet::diagnose);
    drain_timer_ = nh.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) { drain(); });
    render_timer_ =
        nh.createWallTimer(ros::WallDuration(render_period_), [this](const ros::WallTimerEvent&) { render(); });
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  struct Keyframe {
    double t;
    Eigen::Vector3d odom_base, odom_laser;  // (x, y, yaw) in the robot's odom frame
    std::vector<float> ranges;
    double angle_min, angle_increment, range_min, range_max;
  };
  struct Robot {
    std::deque<sensor_msgs::LaserScan::ConstPtr> queue;
    std::vector<Keyframe> keyframes;
    nav_msgs::Path::ConstPtr path;
    ros::Subscriber scan_sub, path_sub;
  };

  void drain() {
    std::lock_guard<std::mutex> l(mutex_);
    const ros::Time now = ros::Time::now();
    for (auto& kv : robots_) {
      auto& q = kv.second.queue;
      const std::string odom = kv.first + "/odom", base = kv.first + "/base_link";
      while (!q.empty()) {
        const auto s = q.front();
        if (!tf_buffer_->canTransform(odom, s->header.frame_id, s->header.stamp) ||
            !tf_buffer_->canTransform(odom, base, s->header.stamp)) {
          if (now - s->header.stamp > ros::Duration(2.0)) {
            q.pop_front();
            ++missing_tf_;
            continue;
          }
          break;
        }
        q.pop_front();
        Keyframe k;
        k.t = s->header.stamp.toSec();
        k.odom_laser = pose2d(tf_buffer_->lookupTransform(odom, s->header.frame_id, s->header.stamp).transform);
        k.odom_base = pose2d(tf_buffer_->lookupTransform(odom, base, s->header.stamp).transform);
        if (!k.odom_laser.allFinite() || !k.odom_base.allFinite()) {
          ++bad_;
          continue;
        }
        auto& kf = kv.second.keyframes;
        if (!kf.empty()) {
          const Eigen::Vector3d d = composePose(inversePose(kf.back().odom_base), k.odom_base);
          if (d.head<2>().norm() < keyframe_distance_ && std::abs(d.z()) < keyframe_angle_) continue;
        }
        k.ranges.assign(s->ranges.begin(), s->ranges.end());
        k.angle_min = s->angle_min, k.angle_increment = s->angle_increment;
        k.range_min = s->range_min, k.range_max = std::min<double>(s->range_max, max_range_);
        kf.push_back(std::move(k));
        ++keyframes_;
      }
    }
  }

  // Corrected base pose at t from a path (nearest pose within 0.5 s).
  static bool poseAt(const nav_msgs::Path& p, double t, Eigen::Vector3d* out) {
    if (p.poses.empty()) return false;
    auto it = std::lower_bound(p.poses.begin(), p.poses.end(), t, [](const geometry_msgs::PoseStamped& s, double v) {
      return s.header.stamp.toSec() < v;
    });
    if (it == p.poses.end()) --it;
    if (it != p.poses.begin() && std::abs((it - 1)->header.stamp.toSec() - t) < std::abs(it->header.stamp.toSec() - t))
      --it;
    if (std::abs(it->header.stamp.toSec() - t) > 0.5) return false;
    geometry_msgs::Transform tr;
    tr.translation.x = it->pose.position.x, tr.translation.y = it->pose.position.y;
    tr.rotation = it->pose.orientation;
    *out = pose2d(tr);
    return out->allFinite();
  }

  void render() {
    std::vector<std::pair<Eigen::Vector3d, const Keyframe*>> placed;
    std::unique_lock<std::mutex> l(mutex_);
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const auto& kv : robots_) {
      if (!kv.second.path) continue;
      for (const auto& k : kv.second.keyframes) {
        Eigen::Vector3d corrected;
        if (!poseAt(*kv.second.path, k.t, &corrected)) continue;
        const Eigen::Vector3d laser = composePose(corrected, composePose(inversePose(k.odom_base), k.odom_laser));
        placed.emplace_back(laser, &k);
        lo = lo.cwiseMin(laser.head<2>() - Eigen::Vector2d::Constant(k.range_max));
        hi = hi.cwiseMax(laser.head<2>() + Eigen::Vector2d::Constant(k.range_max));
      }
    }
    if (placed.empty()) return;
    OccupancyGridOptions o = options_;
    o.width = static_cast<int>(std::ceil((hi.x() - lo.x()) / o.resolution));
    o.height = static_cast<int>(std::ceil((hi.y() - lo.y()) / o.resolution));
    // Origin on the resolution's lattice, so that renders line up cell for cell.
    const Eigen::Vector2d origin(std::floor(lo.x() / o.resolution) * o.resolution,
                                 std::floor(lo.y() / o.resolution) * o.resolution);
    OccupancyGrid grid(o, origin);
    const auto t0 = ros::WallTime::now();
    for (const auto& p : placed) {
      const Keyframe& k = *p.second;
      grid.insertScan(p.first, k.ranges, k.angle_min, k.angle_increment, k.range_min, k.range_max);
    }
    render_s_ = (ros::WallTime::now() - t0).toSec();
    rendered_ = placed.size();
    l.unlock();
    nav_msgs::OccupancyGrid g;
    g.header.stamp = ros::Time::now();
    g.header.frame_id = map_frame_;
    g.info.map_load_time = g.header.stamp;
    g.info.resolution = static_cast<float>(o.resolution);
    g.info.width = o.width;
    g.info.height = o.height;
    g.info.origin.position.x = origin.x();
    g.info.origin.position.y = origin.y();
    g.info.origin.orientation.w = 1.0;
    g.data = grid.occupancyValues();
    grid_pub_.publish(g);
    if (!save_prefix_.empty()) {
      std::string err;
      if (!grid.writeMapServer(save_prefix_ + ".pgm", save_prefix_ + ".yaml", &err) ||
          !writePng(save_prefix_ + ".png", occupancyImage(grid), &err))
        NODELET_ERROR_THROTTLE(30.0, "global_grid: %s", err.c_str());
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (robots_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no robots configured");
    else if (rendered_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "nothing rendered yet (scans or corrected paths missing)");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "rendering");
    s.add("keyframes", keyframes_);
    s.add("keyframes in the last render", rendered_);
    s.add("last render (s)", render_s_);
    s.add("scans dropped: no transform", missing_tf_);
    s.add("scans dropped: invalid pose", bad_);
    for (const auto& kv : robots_) s.add(kv.first + ": corrected path", kv.second.path ? "yes" : "no");
  }

  OccupancyGridOptions options_;
  double render_period_ = 10.0;     // s
  double keyframe_distance_ = 0.3;  // m
  double keyframe_angle_ = 0.2;     // rad
  double max_range_ = 5.6;          // m, readings beyond are treated as no return
  std::string save_prefix_, map_frame_ = "map";
  std::map<std::string, Robot> robots_;
  unsigned long keyframes_ = 0, missing_tf_ = 0, bad_ = 0;
  size_t rendered_ = 0;
  double render_s_ = 0.0;
  std::mutex mutex_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher grid_pub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer drain_timer_, render_timer_, diag_timer_;
};

}  // namespace rescue_mapping

PLUGINLIB_EXPORT_CLASS(rescue_mapping::GlobalGridNodelet, nodelet::Nodelet)
