// Evidence extraction on a robot (thesis 7.2; rescue_victim/evidence.h): every colour image ("camera_color/image_raw",
// bgr8 or rgb8) with the thermal image nearest in time ("camera_thermal/image_raw", mono8) gives skin, heat, motion
// and face frames; the latest planar scan ("scan") places them through tf and both cameras' camera_info. Motion is
// reported only while the robot stands still: neither the "odom" twist nor the pose change odom <- base_link in tf
// between two images says it moves (an unknown pose counts as moving). Out: "victim/evidence"
// (rescue_msgs/EvidenceFrameArray, header of the colour image, centres in its frame). Bad input (wrong encoding or
// size, missing or mismatched camera_info, a uniform thermal image, no scan or transform) is counted in diagnostics and
// leaves out only what it affects: frames that cannot be placed are published with NaN centres, never dropped silently.
#include <deque>
#include <memory>
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <rescue_msgs/EvidenceFrameArray.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_victim/evidence.h"
#include "rescue_victim/node_options.h"
#include "victim_conversions.h"

namespace rescue_victim {

class EvidenceExtractorNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    o_ = rescue_common::loadParameters(pnh, evidenceExtractorParameters());
    o_.extractor.face.rotations.clear();
    for (double r : o_.face_rotations) {
      const int deg = static_cast<int>(std::lround(r));
      if (deg != 0 && deg != 90 && deg != -90)
        throw std::runtime_error("evidence_extractor: face_rotations may hold 0, 90 and -90 only, not " +
                                 std::to_string(r));
      o_.extractor.face.rotations.push_back(deg);
    }
    extractor_.reset(new EvidenceExtractor(o_.extractor));
    std::string error;
    if (!extractor_->loadFaces(&error)) {
      face_error_ = error;
      NODELET_ERROR("evidence_extractor: %s; running without face evidence", error.c_str());
    }
    const std::string prefix = rescue_common::tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = rescue_common::prefixedFrame(prefix, o_.odom_frame);
    base_frame_ = rescue_common::prefixedFrame(prefix, o_.base_frame);
    tf_.reset(new tf2_ros::Buffer(ros::Duration(10.0)));
    listener_.reset(new tf2_ros::TransformListener(*tf_));
    pub_ = nh.advertise<rescue_msgs::EvidenceFrameArray>("victim/evidence", 10);
    color_sub_ = nh.subscribe("camera_color/image_raw", 2, &EvidenceExtractorNodelet::onColor, this);
    thermal_sub_ = nh.subscribe("camera_thermal/image_raw", 4, &EvidenceExtractorNodelet::onThermal, this);
    color_info_sub_ = nh.subscribe("camera_color/camera_info", 2, &EvidenceExtractorNodelet::onColorInfo, this);
    thermal_info_sub_ = nh.subscribe("camera_thermal/camera_info", 2, &EvidenceExtractorNodelet::onThermalInfo, this);
    scan_sub_ = nh.subscribe("scan", 2, &EvidenceExtractorNodelet::onScan, this);
    odom_sub_ = nh.subscribe(o_.odom_topic, 5, &EvidenceExtractorNodelet::onOdom, this);
    diag_.setHardwareID(nh.getNamespace() + " evidence_extractor");
    diag_.add("evidence extraction", this, &EvidenceExtractorNodelet::diagnose);
    diag_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diag_.update(); });
  }

 private:
  void onThermal(const sensor_msgs::ImageConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m->encoding != sensor_msgs::image_encodings::MONO8 && m->encoding != sensor_msgs::image_encodings::TYPE_8UC1) {
      ++rejected_thermal_;
      NODELET_WARN_THROTTLE(10.0, "evidence_extractor: thermal image encoding %s is not mono8; ignored",
                            m->encoding.c_str());
      return;
    }
    thermal_seen_ = true;
    thermal_.push_back(m);
    while (thermal_.size() > 4) thermal_.pop_front();
    // The colour image waiting for this partner (cameras publish in either order).
    if (pending_ && std::abs((pending_->header.stamp - m->header.stamp).toSec()) <= o_.max_pair_age) {
      const sensor_msgs::ImageConstPtr c = pending_;
      pending_.reset();
      process(c);
    }
  }
  void onColorInfo(const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    color_info_ = m;
  }
  void onThermalInfo(const sensor_msgs::CameraInfoConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    thermal_info_ = m;
  }
  void onScan(const sensor_msgs::LaserScanConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    scan_ = m;
  }
  void onOdom(const nav_msgs::OdometryConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto& t = m->twist.twist;
    twist_moving_ = std::hypot(t.linear.x, t.linear.y) > o_.moving_speed || std::abs(t.angular.z) > o_.moving_turn_rate;
  }

  // Ego-motion from tf: the pose change since the previous image faster than moving_speed / moving_turn_rate.
  bool movedSinceLastImage(const ros::Time& stamp) {
    Eigen::Isometry3d pose;
    try {
      pose = tf2::transformToEigen(tf_->lookupTransform(odom_frame_, base_frame_, stamp, ros::Duration(0.05)));
    } catch (const tf2::TransformException& e) {
      ++no_pose_;
      last_tf_error_ = e.what();
      has_last_pose_ = false;
      return true;  // unknown: no motion evidence rather than false motion
    }
    bool moved = true;
    if (has_last_pose_) {
      const double dt = std::max(1e-3, (stamp - last_pose_stamp_).toSec());
      const Eigen::Isometry3d d = last_pose_.inverse() * pose;
      moved = d.translation().norm() / dt > o_.moving_speed ||
              Eigen::AngleAxisd(d.linear()).angle() / dt > o_.moving_turn_rate;
    }
    last_pose_ = pose, last_pose_stamp_ = stamp, has_last_pose_ = true;
    return moved;
  }

  // Rotation and translation of frame `from` in frame `to`, both in optical conventions; false if tf has none.
  bool opticalTransform(const std::string& to, const std::string& from, const ros::Time& stamp,
                        Eigen::Isometry3d* out) {
    try {
      const Eigen::Isometry3d t = tf2::transformToEigen(tf_->lookupTransform(to, from, stamp, ros::Duration(0.05)));
      Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
      a.linear() = toOptical(to);
      b.linear() = toOptical(from).transpose();
      *out = a * t * b;
      return true;
    } catch (const tf2::TransformException& e) {
      last_tf_error_ = e.what();
      return false;
    }
  }

  // A colour image is processed with the thermal image nearest in time once that has arrived; one that finds no
  // partner is processed alone when the next colour image comes (or the thermal camera is absent).
  bool hasPartner(const sensor_msgs::ImageConstPtr& m) const {
    for (const auto& t : thermal_)
      if (std::abs((t->header.stamp - m->header.stamp).toSec()) <= o_.max_pair_age &&
          t->header.stamp >= m->header.stamp - ros::Duration(1e-6))
        return true;
    return false;
  }

  void onColor(const sensor_msgs::ImageConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) {
      const sensor_msgs::ImageConstPtr c = pending_;
      pending_.reset();
      process(c);  // its partner never came
    }
    if (hasPartner(m) || !thermal_seen_)
      process(m);
    else
      pending_ = m;
  }

  void process(const sensor_msgs::ImageConstPtr& m) {
    ++images_;
    cv_bridge::CvImageConstPtr color;
    try {
      color = cv_bridge::toCvShare(m, sensor_msgs::image_encodings::BGR8);
    } catch (const std::exception& e) {
      ++rejected_color_;
      NODELET_WARN_THROTTLE(10.0, "evidence_extractor: colour image (%s) not usable: %s", m->encoding.c_str(),
                            e.what());
      return;
    }
    if (m->encoding != sensor_msgs::image_encodings::BGR8 && m->encoding != sensor_msgs::image_encodings::RGB8) {
      ++rejected_color_;
      NODELET_WARN_THROTTLE(10.0, "evidence_extractor: colour image encoding %s is not bgr8/rgb8; ignored",
                            m->encoding.c_str());
      return;
    }
    // The thermal image nearest in time.
    sensor_msgs::ImageConstPtr thermal;
    for (const auto& t : thermal_)
      if (std::abs((t->header.stamp - m->header.stamp).toSec()) <= o_.max_pair_age &&
          (!thermal || std::abs((t->header.stamp - m->header.stamp).toSec()) <
                           std::abs((thermal->header.stamp - m->header.stamp).toSec())))
        thermal = t;
    cv::Mat ir;
    if (thermal) ir = cv_bridge::toCvShare(thermal)->image;
    moving_ = movedSinceLastImage(m->header.stamp) || twist_moving_;
    std::string warning;
    std::vector<Evidence> frames = extractor_->extract(color->image, ir, moving_, &warning);
    if (!warning.empty()) {
      ++warnings_;
      last_warning_ = warning;
      NODELET_WARN_THROTTLE(10.0, "evidence_extractor: %s", warning.c_str());
    }
    // Cameras and scan: without them the frames stay unplaced (NaN centres).
    std::string why;
    PinholeCamera cc, tc;
    if (color_info_)
      cc = cameraFromInfo(*color_info_, color->image.cols, color->image.rows, &why);
    else
      why = "no camera_color/camera_info";
    if (thermal && thermal_info_) {
      std::string twhy;
      tc = cameraFromInfo(*thermal_info_, ir.cols, ir.rows, &twhy);
      if (!tc.valid())
        why += (why.empty() ? "" : "; ") + std::string("thermal ") + twhy;
      else if (!opticalTransform(m->header.frame_id, thermal->header.frame_id, m->header.stamp, &tc.pose))
        tc = PinholeCamera(), why += (why.empty() ? "" : "; ") + std::string("no transform to the thermal camera");
    } else if (thermal) {
      why += (why.empty() ? "" : "; ") + std::string("no camera_thermal/camera_info");
    }
    std::vector<Eigen::Vector3d> points;
    if (!scan_ || std::abs((scan_->header.stamp - m->header.stamp).toSec()) > o_.max_scan_age) {
      why += (why.empty() ? "" : "; ") + std::string("no scan within max_scan_age");
    } else {
      Eigen::Isometry3d t;
      if (opticalTransform(m->header.frame_id, scan_->header.frame_id, scan_->header.stamp, &t)) {
        // The laser frame is a body frame (x ahead): undo the optical conversion applied to it.
        Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
        body.linear() = toOptical(scan_->header.frame_id);
        for (size_t k = 0; k < scan_->ranges.size(); ++k) {
          const double r = scan_->ranges[k];
          if (!std::isfinite(r) || r < scan_->range_min || r > scan_->range_max) continue;
          const double a = scan_->angle_min + k * scan_->angle_increment;
          points.push_back(t * body * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0));
        }
      } else {
        why += (why.empty() ? "" : "; ") + std::string("no transform camera <- laser");
      }
    }
    if (cc.valid() && (tc.valid() || !thermal))
      extractor_->place(&frames, cc, tc.valid() ? tc : cc, points);
    else if (cc.valid()) {
      // Thermal frames cannot be mapped: place the colour ones only.
      std::vector<Evidence> col, th;
      for (const Evidence& e : frames) (isThermalType(e.type) ? th : col).push_back(e);
      extractor_->place(&col, cc, cc, points);
      frames = col;
      frames.insert(frames.end(), th.begin(), th.end());
    }
    if (!why.empty()) {
      ++unplaced_images_;
      last_unplaced_ = why;
      NODELET_WARN_THROTTLE(10.0, "evidence_extractor: evidence not placed: %s", why.c_str());
    }
    rescue_msgs::EvidenceFrameArrayPtr out(new rescue_msgs::EvidenceFrameArray);
    out->header = m->header;
    const Eigen::Matrix3d frame_from_optical = toOptical(m->header.frame_id).transpose();
    for (const Evidence& e : frames) out->frames.push_back(toMsg(e, frame_from_optical));
    frames_ += frames.size();
    pub_.publish(out);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!face_error_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::ERROR, face_error_);
    else if (images_ == 0)
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no colour image yet");
    else if (unplaced_images_ > 0 && !last_unplaced_.empty())
      s.summary(diagnostic_msgs::DiagnosticStatus::WARN, "evidence not placed: " + last_unplaced_);
    else
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "extracting");
    s.add("colour images", images_);
    s.add("evidence frames", frames_);
    s.add("colour images rejected (encoding)", rejected_color_);
    s.add("thermal images rejected (encoding)", rejected_thermal_);
    s.add("images with unplaced evidence", unplaced_images_);
    s.add("last placement problem", last_unplaced_);
    s.add("image warnings", warnings_);
    s.add("last image warning", last_warning_);
    s.add("last tf error", last_tf_error_);
    s.add("camera moving", moving_);
    s.add("images without a pose (counted as moving)", no_pose_);
  }

  EvidenceExtractorNodeOptions o_;
  std::unique_ptr<EvidenceExtractor> extractor_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> listener_;
  ros::Publisher pub_;
  ros::Subscriber color_sub_, thermal_sub_, color_info_sub_, thermal_info_sub_, scan_sub_, odom_sub_;
  diagnostic_updater::Updater diag_;
  ros::WallTimer diag_timer_;
  std::mutex mutex_;
  std::deque<sensor_msgs::ImageConstPtr> thermal_;
  sensor_msgs::ImageConstPtr pending_;  // a colour image waiting for its thermal partner
  bool thermal_seen_ = false;
  sensor_msgs::CameraInfoConstPtr color_info_, thermal_info_;
  sensor_msgs::LaserScanConstPtr scan_;
  bool moving_ = false, twist_moving_ = false, has_last_pose_ = false;
  std::string odom_frame_, base_frame_;
  Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
  ros::Time last_pose_stamp_;
  long no_pose_ = 0;
  std::string face_error_, last_warning_, last_unplaced_, last_tf_error_;
  long images_ = 0, frames_ = 0, rejected_color_ = 0, rejected_thermal_ = 0, unplaced_images_ = 0, warnings_ = 0;
};

}  // namespace rescue_victim

PLUGINLIB_EXPORT_CLASS(rescue_victim::EvidenceExtractorNodelet, nodelet::Nodelet)
