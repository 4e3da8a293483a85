// The local rolling occupancy grid of a robot (thesis 6.2.1, SPEC 4.2; rescue_mapping/occupancy_grid.h): every
// "scan" (sensor_msgs/LaserScan) is inserted at the laser's pose in the odometry frame (tf2, at the scan's stamp);
// the grid (4 m at 40 mm by default) follows the robot by whole cells. Out: "local_grid" (nav_msgs/OccupancyGrid,
// odom frame) and its Gaussian-inflated planning copy "local_costmap" (same layout, 0..100, -1 never observed), into
// which the operators' map annotations (annotations_topic, rescue_msgs/MapAnnotationArray in the map frame, through
// tf map -> odom) are burnt: blocked areas lethal, free areas free, hazards at least hazard_cost.
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rescue_msgs/MapAnnotationArray.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_mapping/map_annotations.h"
#include "rescue_mapping/node_options.h"
#include "rescue_mapping/occupancy_grid.h"

namespace rescue_mapping {

class LocalGridNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const LocalGridNodeOptions n = rescue_common::loadParameters(pnh, localGridParameters());
    OccupancyGridOptions& o = options_;
    o = n.grid;
    o.width = o.height = std::max(3, static_cast<int>(std::lround(n.size / o.resolution)));
    inflation_sigma_ = n.inflation_sigma;
    publish_period_ = n.publish_period;
    max_wait_ = n.max_tf_wait;
    const std::string& odom_frame = n.odom_frame;
    prefix_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = rescue_common::prefixedFrame(prefix_, odom_frame);
    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("local_grid", 2);
    cost_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("local_costmap", 2);
    scan_sub_ = nh.subscribe("scan", 20, &LocalGridNodelet::onScan, this);
    map_frame_ = n.map_frame;
    hazard_cost_ = n.hazard_cost;
    if (!n.annotations_topic.empty())
      annotations_sub_ = nh.subscribe(n.annotations_topic, 1, &LocalGridNodelet::onAnnotations, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix_.empty() ? "local_grid" : prefix_);
    diagnostics_->add("local grid", this, &LocalGridNodelet::diagnose);
    // On ROS time: in a simulation or a bag replay the grids then follow the data, not the machine's load.
    publish_timer_ = nh.createTimer(ros::Duration(publish_period_), [this](const ros::TimerEvent&) { publish(); });
    drain_timer_ = nh.createWallTimer(ros::WallDuration(0.02), [this](const ros::WallTimerEvent&) { drain(); });
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  // Scans wait until the odometry has reached their stamp (it is published after the scan matcher has seen the
  // same scan); never block a callback thread for it.
  void onScan(const sensor_msgs::LaserScan::ConstPtr& s) {
    std::lock_guard<std::mutex> l(mutex_);
    queue_.push_back(s);
    while (queue_.size() > 50) {
      queue_.pop_front();
      ++missing_tf_;
    }
  }

  void onAnnotations(const rescue_msgs::MapAnnotationArray::ConstPtr& m) {
    std::vector<Annotation> as;
    for (const auto& a : m->annotations) {
      Annotation b;
      b.id = a.id, b.type = a.type;
      for (const auto& p : a.polygon.points) b.polygon.emplace_back(p.x, p.y);
      std::string why;
      const std::string frame = a.header.frame_id.empty() ? m->header.frame_id : a.header.frame_id;
      if (frame != map_frame_ || !validAnnotation(b, &why)) {
        ++bad_annotations_;
        NODELET_WARN_THROTTLE(10.0, "local_grid: annotation %u dropped: %s", a.id,
                              frame != map_frame_ ? ("frame " + frame + " is not " + map_frame_).c_str() : why.c_str());
        continue;
      }
      as.push_back(b);
    }
    std::lock_guard<std::mutex> l(mutex_);
    annotations_ = as;
  }

  void drain() {
    for (;;) {
      sensor_msgs::LaserScan::ConstPtr s;
      {
        std::lock_guard<std::mutex> l(mutex_);
        if (queue_.empty()) return;
        s = queue_.front();
      }
      std::string err;
      if (!tf_buffer_->canTransform(odom_frame_, s->header.frame_id, s->header.stamp, &err)) {
        std::lock_guard<std::mutex> l(mutex_);
        const ros::Time now = ros::Time::now();
        if (now - s->header.stamp > ros::Duration(max_wait_) || now < s->header.stamp - ros::Duration(max_wait_)) {
          queue_.pop_front();
          ++missing_tf_;
          NODELET_WARN_THROTTLE(5.0, "local_grid: no transform %s -> %s at a scan within %.1f s (%s); scan skipped",
                                odom_frame_.c_str(), s->header.frame_id.c_str(), max_wait_, err.c_str());
          continue;
        }
        return;  // not yet
      }
      {
        std::lock_guard<std::mutex> l(mutex_);
        queue_.pop_front();
      }
      insert(s, tf_buffer_->lookupTransform(odom_frame_, s->header.frame_id, s->header.stamp));
    }
  }

  void insert(const sensor_msgs::LaserScan::ConstPtr& s, const geometry_msgs::TransformStamped& t) {
    const Eigen::Vector3d pose(t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation));
    const std::vector<float> ranges(s->ranges.begin(), s->ranges.end());
    std::lock_guard<std::mutex> l(mutex_);
    if (!pose.allFinite() || !std::isfinite(s->angle_min) || !std::isfinite(s->angle_increment)) {
      ++bad_scans_;
      return;
    }
    if (!grid_)
      grid_.reset(new OccupancyGrid(
          options_, pose.head<2>() - 0.5 * options_.resolution * Eigen::Vector2d(options_.width, options_.height)));
    grid_->recenter(pose.x(), pose.y());
    const auto st = grid_->insertScan(pose, ranges, s->angle_min, s->angle_increment, s->range_min, s->range_max);
    ++scans_;
    rejected_beams_ += st.rejected;
    stamp_ = s->header.stamp;
  }

  nav_msgs::OccupancyGrid toMsg(const std::vector<int8_t>& data) const {
    nav_msgs::OccupancyGrid g;
    g.header.stamp = stamp_;
    g.header.frame_id = odom_frame_;
    g.info.map_load_time = stamp_;
    g.info.resolution = static_cast<float>(grid_->resolution());
    g.info.width = grid_->width();
    g.info.height = grid_->height();
    g.info.origin.position.x = grid_->origin().x();
    g.info.origin.position.y = grid_->origin().y();
    g.info.origin.orientation.w = 1.0;
    g.data = data;
    return g;
  }

  void publish() {
    std::lock_guard<std::mutex> l(mutex_);
    if (!grid_) return;
    grid_pub_.publish(toMsg(grid_->occupancyValues()));
    if (!cost_pub_.getNumSubscribers()) return;
    std::vector<int8_t> cost = planningValues(*grid_, inflation_sigma_);
    if (!annotations_.empty()) {
      try {
        const auto t = tf_buffer_->lookupTransform(map_frame_, odom_frame_, ros::Time(0));
        const Eigen::Isometry2d map_from_odom =
            Eigen::Translation2d(t.transform.translation.x, t.transform.translation.y) *
            Eigen::Rotation2Dd(tf2::getYaw(t.transform.rotation));
        annotated_cells_ = applyAnnotations(&cost, grid_->width(), grid_->height(), grid_->resolution(),
                                            grid_->origin(), map_from_odom, annotations_, hazard_cost_);
      } catch (const tf2::TransformException& e) {
        ++annotations_without_tf_;
        NODELET_WARN_THROTTLE(10.0, "local_grid: annotations not applied: no transform %s -> %s: %s",
                              map_frame_.c_str(), odom_frame_.c_str(), e.what());
      }
    }
    cost_pub_.publish(toMsg(cost));
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!grid_)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scan inserted yet");
    else if (missing_tf_ > 0 || bad_scans_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "some scans skipped");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
    s.add("scans inserted", scans_);
    s.add("scans skipped: no transform", missing_tf_);
    s.add("scans skipped: invalid", bad_scans_);
    s.add("beams rejected (NaN, negative, below range_min)", rejected_beams_);
    s.add("operator annotations", annotations_.size());
    s.add("costmap cells set by annotations", annotated_cells_);
    s.add("annotations dropped (frame, polygon)", bad_annotations_);
    s.add("costmaps without annotations (no map -> odom)", annotations_without_tf_);
  }

  OccupancyGridOptions options_;
  double inflation_sigma_ = 0.2;  // m, about half the Zerg's width (SPEC 4.2)
  double publish_period_ = 0.5;   // s
  double max_wait_ = 1.0;         // s (ROS time) a scan waits for the odometry at its stamp
  std::string prefix_, odom_frame_, map_frame_ = "map";
  int hazard_cost_ = 70;
  std::vector<Annotation> annotations_;
  int annotated_cells_ = 0;
  unsigned long bad_annotations_ = 0, annotations_without_tf_ = 0;
  ros::Subscriber annotations_sub_;
  std::unique_ptr<OccupancyGrid> grid_;
  ros::Time stamp_;
  unsigned long scans_ = 0, missing_tf_ = 0, bad_scans_ = 0, rejected_beams_ = 0;
  std::mutex mutex_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher grid_pub_, cost_pub_;
  ros::Subscriber scan_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::Timer publish_timer_;
  ros::WallTimer diag_timer_, drain_timer_;
  std::deque<sensor_msgs::LaserScan::ConstPtr> queue_;
};

}  // namespace rescue_mapping

PLUGINLIB_EXPORT_CLASS(rescue_mapping::LocalGridNodelet, nodelet::Nodelet)
