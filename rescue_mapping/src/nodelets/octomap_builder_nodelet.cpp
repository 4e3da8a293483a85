// 3D map of a robot with a tilted laser (issue 6): each "scan_tilt" (sensor_msgs/LaserScan) is placed at the robot's
// 3D pose of the same stamp ("pose3d", geometry_msgs/PoseWithCovarianceStamped, from the elevation mapper, odom
// frame) composed with the laser's mount (tf2), turned into a pcl::PointCloud, and inserted into an octomap::OcTree
// with its sensor origin (ray casting: free space too). The driving robot sweeps the scene with its fixed-tilt laser;
// every ~sweep_scans scans the assembled sweep is published ("sweep_cloud", sensor_msgs/PointCloud2, odom frame).
// Occupied voxels go to rviz as one cube list ("octomap_markers", visualization_msgs/MarkerArray, coloured by
// height); the tree is saved as a binary .bt to ~bt_path periodically and at shutdown.
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nodelet/nodelet.h>
#include <octomap/OcTree.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_mapping/node_options.h"

namespace rescue_mapping {

class OctomapBuilderNodelet : public nodelet::Nodelet {
 public:
  ~OctomapBuilderNodelet() override {
    std::lock_guard<std::mutex> l(mutex_);
    save();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const OctomapBuilderNodeOptions o = rescue_common::loadParameters(pnh, octomapBuilderParameters());
    resolution_ = o.resolution;
    max_range_ = o.max_range;
    sweep_scans_ = o.sweep_scans;
    marker_period_ = o.marker_period;
    save_period_ = o.save_period;
    bt_path_ = o.bt_path;
    const std::string& base_frame = o.base_frame;
    prefix_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    base_frame_ = rescue_common::prefixedFrame(prefix_, base_frame);
    tree_.reset(new octomap::OcTree(resolution_));
    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("sweep_cloud", 2);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("octomap_markers", 1, true);
    scan_sub_ = nh.subscribe("scan_tilt", 50, &OctomapBuilderNodelet::onScan, this);
    pose_sub_ = nh.subscribe("pose3d", 50, &OctomapBuilderNodelet::onPose, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix_.empty() ? "octomap_builder" : prefix_);
    diagnostics_->add("octomap", this, &OctomapBuilderNodelet::diagnose);
    marker_timer_ =
        nh.createWallTimer(ros::WallDuration(marker_period_), [this](const ros::WallTimerEvent&) { publishMarkers(); });
    if (save_period_ > 0)
      save_timer_ = nh.createWallTimer(ros::WallDuration(save_period_), [this](const ros::WallTimerEvent&) {
        std::lock_guard<std::mutex> l(mutex_);
        save();
      });
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
  }

 private:
  void onScan(const sensor_msgs::LaserScan::ConstPtr& s) {
    std::lock_guard<std::mutex> l(mutex_);
    scans_.push_back(s);
    while (scans_.size() > 50) scans_.pop_front(), ++unpaired_;
  }

  void onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& p) {
    std::lock_guard<std::mutex> l(mutex_);
    // The scan of the same stamp (the elevation mapper publishes one pose per scan it integrated).
    auto it = std::find_if(scans_.begin(), scans_.end(), [&](const sensor_msgs::LaserScan::ConstPtr& s) {
      return s->header.stamp == p->header.stamp;
    });
    if (it == scans_.end()) {
      ++unpaired_;
      return;
    }
    const auto scan = *it;
    scans_.erase(scans_.begin(), it + 1);
    Eigen::Isometry3d mount;
    try {
      mount = tf2::transformToEigen(tf_buffer_->lookupTransform(base_frame_, scan->header.frame_id, ros::Time(0)));
    } catch (const tf2::TransformException& e) {
      ++missing_tf_;
      NODELET_WARN_THROTTLE(5.0, "octomap_builder: no transform %s -> %s (%s)", base_frame_.c_str(),
                            scan->header.frame_id.c_str(), e.what());
      return;
    }
    Eigen::Isometry3d base;
    tf2::fromMsg(p->pose.pose, base);
    const Eigen::Isometry3d sensor = base * mount;
    if (!sensor.matrix().allFinite()) {
      ++bad_;
      return;
    }
    pcl::PointCloud<pcl::PointXYZ> cloud;
    for (size_t k = 0; k < scan->ranges.size(); ++k) {
      const double d = scan->ranges[k];
      if (!(d >= scan->range_min && d <= std::min<double>(scan->range_max, max_range_))) continue;
      const double b = scan->angle_min + k * scan->angle_increment;
      const Eigen::Vector3d e = sensor * Eigen::Vector3d(d * std::cos(b), d * std::sin(b), 0.0);
      cloud.push_back(pcl::PointXYZ(static_cast<float>(e.x()), static_cast<float>(e.y()), static_cast<float>(e.z())));
    }
    octomap::Pointcloud oc;
    oc.reserve(cloud.size());
    for (const auto& q : cloud) oc.push_back(q.x, q.y, q.z);
    const Eigen::Vector3d o = sensor.translation();
    tree_->insertPointCloud(oc, octomap::point3d(o.x(), o.y(), o.z()));
    ++inserted_;
    points_ += cloud.size();
    sweep_ += cloud;
    if (++sweep_count_ >= sweep_scans_) {
      sensor_msgs::PointCloud2 msg;
      pcl::toROSMsg(sweep_, msg);
      msg.header.stamp = scan->header.stamp;
      msg.header.frame_id = p->header.frame_id;
      cloud_pub_.publish(msg);
      sweep_.clear();
      sweep_count_ = 0;
    }
    frame_ = p->header.frame_id;
  }

  void publishMarkers() {
    std::lock_guard<std::mutex> l(mutex_);
    if (inserted_ == 0 || marker_pub_.getNumSubscribers() == 0) return;
    visualization_msgs::Marker m;
    m.header.stamp = ros::Time::now();
    m.header.frame_id = frame_;
    m.ns = "occupied";
    m.type = visualization_msgs::Marker::CUBE_LIST;
    m.scale.x = m.scale.y = m.scale.z = resolution_;
    m.pose.orientation.w = 1.0;
    m.color.a = 1.0;
    for (auto it = tree_->begin_leafs(); it != tree_->end_leafs(); ++it) {
      if (!tree_->isNodeOccupied(*it)) continue;
      geometry_msgs::Point c;
      c.x = it.getX(), c.y = it.getY(), c.z = it.getZ();
      std_msgs::ColorRGBA col;
      const double h = std::clamp((c.z + 0.1) / 2.3, 0.0, 1.0);  // floor blue to wall tops red
      col.r = static_cast<float>(h), col.g = static_cast<float>(1.0 - std::abs(2.0 * h - 1.0)),
      col.b = static_cast<float>(1.0 - h), col.a = 1.0f;
      m.points.push_back(c);
      m.colors.push_back(col);
    }
    visualization_msgs::MarkerArray a;
    a.markers.push_back(m);
    marker_pub_.publish(a);
  }

  void save() {
    if (bt_path_.empty() || inserted_ == 0) return;
    if (!tree_->writeBinary(bt_path_))
      NODELET_ERROR_THROTTLE(30.0, "octomap_builder: cannot write %s", bt_path_.c_str());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (inserted_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scan inserted yet (needs scan_tilt and pose3d)");
    else if (missing_tf_ > 0 || bad_ > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "some scans dropped");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
    s.add("scans inserted", inserted_);
    s.add("points inserted", points_);
    s.add("scans without a pose", unpaired_);
    s.add("scans without mount transform", missing_tf_);
    s.add("invalid poses", bad_);
    s.add("leaf nodes", tree_->getNumLeafNodes());
  }

  double resolution_ = 0.05, max_range_ = 4.0, marker_period_ = 2.0, save_period_ = 30.0;
  int sweep_scans_ = 20;
  std::string bt_path_, prefix_, base_frame_, frame_ = "odom";
  std::unique_ptr<octomap::OcTree> tree_;
  std::deque<sensor_msgs::LaserScan::ConstPtr> scans_;
  pcl::PointCloud<pcl::PointXYZ> sweep_;
  int sweep_count_ = 0;
  unsigned long inserted_ = 0, points_ = 0, unpaired_ = 0, missing_tf_ = 0, bad_ = 0;
  std::mutex mutex_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher cloud_pub_, marker_pub_;
  ros::Subscriber scan_sub_, pose_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer marker_timer_, save_timer_, diag_timer_;
};

}  // namespace rescue_mapping

PLUGINLIB_EXPORT_CLASS(rescue_mapping::OctomapBuilderNodelet, nodelet::Nodelet)
