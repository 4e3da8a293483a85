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
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <rescue_msgs/ElevationMap.h>
#include <rescue_msgs/RfidEdge.h>

#include "rescue_mapping/elevation_map.h"
#include "rescue_mapping/global_elevation.h"
#include "rescue_mapping/map_images.h"
#include "rescue_mapping/pose3d_tracker.h"
#include "rescue_slam/ros_frames.h"

namespace rescue_mapping {

namespace {
double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}
}  // namespace

class ElevationMapperNodelet : public nodelet::Nodelet {
 public:
  ~ElevationMapperNodelet() override {
    std::lock_guard<std::mutex> l(mutex_);
    if (map_) writeImages();
  }

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    ElevationMapOptions& m = map_options_;
    pnh.param("cell_size", m.cell_size, m.cell_size);
    pnh.param("cells", m.cells, m.cells);
    pnh.param("gate_c", m.gate_c, m.gate_c);
    pnh.param("gate_with_observation_variance", m.gate_with_observation_variance, m.gate_with_observation_variance);
    pnh.param("sigma_range", m.sigma_range, m.sigma_range);
    double deg = m.sigma_tilt * 180.0 / M_PI;
    pnh.param("sigma_tilt_deg", deg, deg);
    m.sigma_tilt = deg * M_PI / 180.0;
    pnh.param("variance_per_meter", m.variance_per_meter, m.variance_per_meter);
    pnh.param("variance_per_radian", m.variance_per_radian, m.variance_per_radian);
    pnh.param("range_min", m.range_min, m.range_min);
    pnh.param("range_max", m.range_max, m.range_max);
    Pose3DTrackerOptions& t = tracker_options_;
    deg = t.sigma_pitch * 180.0 / M_PI;
    pnh.param("sigma_pitch_deg", deg, deg);
    t.sigma_pitch = deg * M_PI / 180.0;
    deg = t.sigma_yaw * 180.0 / M_PI;
    pnh.param("sigma_yaw_deg", deg, deg);
    t.sigma_yaw = deg * M_PI / 180.0;
    pnh.param("sigma_distance_per_meter", t.sigma_distance_per_meter, t.sigma_distance_per_meter);
    pnh.param("correction_gate", t.correction_gate, t.correction_gate);
    pnh.param("ground_max_spread", t.ground_max_spread, t.ground_max_spread);
    pnh.param("height_correction", height_correction_, height_correction_);
    pnh.param("recenter_margin", recenter_margin_, recenter_margin_);
    pnh.param("publish_period", publish_period_, publish_period_);
    pnh.param("global_period", global_period_, global_period_);
    pnh.param("image_prefix", image_prefix_, image_prefix_);
    pnh.param("image_period", image_period_, image_period_);
    pnh.param("image_height_min", image_h_min_, image_h_min_);
    pnh.param("image_height_max", image_h_max_, image_h_max_);
    pnh.param("max_scan_age", max_scan_age_, max_scan_age_);
    std::string odom_frame = "odom", base_frame = "base_link", map_frame = "/map", path_topic;
    pnh.param("odom_frame", odom_frame, odom_frame);
    pnh.param("base_frame", base_frame, base_frame);
    pnh.param("map_frame", map_frame, map_frame);
    prefix_ = rescue_slam::tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = rescue_slam::prefixedFrame(prefix_, odom_frame);
    base_frame_ = rescue_slam::prefixedFrame(prefix_, base_frame);
    map_frame_ = rescue_slam::prefixedFrame(prefix_, map_frame);
    path_topic = "/station/" + prefix_ + "/corrected_path";
    pnh.param("corrected_path_topic", path_topic, path_topic);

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
    edge_sub_ = nh.subscribe("rfid/edges", 20, &ElevationMapperNodelet::onEdge, this);
    path_sub_ = nh.subscribe(path_topic, 2, &ElevationMapperNodelet::onPath, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix_.empty() ? "elevation_mapper" : prefix_);
    diagnostics_->add("elevation map", this, &ElevationMapperNodelet::diagnose);
    publish_timer_ = nh.createWallTimer(ros::WallDuration(publish_period_), [this](const ros::WallTimerEvent&) { publish(); });
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    if (global_period_ > 0)
      global_timer_ = nh.createWallTimer(ros::WallDuration(global_period_), [this](const ros::WallTimerEvent&) { mergeGlobal(); });
    if (image_period_ > 0 && !image_prefix_.empty())
      image_timer_ = nh.createWallTimer(ros::WallDuration(image_period_), [this](const ros::WallTimerEvent&) {
        std::lock_guard<std::mutex> l(mutex_);
        if (map_) writeImages();
      });
  }

 private:
  struct OdomSample {
    double t;
    Eigen::Vector3d pose;  // x, y, yaw in the odom frame
  };

  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    const Eigen::Vector3d p(m->pose.pose.position.x, m->pose.pose.position.y, yawOf(m->pose.pose.orientation));
    if (!p.allFinite()) {
      ++bad_input_;
      NODELET_WARN_THROTTLE(5.0, "elevation_mapper: non-finite odometry dropped");
      return;
    }
    if (!odom_.empty() && m->header.stamp.toSec() < odom_.back().t) return;  // out of order
    odom_.push_back({m->header.stamp.toSec(), p});
    while (odom_.size() > 2 && odom_.back().t - odom_.front().t > 900.0) odom_.pop_front();
  }

  void onImu(const sensor_msgs::Imu::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    tf2::Quaternion q(m->orientation.x, m->orientation.y, m->orientation.z, m->orientation.w);
    if (!std::isfinite(q.x()) || !std::isfinite(q.w()) || q.length2() < 0.5) {
      ++bad_input_;
      NODELET_WARN_THROTTLE(5.0, "elevation_mapper: IMU orientation invalid, dropped");
      return;
    }
    double roll, pitch, yaw;
    tf2::Matrix3x3(q).getRPY(roll, pitch, yaw);
    roll_ = roll, pitch_ = pitch;
    have_imu_ = true;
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
    std::lock_guard<std::mutex> l(mutex_);
    if (odom_.empty() || !have_imu_) {
      ++waiting_;
      return;
    }
    // The robot's pose at the scan: the last odometry sample; a scan far from it (odometry stalled) is skipped.
    const OdomSample& o = odom_.back();
    if (std::abs(s->header.stamp.toSec() - o.t) > max_scan_age_) {
      ++stale_;
      NODELET_WARN_THROTTLE(5.0, "elevation_mapper: odometry %.2f s away from the scan; skipped", s->header.stamp.toSec() - o.t);
      return;
    }
    Eigen::Isometry3d mnt;
    if (!mount(s->header.frame_id, &mnt)) return;
    if (!std::isfinite(s->angle_min) || !std::isfinite(s->angle_increment)) {
      ++bad_input_;
      return;
    }
    if (!map_) {
      map_.reset(new ElevationMap(map_options_, o.pose.head<2>()));
      tracker_.reset(new Pose3DTracker(tracker_options_, Eigen::Vector3d(o.pose.x(), o.pose.y(), 0.0)));
      last_pose_ = o.pose;
      anchor_ = Anchor{o.t, o.pose, "start"};
    }
    const double delta = (o.pose.head<2>() - last_pose_.head<2>()).norm();
    const double turn = std::remainder(o.pose.z() - last_pose_.z(), 2.0 * M_PI);
    last_pose_ = o.pose;
    // REP 103 pitch is nose down; the tracker's phi climbs.
    tracker_->predict(delta, -pitch_, o.pose.z());
    tracker_->setPlanarPosition(o.pose.x(), o.pose.y());
    if (height_correction_) corrections_ += tracker_->correctFromMap(*map_);
    map_->addMotion(delta, turn);
    const Eigen::Vector3d q = tracker_->position();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = q;
    base.linear() = (Eigen::AngleAxisd(o.pose.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(roll_, Eigen::Vector3d::UnitX())).toRotationMatrix();
    if (map_->recenterIfNear(q.x(), q.y(), recenter_margin_)) ++recentered_;
    std::vector<float> ranges(s->ranges.begin(), s->ranges.end());
    for (float& r : ranges)
      if (r < s->range_min || r > s->range_max) r = std::numeric_limits<float>::quiet_NaN();
    const auto st = map_->insertScan(base * mnt, ranges, s->angle_min, s->angle_increment, tracker_->covariance()(2, 2));
    ++scans_;
    beams_rejected_ += st.rejected;
    geometry_msgs::PoseWithCovarianceStamped p;
    p.header.stamp = s->header.stamp;
    p.header.frame_id = odom_frame_;
    p.pose.pose = tf2::toMsg(base);
    const Eigen::Matrix3d& c = tracker_->covariance();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p.pose.covariance[i * 6 + j] = c(i, j);
    pose_pub_.publish(p);
  }

  struct Anchor {
    double t;
    Eigen::Vector3d pose;  // odom
    std::string id;
  };

  void onEdge(const rescue_msgs::RfidEdge::ConstPtr& e) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!map_ || odom_.empty()) return;
    // The cells mapped since the previous read hang on that read; this read starts the next patch.
    Eigen::Vector3d at;
    if (!odomAt(e->t_to.toSec(), &at)) {
      ++bad_input_;
      return;
    }
    patches_.push_back(cutPatch(*map_, map_->takeTouched(), anchor_.id, anchor_.pose));
    anchor_times_[anchor_.id] = anchor_.t;
    anchor_ = Anchor{e->t_to.toSec(), at, e->to_uid + "@" + std::to_string(e->t_to.toSec())};
  }

  bool odomAt(double t, Eigen::Vector3d* pose) const {
    if (odom_.empty()) return false;
    auto it = std::lower_bound(odom_.begin(), odom_.end(), t, [](const OdomSample& s, double v) { return s.t < v; });
    if (it == odom_.end()) --it;
    if (it != odom_.begin() && std::abs((it - 1)->t - t) < std::abs(it->t - t)) --it;
    if (std::abs(it->t - t) > 1.0) return false;
    *pose = it->pose;
    return true;
  }

  void onPath(const nav_msgs::Path::ConstPtr& p) {
    std::lock_guard<std::mutex> l(mutex_);
    path_ = p;
  }

  void mergeGlobal() {
    std::lock_guard<std::mutex> l(mutex_);
    if (!map_ || !path_ || path_->poses.empty()) return;
    // The patch being built so far counts too (cut without clearing it).
    std::vector<ElevationPatch> patches = patches_;
    patches.push_back(cutPatch(*map_, map_->touchedCells(), anchor_.id, anchor_.pose));
    auto times = anchor_times_;
    times[anchor_.id] = anchor_.t;
    std::map<std::string, Eigen::Vector3d> corrected;
    for (const auto& kv : times) {
      const auto& poses = path_->poses;
      auto it = std::lower_bound(poses.begin(), poses.end(), kv.second,
                                 [](const geometry_msgs::PoseStamped& s, double v) { return s.header.stamp.toSec() < v; });
      if (it == poses.end()) --it;
      if (std::abs(it->header.stamp.toSec() - kv.second) > 2.0) continue;  // the path does not reach it yet
      corrected[kv.first] = Eigen::Vector3d(it->pose.position.x, it->pose.position.y, yawOf(it->pose.orientation));
    }
    GlobalElevationStats st;
    ElevationMapOptions o = map_options_;
    global_.reset(new ElevationMap(mergePatches(patches, corrected, o, &st)));
    global_stats_ = st;
    global_pub_.publish(toMsg(*global_, false, map_frame_, path_->header.stamp));
    global_cloud_pub_.publish(toCloud(*global_, map_frame_, path_->header.stamp));
  }

  rescue_msgs::ElevationMap toMsg(const ElevationMap& m, bool smoothed, const std::string& frame, const ros::Time& stamp) const {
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
    if (!map_) return;
    const auto t0 = ros::WallTime::now();
    map_->updateSmoothing();
    smoothing_ms_ = (ros::WallTime::now() - t0).toSec() * 1e3;
    const ros::Time stamp = odom_.empty() ? ros::Time::now() : ros::Time(odom_.back().t);
    if (map_pub_.getNumSubscribers()) map_pub_.publish(toMsg(*map_, false, odom_frame_, stamp));
    if (smoothed_pub_.getNumSubscribers()) smoothed_pub_.publish(toMsg(*map_, true, odom_frame_, stamp));
    if (cloud_pub_.getNumSubscribers()) cloud_pub_.publish(toCloud(*map_, odom_frame_, stamp));
  }

  void writeImages() {
    if (image_prefix_.empty()) return;
    std::string err;
    ElevationMap m = *map_;
    m.updateSmoothing();
    bool ok = writePng(image_prefix_ + "_height.png", heightImage(m, false, image_h_min_, image_h_max_), &err) &&
              writePng(image_prefix_ + "_height_smoothed.png", heightImage(m, true, image_h_min_, image_h_max_), &err) &&
              writePng(image_prefix_ + "_sigma.png", sigmaImage(m, 0.10), &err);
    if (ok && global_) ok = writePng(image_prefix_ + "_global_height.png", heightImage(*global_, true, image_h_min_, image_h_max_), &err);
    if (!ok) NODELET_ERROR_THROTTLE(30.0, "elevation_mapper: %s", err.c_str());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> l(mutex_);
    if (!map_) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for odometry, IMU and scans");
    else if (missing_tf_ > 0 && scans_ == 0) s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no laser mount transform");
    else if (bad_input_ > 0 || stale_ > 0) s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "some input dropped");
    else s.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
    s.add("scans integrated", scans_);
    s.add("beams rejected (NaN, out of range)", beams_rejected_);
    s.add("scans without odometry/IMU yet", waiting_);
    s.add("scans skipped: odometry too old", stale_);
    s.add("scans skipped: no mount transform", missing_tf_);
    s.add("bad odometry/IMU messages", bad_input_);
    s.add("height corrections from the map", corrections_);
    s.add("map recentred", recentered_);
    s.add("incremental smoothing (ms)", smoothing_ms_);
    s.add("patches", patches_.size());
    s.add("global map: patches placed", global_stats_.placed);
    s.add("global map: patches without corrected anchor", global_stats_.missing_anchor);
    if (tracker_) {
      s.add("height (m)", tracker_->position().z());
      s.add("height sigma (m)", std::sqrt(tracker_->covariance()(2, 2)));
    }
  }

  ElevationMapOptions map_options_;
  Pose3DTrackerOptions tracker_options_;
  bool height_correction_ = true;
  double recenter_margin_ = 4.5;      // m
  double publish_period_ = 1.0;       // s
  double global_period_ = 5.0;        // s
  double image_period_ = 0.0;         // s
  double max_scan_age_ = 0.5;         // s
  double image_h_min_ = -0.05, image_h_max_ = 0.40;
  std::string image_prefix_;
  std::string prefix_, odom_frame_, base_frame_, map_frame_;
  std::unique_ptr<ElevationMap> map_, global_;
  std::unique_ptr<Pose3DTracker> tracker_;
  std::deque<OdomSample> odom_;
  Eigen::Vector3d last_pose_ = Eigen::Vector3d::Zero();
  double roll_ = 0.0, pitch_ = 0.0;
  bool have_imu_ = false;
  std::map<std::string, Eigen::Isometry3d> mounts_;
  Anchor anchor_{0.0, Eigen::Vector3d::Zero(), "start"};
  std::vector<ElevationPatch> patches_;
  std::map<std::string, double> anchor_times_;
  nav_msgs::Path::ConstPtr path_;
  GlobalElevationStats global_stats_;
  unsigned long scans_ = 0, beams_rejected_ = 0, waiting_ = 0, stale_ = 0, missing_tf_ = 0, bad_input_ = 0,
                corrections_ = 0, recentered_ = 0;
  double smoothing_ms_ = 0.0;
  std::mutex mutex_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher map_pub_, smoothed_pub_, global_pub_, cloud_pub_, global_cloud_pub_, pose_pub_;
  ros::Subscriber odom_sub_, imu_sub_, scan_sub_, edge_sub_, path_sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer publish_timer_, diag_timer_, global_timer_, image_timer_;
};

}  // namespace rescue_mapping

PLUGINLIB_EXPORT_CLASS(rescue_mapping::ElevationMapperNodelet, nodelet::Nodelet)
