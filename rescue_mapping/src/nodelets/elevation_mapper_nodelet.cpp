// Real-time elevation mapping on a robot with a tilted laser (thesis 5.3; rescue_mapping/elevation_map.h): the
// tilted scans ("scan_tilt", sensor_msgs/LaserScan) go into the local ElevationMap in the odometry frame at the pose
// of the 3D tracker (planar position and heading from "odom", nav_msgs/Odometry; pitch and roll from "imu/data",
// sensor_msgs/Imu; height by eqs 5.19-5.25, corrected by the map under the robot); the laser's mount comes from tf2.
// Out: "elevation_map" and "elevation_map_smoothed" (rescue_msgs/ElevationMap, odom frame), "elevation_cloud"
// (sensor_msgs/PointCloud2 of the known cells, for rviz), "pose3d" (geometry_msgs/PoseWithCovarianceStamped, per
// scan, at the scan's stamp). The globally consistent map (global_elevation.h): at each of the agent's RFID reads
// ("rfid/edges") the cells mapped since the previous read become a patch anchored at that read; with the station's
// corrected trajectory of the agent (~corrected_path_topic, nav_msgs/Path) the patches are re-placed and merged into
// "elevation_map_global" (map frame). Height, sigma and global images as PNG under ~image_prefix.
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <rescue_msgs/ElevationMap.h>
#include <rescue_msgs/RfidEdge.h>

#include "rescue_common/ros_conversions.h"
#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_pace.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_mapping/elevation_mapper.h"
#include "rescue_mapping/map_images.h"
#include "rescue_mapping/node_options.h"

namespace rescue_mapping {

class ElevationMapperNodelet : public nodelet::Nodelet {
 public:
  ~ElevationMapperNodelet() override {
    std::lock_guard<std::mutex> l(mutex_);
    if (mapper_.started()) writeImages();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, elevationMapperParameters());
    mapper_ = ElevationMapper(o_.mapper);
    prefix_ = rescue_common::tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = rescue_common::prefixedFrame(prefix_, o_.odom_frame);
    base_frame_ = rescue_common::prefixedFrame(prefix_, o_.base_frame);
    map_frame_ = rescue_common::prefixedFrame(prefix_, o_.map_frame);
    const std::string path_topic =
        o_.corrected_path_topic.empty() ? "/station/" + prefix_ + "/corrected_path" : o_.corrected_path_topic;

    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    map_pub_ = nh.advertise<rescue_msgs::ElevationMap>("elevation_map", 2);
    smoothed_pub_ = nh.advertise<rescue_msgs::ElevationMap>("elevation_map_smoothed", 2);
    global_pub_ = nh.advertise<rescue_msgs::ElevationMap>("elevation_map_global", 1, true);
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("elevation_cloud", 2);
    global_cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("elevation_cloud_global", 1, true);
    pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose3d", 20);
    odom_sub_ = nh.subscribe("odom", 100, &ElevationMapperNodelet::onOdom, this);
    imu_sub_ = nh.subscribe("imu/data", 200, &ElevationMapperNodelet::onImu, this);
    scan_sub_ = nh.subscribe("scan_tilt", 20, &ElevationMapperNodelet::onScan, this);
    pace_.init(nh, getName(), scan_sub_);
    edge_sub_ = nh.subscribe("rfid/edges", 20, &ElevationMapperNodelet::onEdge, this);
    path_sub_ = nh.subscribe(path_topic, 2, &ElevationMapperNodelet::onPath, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix_.empty() ? "elevation_mapper" : prefix_);
    diagnostics_->add("elevation map", this, &ElevationMapperNodelet::diagnose);
    publish_timer_ =
        nh.createWallTimer(ros::WallDuration(o_.publish_period), [this](const ros::WallTimerEvent&) { publish(); });
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    if (o_.global_period > 0)
      global_timer_ = nh.createWallTimer(ros::WallDuration(o_.global_period),
                                         [this](const ros::WallTimerEvent&) { mergeGlobal(); });
    if (o_.image_period > 0 && !o_.image_prefix.empty())
      image_timer_ = nh.createWallTimer(ros::WallDuration(o_.image_period), [this](const ros::WallTimerEvent&) {
        std::lock_guard<std::mutex> l(mutex_);
        if (mapper_.started()) writeImages();
      });
  }

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!mapper_.addOdometry(m->header.stamp.toSec(), rescue_common::planarPose(m->pose.pose)))
      NODELET_WARN_THROTTLE(5.0, "elevation_mapper: non-finite or out-of-order odometry dropped");
    publishPoses();
  }

  void onImu(const sensor_msgs::Imu::ConstPtr& m) {
    tf2::Quaternion q(m->orientation.x, m->orientation.y, m->orientation.z, m->orientation.w);
    std::lock_guard<std::mutex> l(mutex_);
    if (!std::isfinite(q.x()) || !std::isfinite(q.w()) || q.length2() < 0.5) {
      ++bad_imu_;
      NODELET_WARN_THROTTLE(5.0, "elevation_mapper: IMU orientation invalid, dropped");
      return;
    }
    double roll, pitch, yaw;
    tf2::Matrix3x3(q).getRPY(roll, pitch, yaw);
    mapper_.addAttitude(m->header.stamp.toSec(), roll, pitch);
    publishPoses();
  }

  bool mount(const std::string& frame, Eigen::Isometry3d* out) {
    auto it = mounts_.find(frame);
    if (it != mounts_.end()) {
      *out = it->second;
      return true;
    }
    try {
      const auto t = tf_buffer_->lookupTransform(base_frame_, frame, ros::Time(0));
      mounts_[frame] = tf2::transformToEigen(t);
      *out = mounts_[frame];
      return true;
    } catch (const tf2::TransformException& e) {
      ++missing_tf_;
      NODELET_WARN_THROTTLE(5.0, "elevation_mapper: no transform %s -> %s (%s); scan skipped", base_frame_.c_str(),
                            frame.c_str(), e.what());
      return false;
    }
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& s) {
    handleScan(s);
    pace_.processed(s->header.stamp);
  }

  void handleScan(const sensor_msgs::LaserScan::ConstPtr& s) {
    std::lock_guard<std::mutex> l(mutex_);
    Eigen::Isometry3d mnt;
    if (!mount(s->header.frame_id, &mnt)) return;
    const double t = s->header.stamp.toSec();
    mapper_.addScan(t, mnt, s->ranges, s->angle_min, s->angle_increment, s->range_min, s->range_max);
    publishPoses();
  }

  // The 3D pose of every scan inserted since the last call (scans wait for odometry and attitude of their time).
  void publishPoses() {
    for (const ElevationMapper::ProcessedScan& r : mapper_.takeProcessed()) {
      if (r.result == ElevationMapper::ScanResult::STALE) {
        NODELET_WARN_THROTTLE(5.0, "elevation_mapper: no odometry within %.2f s of a scan; skipped",
                              o_.mapper.max_scan_age);
        continue;
      }
      geometry_msgs::PoseWithCovarianceStamped p;
      p.header.stamp = ros::Time(r.t);
      p.header.frame_id = odom_frame_;
      p.pose.pose = tf2::toMsg(r.base);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.pose.covariance[i * 6 + j] = r.covariance(i, j);
      pose_pub_.publish(p);
    }
  }

  void onEdge(const rescue_msgs::RfidEdge::ConstPtr& e) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!mapper_.started()) return;
    mapper_.anchor(e->to_uid + "@" + std::to_string(e->t_to.toSec()), e->t_to.toSec());
  }

  void onPath(const nav_msgs::Path::ConstPtr& p) {
    std::lock_guard<std::mutex> l(mutex_);
    path_ = p;
  }

  void mergeGlobal() {
    std::lock_guard<std::mutex> l(mutex_);
    if (!mapper_.started() || !path_ || path_->poses.empty()) return;
    const auto& poses = path_->poses;
    auto corrected = [&poses](double t, Eigen::Vector3d* out) {
      auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const geometry_msgs::PoseStamped& s, double v) {
        return s.header.stamp.toSec() < v;
      });
      if (it == poses.end()) --it;
      if (std::abs(it->header.stamp.toSec() - t) > 2.0) return false;  // the path does not reach it yet
      *out = rescue_common::planarPose(it->pose);
      return true;
    };
    GlobalElevationStats st;
    global_.reset(new ElevationMap(mapper_.mergeGlobal(corrected, &st)));
    global_stats_ = st;
    global_pub_.publish(toMsg(*global_, false, map_frame_, path_->header.stamp));
    global_cloud_pub_.publish(toCloud(*global_, map_frame_, path_->header.stamp));
  }

  rescue_msgs::ElevationMap toMsg(const ElevationMap& m, bool smoothed, const std::string& frame,
                                  const ros::Time& stamp) const {
    rescue_msgs::ElevationMap msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = frame;
    msg.resolution = static_cast<float>(m.cellSize());
    msg.width = msg.height = static_cast<uint32_t>(m.cells());
    msg.origin.position.x = m.origin().x();
    msg.origin.position.y = m.origin().y();
    msg.origin.orientation.w = 1.0;
    const size_t n = static_cast<size_t>(m.cells()) * m.cells();
    msg.heights.resize(n);
    msg.variances.resize(n);
    msg.last_update.resize(n);
    for (int j = 0; j < m.cells(); ++j)
      for (int i = 0; i < m.cells(); ++i) {
        const size_t k = static_cast<size_t>(j) * m.cells() + i;
        const ElevationCell& c = m.cell(i, j);
        msg.heights[k] = smoothed ? c.smoothed : c.height;
        msg.variances[k] = static_cast<float>(m.inflatedVariance(i, j));
        msg.last_update[k] = c.known() ? c.travelled_at_update : std::numeric_limits<float>::quiet_NaN();
      }
    return msg;
  }

  sensor_msgs::PointCloud2 toCloud(const ElevationMap& m, const std::string& frame, const ros::Time& stamp) const {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    for (int j = 0; j < m.cells(); ++j)
      for (int i = 0; i < m.cells(); ++i) {
        const ElevationCell& c = m.cell(i, j);
        const float h = std::isnan(c.smoothed) ? c.height : c.smoothed;
        if (std::isnan(h)) continue;
        const Eigen::Vector2d x = m.cellCenter(i, j);
        pcl::PointXYZI p;
        p.x = static_cast<float>(x.x()), p.y = static_cast<float>(x.y()), p.z = h;
        p.intensity = static_cast<float>(std::sqrt(std::max(0.0, m.inflatedVariance(i, j))));
        cloud.push_back(p);
      }
    sensor_msgs::PointCloud2 out;
    pcl::toROSMsg(cloud, out);
    out.header.stamp = stamp;
    out.header.frame_id = frame;
    return out;
  }

  void publish() {
    std::lock_guard<std::mutex> l(mutex_);
    if (!mapper_.started()) return;
    ElevationMap& map = mapper_.map();
    const auto t0 = ros::WallTime::now();
    map.updateSmoothing();
    smoothing_ms_ = (ros::WallTime::now() - t0).toSec() * 1e3;
    const ros::Time stamp(mapper_.lastOdometryTime());
    if (map_pub_.getNumSubscribers()) map_pub_.publish(toMsg(map, false, odom_frame_, stamp));
    if (smoothed_pub_.getNumSubscribers()) smoothed_pub_.publish(toMsg(map, true, odom_frame_, stamp));
    if (cloud_pub_.getNumSubscribers()) cloud_pub_.publish(toCloud(map, odom_frame_, stamp));
  }

  void writeImages() {
    if (o_.image_prefix.empty()) return;
    std::string err;
    ElevationMap m = mapper_.map();
    m.updateSmoothing();
    const std::string& prefix = o_.image_prefix;
    const double lo = o_.image_height_min, hi = o_.image_height_max;
    bool ok = writePng(prefix + "_height.png", heightImage(m, false, lo, hi), &err) &&
              writePng(prefix + "_height_smoothed.png", heightImage(m, true, lo, hi), &err) &&
              writePng(prefix + "_sigma.png", sigmaImage(m, 0.10), &err);
    if (ok && global_) ok = writePng(prefix + "_global_height.png", heightImage(*global_, true, lo, hi), &err);
    if (!ok) NODELET_ERROR_THROTTLE(30.0, "elevation_mapper: %s", err.c_str());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    const ElevationMapperStats& st = mapper_.stats();
    if (!mapper_.started())
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for odometry, IMU and scans");
    else if (missing_tf_ > 0 && st.scans == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no laser mount transform");
    else if (st.bad_input + bad_imu_ > 0 || st.stale + st.out_of_order > 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "some input dropped");
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
    s.add("scans integrated", st.scans);
    s.add("beams rejected (NaN, out of range)", st.beams_rejected);
    s.add("scans without odometry/IMU yet", st.waiting);
    s.add("scans skipped: no odometry near them", st.stale);
    s.add("scans skipped: out of order", st.out_of_order);
    s.add("scans waiting for odometry and attitude", mapper_.queued());
    s.add("scans skipped: no mount transform", missing_tf_);
    s.add("bad odometry/IMU messages", st.bad_input + bad_imu_);
    s.add("height corrections from the map", st.corrections);
    s.add("map recentred", st.recentered);
    s.add("incremental smoothing (ms)", smoothing_ms_);
    s.add("patches", mapper_.patches());
    s.add("RFID reads not placed (no odometry then)", st.anchors_unplaced);
    s.add("global map: patches placed", global_stats_.placed);
    s.add("global map: patches without corrected anchor", global_stats_.missing_anchor);
    if (mapper_.started()) {
      s.add("height (m)", mapper_.tracker().position().z());
      s.add("height sigma (m)", std::sqrt(mapper_.tracker().covariance()(2, 2)));
    }
  }

  ElevationMapperNodeOptions o_;
  ElevationMapper mapper_;
  std::string prefix_, odom_frame_, base_frame_, map_frame_;
  std::unique_ptr<ElevationMap> global_;
  std::map<std::string, Eigen::Isometry3d> mounts_;
  nav_msgs::Path::ConstPtr path_;
  GlobalElevationStats global_stats_;
  unsigned long missing_tf_ = 0, bad_imu_ = 0;
  double smoothing_ms_ = 0.0;
  std::mutex mutex_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher map_pub_, smoothed_pub_, global_pub_, cloud_pub_, global_cloud_pub_, pose_pub_;
  ros::Subscriber odom_sub_, imu_sub_, scan_sub_, edge_sub_, path_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer publish_timer_, diag_timer_, global_timer_, image_timer_;
  rescue_common::PaceReporter pace_;
};

}  // namespace rescue_mapping

PLUGINLIB_EXPORT_CLASS(rescue_mapping::ElevationMapperNodelet, nodelet::Nodelet)
