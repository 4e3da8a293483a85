// The global occupancy grid at the station (thesis 4.4 / Fig. 4.5, SPEC 4.4): every robot's laser scans are kept as
// keyframes with their odometry poses, and the grid is rendered again from the station's corrected trajectories
// ("/station/<agent>/corrected_path", nav_msgs/Path, from RFID-SLAM) every ~render_period: each keyframe goes in at
// corrected base pose x (odometry base pose)^-1 x (odometry laser pose) at its stamp. With ~loop_closure a thread
// puts those placed keyframes (every robot's) into rescue_slam's LaserLoopCloser every ~loop_closure_period: loops
// verified by scan-to-submap matches bend the placement further (each keyframe keeps the correction it got, applied
// to its corrected-path pose at later renders). Out: "global_grid" (nav_msgs/OccupancyGrid, map frame, latched;
// loop-closed once a run has finished), "<robot>/loop_closed_path" (nav_msgs/Path, map frame, latched: the robot's
// base pose at each keyframe as the loop closure placed it, once a run has finished; the corrected path's poses at
// the keyframes before that) and, under ~save_prefix, map_server PGM + YAML and a PNG, and the same without the loop
// closure under <save_prefix>_without_loops, and the kept loop edges in <save_prefix>_loop_edges.csv.
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Trigger.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rescue_common/ros_parameters.h"
#include "rescue_common/se2.h"
#include "rescue_common/team.h"
#include "rescue_mapping/map_images.h"
#include "rescue_mapping/node_options.h"
#include "rescue_mapping/occupancy_grid.h"
#include "rescue_slam/laser_loop_closure.h"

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
  ~GlobalGridNodelet() override {
    {
      std::lock_guard<std::mutex> l(loop_wait_mutex_);
      stop_ = true;
    }
    loop_wait_.notify_all();
    if (loop_thread_.joinable()) loop_thread_.join();
  }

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
    loop_options_ = o;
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
      rb.loop_path_pub = nh.advertise<nav_msgs::Path>(r + "/loop_closed_path", 1, true);
      if (o.loop_closure && o.loop_odometry_covariance)
        rb.odom_sub =
            nh.subscribe<nav_msgs::Odometry>("/" + r + "/odom", 20, [this, r](const nav_msgs::Odometry::ConstPtr& m) {
              const auto& c = m->pose.covariance;
              const Eigen::Vector3d v(c[0], c[7], c[35]);
              if (!v.allFinite() || v.minCoeff() < 0.0) return;  // a broken covariance: the model takes over there
              std::lock_guard<std::mutex> l(mutex_);
              auto& h = robots_[r].odom_variance;
              const double t = m->header.stamp.toSec();
              if (h.empty() || t > h.back().first) h.emplace_back(t, v);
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
    close_loops_srv_ = pnh.advertiseService("close_loops", &GlobalGridNodelet::closeLoops, this);
    if (o.loop_closure) loop_thread_ = std::thread([this]() { loopClosureThread(); });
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
    std::vector<std::pair<double, Eigen::Vector3d>> odom_history;   // (stamp, odom base pose) of every scan taken
    std::vector<std::pair<double, Eigen::Vector3d>> odom_variance;  // (stamp, variance of x, y, yaw) of /<robot>/odom
    nav_msgs::Path::ConstPtr path;
    ros::Subscriber scan_sub, path_sub, odom_sub;
    ros::Publisher loop_path_pub;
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
        auto& history = kv.second.odom_history;
        if (history.empty() || k.t > history.back().first) history.emplace_back(k.t, k.odom_base);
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

  // Corrected base pose at t from a path alone (its nearest pose within 0.5 s): the fallback of placeAt.
  static bool poseAt(const nav_msgs::Path& p, double t, Eigen::Vector3d* out) {
    if (p.poses.empty()) return false;
    auto it = std::lower_bound(p.poses.begin(), p.poses.end(), t, [](const geometry_msgs::PoseStamped& s, double v) {
      return s.header.stamp.toSec() < v;
    });
    if (it == p.poses.end()) --it;
    if (it != p.poses.begin() && std::abs((it - 1)->header.stamp.toSec() - t) < std::abs(it->header.stamp.toSec() - t))
      --it;
    if (std::abs(it->header.stamp.toSec() - t) > 0.5) return false;
    *out = pathPose(*it);
    return out->allFinite();
  }

  static Eigen::Vector3d pathPose(const geometry_msgs::PoseStamped& s) {
    geometry_msgs::Transform tr;
    tr.translation.x = s.pose.position.x, tr.translation.y = s.pose.position.y;
    tr.rotation = s.pose.orientation;
    return pose2d(tr);
  }

  using StampedVector = std::vector<std::pair<double, Eigen::Vector3d>>;  // in stamp order

  // The first sample at or after t.
  static StampedVector::const_iterator atOrAfter(const StampedVector& h, double t) {
    return std::lower_bound(h.begin(), h.end(), t,
                            [](const std::pair<double, Eigen::Vector3d>& s, double v) { return s.first < v; });
  }

  // The robot's odometry base pose at t, interpolated between the scans around it (at most 0.5 s apart).
  static bool odomAt(const Robot& rb, double t, Eigen::Vector3d* out) {
    const StampedVector& h = rb.odom_history;
    const auto it = atOrAfter(h, t);
    if (it == h.end() || it == h.begin()) {
      if (it != h.end() && it->first == t) return *out = it->second, true;
      return false;
    }
    const auto& a = *(it - 1);
    const auto& b = *it;
    if (b.first - a.first > 0.5) return false;
    const double w = (t - a.first) / (b.first - a.first);
    *out = composePose(a.second, w * rescue_common::relativePose(a.second, b.second));
    return true;
  }

  // The variance of the robot's odometry at t: its message nearest to t, within 0.5 s.
  static bool varianceAt(const Robot& rb, double t, Eigen::Vector3d* out) {
    const StampedVector& h = rb.odom_variance;
    auto it = atOrAfter(h, t);
    if (it == h.end() || (it != h.begin() && t - (it - 1)->first < it->first - t)) {
      if (it == h.begin()) return false;
      --it;
    }
    if (std::abs(it->first - t) > 0.5) return false;
    *out = it->second;
    return true;
  }

  // The corrected base pose at a keyframe (stamp t, odometry base pose odom_base). The corrected path is sparse (the
  // odometry the station receives, ~2 Hz) and the nearest of its poses can lie a quarter second away: on a robot
  // turning on the spot several degrees, which at 4 m draws a wall 0.2-0.3 m off. The path's correction of the
  // odometry (path pose x odometry pose^-1 at each of its stamps) changes slowly, so it is interpolated between the
  // path's poses around t (or taken from the nearest within 1 s at the path's ends) and applied to the keyframe's own
  // odometry pose. Without odometry at the path's stamps, the nearest path pose (poseAt).
  static bool placeAt(const Robot& rb, double t, const Eigen::Vector3d& odom_base, Eigen::Vector3d* out) {
    const auto& poses = rb.path->poses;
    if (poses.empty()) return false;
    auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const geometry_msgs::PoseStamped& s, double v) {
      return s.header.stamp.toSec() < v;
    });
    auto correctionAt = [&rb](const geometry_msgs::PoseStamped& s, Eigen::Vector3d* c) {
      Eigen::Vector3d o;
      if (!odomAt(rb, s.header.stamp.toSec(), &o)) return false;
      *c = composePose(pathPose(s), inversePose(o));
      return c->allFinite();
    };
    Eigen::Vector3d c0, c1, c;
    const bool before = it != poses.begin() && correctionAt(*(it - 1), &c0);
    const bool after = it != poses.end() && correctionAt(*it, &c1);
    if (before && after && it->header.stamp.toSec() - (it - 1)->header.stamp.toSec() < 5.0) {
      const double t0 = (it - 1)->header.stamp.toSec(), t1 = it->header.stamp.toSec();
      const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
      c = c0 + w * (c1 - c0);
      c.z() = c0.z() + w * std::remainder(c1.z() - c0.z(), 2.0 * M_PI);
    } else if (before && t - (it - 1)->header.stamp.toSec() <= 1.0) {
      c = c0;
    } else if (after && it->header.stamp.toSec() - t <= 1.0) {
      c = c1;
    } else {
      return poseAt(*rb.path, t, out);
    }
    *out = composePose(c, odom_base);
    return out->allFinite();
  }

  // Every keyframe with a corrected-path pose at its stamp, as (laser pose in the map frame, keyframe, robot, index).
  struct Placed {
    Eigen::Vector3d laser;
    const Keyframe* k;
    const std::string* robot;
    size_t index;
  };
  std::vector<Placed> placeKeyframes() const {
    std::vector<Placed> placed;
    for (const auto& kv : robots_) {
      if (!kv.second.path) continue;
      for (size_t i = 0; i < kv.second.keyframes.size(); ++i) {
        const Keyframe& k = kv.second.keyframes[i];
        Eigen::Vector3d corrected;
        if (!placeAt(kv.second, k.t, k.odom_base, &corrected)) continue;
        placed.push_back(
            {composePose(corrected, composePose(inversePose(k.odom_base), k.odom_laser)), &k, &kv.first, i});
      }
    }
    return placed;
  }

  void render() {
    std::unique_lock<std::mutex> l(mutex_);
    std::vector<Placed> placed = placeKeyframes();
    if (placed.empty()) return;
    const auto t0 = ros::WallTime::now();
    // The grid without loop closure: every render until loop closure has run, then once per run (for comparison).
    const bool plain_due = loop_corrections_.empty() || plain_saved_run_ != loop_runs_;
    std::unique_ptr<OccupancyGrid> plain;
    if (plain_due) plain.reset(new OccupancyGrid(renderGrid(placed)));
    plain_saved_run_ = loop_runs_;
    bool looped = false;
    if (!loop_corrections_.empty()) {
      // Each keyframe's loop-closure correction (the last one of its robot for keyframes newer than the last run).
      for (Placed& p : placed) {
        const auto it = loop_corrections_.find(*p.robot);
        if (it == loop_corrections_.end() || it->second.empty()) continue;
        const Eigen::Vector3d& d = p.index < it->second.size() ? it->second[p.index] : it->second.back();
        p.laser = composePose(d, p.laser);
      }
      looped = true;
    }
    const OccupancyGrid grid = looped ? renderGrid(placed) : *plain;  // not looped: no corrections, plain is due
    render_s_ = (ros::WallTime::now() - t0).toSec();
    rendered_ = placed.size();
    const std::map<std::string, nav_msgs::Path> paths = keyframePaths(placed);
    l.unlock();
    publish(grid);
    for (const auto& kv : paths) robots_.at(kv.first).loop_path_pub.publish(kv.second);
    if (!save_prefix_.empty()) {
      save(grid, save_prefix_);
      if (loop_options_.loop_closure && plain) save(*plain, save_prefix_ + "_without_loops");
    }
  }

  // Per robot, its base pose at each placed keyframe (laser pose x (base-to-laser mount)^-1), in stamp order.
  std::map<std::string, nav_msgs::Path> keyframePaths(const std::vector<Placed>& placed) const {
    std::map<std::string, nav_msgs::Path> paths;
    for (const Placed& p : placed) {
      const Eigen::Vector3d base =
          composePose(p.laser, inversePose(composePose(inversePose(p.k->odom_base), p.k->odom_laser)));
      nav_msgs::Path& path = paths[*p.robot];
      path.header.frame_id = map_frame_;
      geometry_msgs::PoseStamped ps;
      ps.header.frame_id = map_frame_;
      ps.header.stamp.fromSec(p.k->t);
      ps.pose.position.x = base.x(), ps.pose.position.y = base.y();
      ps.pose.orientation.z = std::sin(0.5 * base.z()), ps.pose.orientation.w = std::cos(0.5 * base.z());
      path.poses.push_back(ps);
    }
    const ros::Time now = ros::Time::now();
    for (auto& kv : paths) kv.second.header.stamp = now;
    return paths;
  }

  void save(const OccupancyGrid& grid, const std::string& prefix) {
    std::string err;
    if (!grid.writeMapServer(prefix + ".pgm", prefix + ".yaml", &err) ||
        !writePng(prefix + ".png", occupancyImage(grid), &err))
      NODELET_ERROR_THROTTLE(30.0, "global_grid: %s", err.c_str());
  }

  OccupancyGrid renderGrid(const std::vector<Placed>& placed) const {
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const Placed& p : placed) {
      lo = lo.cwiseMin(p.laser.head<2>() - Eigen::Vector2d::Constant(p.k->range_max));
      hi = hi.cwiseMax(p.laser.head<2>() + Eigen::Vector2d::Constant(p.k->range_max));
    }
    OccupancyGridOptions o = options_;
    o.width = static_cast<int>(std::ceil((hi.x() - lo.x()) / o.resolution));
    o.height = static_cast<int>(std::ceil((hi.y() - lo.y()) / o.resolution));
    // Origin on the resolution's lattice, so that renders line up cell for cell.
    const Eigen::Vector2d origin(std::floor(lo.x() / o.resolution) * o.resolution,
                                 std::floor(lo.y() / o.resolution) * o.resolution);
    OccupancyGrid grid(o, origin);
    for (const Placed& p : placed)
      grid.insertScan(p.laser, p.k->ranges, p.k->angle_min, p.k->angle_increment, p.k->range_min, p.k->range_max);
    return grid;
  }

  void publish(const OccupancyGrid& grid) {
    const OccupancyGridOptions& o = grid.options();
    const Eigen::Vector2d origin = grid.origin();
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
  }

  // Every loop_closure_period, a loop-closure run at low priority.
  void loopClosureThread() {
    // Below the mission's own work: on a loaded station the grid's loop closure waits, the trackers do not.
    if (setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 15) != 0)
      NODELET_WARN("global_grid: could not lower the loop-closure thread's priority");
    for (;;) {
      {
        std::unique_lock<std::mutex> w(loop_wait_mutex_);
        loop_wait_.wait_for(w, std::chrono::duration<double>(loop_options_.loop_closure_period),
                            [this]() { return stop_.load(); });
        if (stop_) return;
      }
      runLoopClosure();
    }
  }

  // ~close_loops: a loop-closure run over every keyframe so far, now, then a render (and save) with its result; for
  // the end of a mission, when the periodic run's result may be a period old.
  bool closeLoops(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    if (!loop_options_.loop_closure) {
      res.success = false;
      res.message = "loop closure is off (~loop_closure)";
      return true;
    }
    const size_t n = runLoopClosure();
    render();
    std::lock_guard<std::mutex> l(mutex_);
    res.success = n > 0;
    char text[256];
    std::snprintf(text, sizeof(text),
                  "%zu scans, %d keyframes; %d loop matches tried, %d accepted, %d removed as inconsistent, %d by the "
                  "final pass, %zu kept; %.1f s",
                  n, loop_stats_.keyframes, loop_stats_.attempts, loop_stats_.accepted,
                  loop_stats_.rejected_consistency, loop_stats_.rejected_final, loop_kept_, loop_s_);
    res.message = n > 0 ? text : "no keyframe placed yet (scans or corrected paths missing)";
    return true;
  }

  // The keyframes as placed now, through a fresh LaserLoopCloser (laser poses as its "base", so robots with different
  // laser mounts share it), and per keyframe the correction it made. Returns the keyframes it took.
  size_t runLoopClosure() {
    std::lock_guard<std::mutex> run_lock(loop_run_mutex_);  // the thread's run and the service's, one at a time
    struct Input {
      std::string robot;
      size_t index;
      double t;
      Eigen::Vector3d laser, odom_laser;  // placed by the corrected path; in the robot's odom frame
      rescue_slam::LaserScan2D scan;
      bool has_variance;
      Eigen::Vector3d variance;  // of the robot's odometry (x, y, yaw) at the keyframe, if has_variance
    };
    std::vector<Input> inputs;
    std::map<std::string, size_t> counts;
    {
      std::lock_guard<std::mutex> l(mutex_);
      for (const Placed& p : placeKeyframes()) {
        rescue_slam::LaserScan2D s;
        s.angle_min = p.k->angle_min, s.angle_increment = p.k->angle_increment;
        s.range_min = p.k->range_min, s.range_max = p.k->range_max;
        s.ranges = p.k->ranges;
        Eigen::Vector3d variance = Eigen::Vector3d::Zero();
        const bool has_variance = varianceAt(robots_.at(*p.robot), p.k->t, &variance);
        inputs.push_back({*p.robot, p.index, p.k->t, p.laser, p.k->odom_laser, std::move(s), has_variance, variance});
      }
      for (const auto& kv : robots_) counts[kv.first] = kv.second.keyframes.size();
    }
    if (inputs.empty()) return 0;
    const auto t0 = ros::WallTime::now();
    rescue_slam::LaserLoopClosureOptions lo;
    lo.max_usable_range = max_range_;
    lo.candidate_radius = loop_options_.loop_candidate_radius;
    lo.search_xy = loop_options_.loop_search_xy;
    lo.min_score = loop_options_.loop_min_score;
    rescue_slam::LaserLoopCloser closer(lo);
    std::map<std::string, const Input*> last;
    unsigned long from_covariance = 0, from_model = 0;
    const double sxy = loop_options_.loop_prior_sigma_xy, sth = loop_options_.loop_prior_sigma_theta;
    const Eigen::Matrix3d path_prior = Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
    rescue_slam::LaserPosePrior prior;
    for (const Input& in : inputs) {  // per robot in stamp order (placeKeyframes keeps each robot's order)
      // Path edges from the robot's own odometry (exact at each scan's stamp; the corrected path is sampled
      // sparsely), the corrected path as the priors that place them.
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      const auto it = last.find(in.robot);
      if (it != last.end()) {
        const Input& prev = *it->second;
        if (prev.has_variance && in.has_variance) {
          // What the odometry's own uncertainty grew by (rotation-free in position: the mean of x and y). An absolute
          // heading (a Zerg's IMU-aided scan matcher) does not grow: the LaserLoopCloser's floors hold it then.
          const Eigen::Vector3d dv = (in.variance - prev.variance).cwiseMax(0.0);
          cov(0, 0) = cov(1, 1) = 0.5 * (dv.x() + dv.y());
          cov(2, 2) = dv.z();
          ++from_covariance;
        } else {
          const Eigen::Vector3d inc = rescue_common::relativePose(prev.odom_laser, in.odom_laser);
          const double d = inc.head<2>().norm();
          cov(0, 0) = cov(1, 1) = loop_options_.loop_sigma_d * loop_options_.loop_sigma_d * d;
          cov(2, 2) = loop_options_.loop_sigma_theta * loop_options_.loop_sigma_theta * d + 0.0025 * inc.z() * inc.z();
          ++from_model;
        }
      }
      last[in.robot] = &in;
      prior.pose = in.laser;
      prior.covariance = path_prior;
      if (in.has_variance) {
        // RFID-SLAM's path is about as sure as the odometry it corrects (nav_msgs/Path carries no covariance): a
        // Zerg's corrected path (~0.1 m off) held at 1 m let the corridor's along-track slide of both Zergs' scan
        // matchers through, a Lurker's (~0.8 m off) needs its loops to hold it.
        const double sigma = std::min(
            loop_options_.loop_prior_sigma_xy,
            std::max(loop_options_.loop_prior_min_sigma_xy, std::sqrt(0.5 * (in.variance.x() + in.variance.y()))));
        prior.covariance(0, 0) = prior.covariance(1, 1) = sigma * sigma;
      }
      closer.addScan(in.robot, in.t, in.odom_laser, cov, in.scan, &prior);
    }
    // Each run is a batch over every keyframe so far: its graph is complete now, so the final consistency pass
    // (loop edges that still disagree with the converged graph are removed, worst first) applies to each run.
    closer.finish();
    std::map<std::string, std::vector<Eigen::Vector3d>> corrections;
    for (const auto& c : counts) corrections[c.first].assign(c.second, Eigen::Vector3d::Zero());
    for (const Input& in : inputs) {
      const Eigen::Vector3d looped = closer.correct(in.robot, in.t, in.odom_laser);
      corrections[in.robot][in.index] = composePose(looped, inversePose(in.laser));
    }
    // Keyframes without a corrected-path pose keep the correction of the one before them.
    for (auto& c : corrections)
      for (size_t i = 1; i < c.second.size(); ++i)
        if (c.second[i].isZero(0.0) && !c.second[i - 1].isZero(0.0)) c.second[i] = c.second[i - 1];
    if (!save_prefix_.empty()) saveLoopEdges(closer, save_prefix_ + "_loop_edges.csv");
    std::lock_guard<std::mutex> l(mutex_);
    loop_corrections_ = std::move(corrections);
    loop_stats_ = closer.stats();
    loop_kept_ = closer.loopEdges().size();
    loop_edges_from_covariance_ = from_covariance, loop_edges_from_model_ = from_model;
    loop_s_ = (ros::WallTime::now() - t0).toSec();
    ++loop_runs_;
    return inputs.size();
  }

  // The loop edges a run kept, one line each: the two keyframes (robot, stamp), the match (the newer keyframe's laser
  // pose in the older one's, m and rad), its score and fit.
  void saveLoopEdges(const rescue_slam::LaserLoopCloser& closer, const std::string& path) {
    std::ofstream f(path + ".tmp");
    f << "from_robot,from_stamp,to_robot,to_stamp,x,y,yaw,score,sigma_xy,ambiguity\n";
    f << std::fixed << std::setprecision(6);
    for (const rescue_slam::LaserLoopEdge& e : closer.loopEdges()) {
      const rescue_slam::LaserKeyframe &a = closer.keyframes()[e.from], &b = closer.keyframes()[e.to];
      f << a.agent << ',' << a.stamp << ',' << b.agent << ',' << b.stamp << ',' << e.measurement.x() << ','
        << e.measurement.y() << ',' << e.measurement.z() << ',' << e.score << ',' << e.sigma_xy << ',' << e.ambiguity
        << '\n';
    }
    f.close();
    if (!f || std::rename((path + ".tmp").c_str(), path.c_str()) != 0)
      NODELET_ERROR_THROTTLE(30.0, "global_grid: could not write %s", path.c_str());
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
    s.add("loop closure", loop_options_.loop_closure ? "on" : "off");
    if (loop_options_.loop_closure) {
      s.add("loop closure runs", loop_runs_);
      s.add("loop closure keyframes", loop_stats_.keyframes);
      s.add("loop closure keyframes skipped (few points)", loop_stats_.skipped_few_points);
      s.add("loop matches tried", loop_stats_.attempts);
      s.add("loop edges accepted", loop_stats_.accepted);
      s.add("loop edges removed as inconsistent", loop_stats_.rejected_consistency);
      s.add("loop edges removed by the final pass", loop_stats_.rejected_final);
      s.add("loop edges kept", loop_kept_);
      s.add("path edges from the odometry's covariance", loop_edges_from_covariance_);
      s.add("path edges from the model (no covariance)", loop_edges_from_model_);
      s.add("last loop closure (s)", loop_s_);
    }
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
  // Loop closure (its own thread; results under mutex_).
  GlobalGridNodeOptions loop_options_;
  std::map<std::string, std::vector<Eigen::Vector3d>> loop_corrections_;  // per robot, per keyframe index
  rescue_slam::LaserLoopClosureStats loop_stats_;
  size_t loop_kept_ = 0;
  unsigned long loop_edges_from_covariance_ = 0, loop_edges_from_model_ = 0;  // of the last run
  unsigned long loop_runs_ = 0, plain_saved_run_ = ~0ul;
  double loop_s_ = 0.0;
  std::thread loop_thread_;
  std::atomic<bool> stop_{false};
  std::mutex loop_wait_mutex_, loop_run_mutex_;
  std::condition_variable loop_wait_;
  ros::ServiceServer close_loops_srv_;
};

}  // namespace rescue_mapping

PLUGINLIB_EXPORT_CLASS(rescue_mapping::GlobalGridNodelet, nodelet::Nodelet)
