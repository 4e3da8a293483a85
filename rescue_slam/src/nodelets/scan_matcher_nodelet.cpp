// Thin ROS wrapper of ScanMatcher: sensor_msgs/LaserScan on "scan" and the odometry increments
// (rescue_msgs/Displacement2D on "displacement", e.g. from WheelOdometry) in; nav_msgs/Odometry on "odom",
// odom -> base_link, and the fused increments on "scan_matcher/displacement" (for the RFID edge estimator) out.
// With absolute_heading, the IMU's heading on "imu/data" (through the same gyro + compass filter as the wheel
// odometry's) aids the matcher's heading, taken relative to the IMU heading at the first aided scan.
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <rescue_msgs/Displacement2D.h>

#include "imu_heading.h"
#include "rescue_common/ros_conversions.h"
#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_pace.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_slam/dead_reckoning.h"
#include "rescue_slam/node_options.h"
#include "rescue_slam/scan_matcher.h"

namespace rescue_slam {

using rescue_common::prefixedFrame;
using rescue_common::tfPrefix;

class ScanMatcherNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const ScanMatcherNodeOptions o = rescue_common::loadParameters(pnh, scanMatcherParameters());
    options_ = o.matcher;
    noise_ = o.noise;
    publish_tf_ = o.publish_tf;
    laser_tf_timeout_ = o.laser_tf_timeout;
    max_odometry_wait_ = o.max_odometry_wait;
    imu_timeout_ = o.imu_timeout;
    if (o.absolute_heading) heading_.reset(new ImuHeading(o.heading_filter, o.heading));
    const std::string &odom_frame = o.odom_frame, &base_frame = o.base_frame;
    prefix_ = tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = prefixedFrame(prefix_, odom_frame);
    base_frame_ = prefixedFrame(prefix_, base_frame);

    tf_buffer_.reset(new tf2_ros::Buffer);
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_buffer_));
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 50);
    inc_pub_ = nh.advertise<rescue_msgs::Displacement2D>("scan_matcher/displacement", 50);
    disp_sub_ = nh.subscribe("displacement", 1000, &ScanMatcherNodelet::onDisplacement, this);
    scan_sub_ = nh.subscribe("scan", 20, &ScanMatcherNodelet::onScan, this);
    if (heading_) imu_sub_ = nh.subscribe("imu/data", 200, &ScanMatcherNodelet::onImu, this);
    pace_.init(nh, getName(), scan_sub_);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix_.empty() ? "scan_matcher" : prefix_);
    diagnostics_->add("scan matcher", this, &ScanMatcherNodelet::diagnose);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    NODELET_INFO("scan_matcher: %s + %s -> %s -> %s; heading aided by %s", scan_sub_.getTopic().c_str(),
                 disp_sub_.getTopic().c_str(), odom_frame_.c_str(), base_frame_.c_str(),
                 heading_ ? imu_sub_.getTopic().c_str() : "nothing (absolute_heading: false)");
  }

 private:
  void onImu(const sensor_msgs::Imu::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double q2 = m->orientation.x * m->orientation.x + m->orientation.y * m->orientation.y +
                      m->orientation.z * m->orientation.z + m->orientation.w * m->orientation.w;
    const double t = m->header.stamp.toSec();
    if (!std::isfinite(q2) || std::abs(q2 - 1.0) > 1e-3 || (!headings_.empty() && t <= headings_.back().t)) {
      ++dropped_imu_;
      NODELET_WARN_THROTTLE(5.0, "scan_matcher: dropped an IMU message with an invalid orientation or an old stamp");
      return;
    }
    const double yaw = heading_->yaw(*m);
    // Unwrapped, so that interpolating across +-pi is right.
    const double unwrapped = headings_.empty() ? yaw : headings_.back().yaw + wrapAngle(yaw - headings_.back().yaw);
    headings_.push_back({t, unwrapped, heading_->sigma()});
    while (headings_.size() > 2 && headings_.front().t < t - 2.0) headings_.pop_front();
  }

  // The IMU heading at t (rad, unwrapped) and its sigma, interpolated; false without one within imu_timeout.
  bool headingAt(double t, double* yaw, double* sigma) const {
    if (headings_.empty() || t < headings_.front().t - imu_timeout_ || t > headings_.back().t + imu_timeout_)
      return false;
    if (t <= headings_.front().t || t >= headings_.back().t) {
      const HeadingSample& h = t <= headings_.front().t ? headings_.front() : headings_.back();
      *yaw = h.yaw, *sigma = h.sigma;
      return true;
    }
    size_t k = 1;
    while (headings_[k].t < t) ++k;
    const HeadingSample &a = headings_[k - 1], &b = headings_[k];
    if (b.t - a.t > imu_timeout_) return false;
    const double f = (t - a.t) / (b.t - a.t);
    *yaw = a.yaw + f * (b.yaw - a.yaw);
    *sigma = std::max(a.sigma, b.sigma);
    return true;
  }

  void onDisplacement(const rescue_msgs::Displacement2D::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(msg->d) || !std::isfinite(msg->alpha) || msg->absolute_heading) {
      ++dropped_displacements_;
      NODELET_WARN_THROTTLE(5.0, "scan_matcher: dropped a non-finite or absolute-heading displacement (%lu so far)",
                            dropped_displacements_);
      return;
    }
    Eigen::Matrix2d cov = Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>(msg->covariance.data());
    if (!cov.allFinite() || cov.cwiseAbs().sum() == 0.0) cov = motionCovariance(msg->d, msg->alpha, noise_);
    increments_.push_back({msg->header.stamp.toSec(), msg->d, msg->alpha, cov});
    last_displacement_stamp_ = msg->header.stamp;
    ++displacements_;
    // Scans up to this stamp have all their odometry now (displacements arrive in stamp order): match them. Wheel
    // odometry may lag the laser (it waits for the IMU); matching a scan against a lagging prediction would put it
    // tens of degrees off in a turn.
    while (!pending_.empty() && pending_.front()->header.stamp <= last_displacement_stamp_) {
      process(*pending_.front());
      pending_.pop_front();
    }
  }

  // The increments up to time t into since_scan_: whole ones that end by t, and the part of the next one up to t
  // (in proportion to time), so that the prediction of a scan is the odometry at its stamp whichever of the two
  // streams arrived first.
  void integrateUpTo(double t) {
    while (!increments_.empty()) {
      Increment& i = increments_.front();
      if (i.t <= t) {
        since_scan_.predict(i.d, i.alpha, i.cov);
        applied_until_ = i.t;
        increments_.pop_front();
        continue;
      }
      // (The first increment's start is unknown: a scan before its end gets none of it.)
      if (applied_until_ > -1e299 && applied_until_ < t && i.t > applied_until_) {
        const double w = (t - applied_until_) / (i.t - applied_until_);
        since_scan_.predict(w * i.d, w * i.alpha, w * i.cov);
        i.d *= 1.0 - w, i.alpha *= 1.0 - w, i.cov *= 1.0 - w;
        applied_until_ = t;
      }
      break;
    }
  }

  bool laserPose(const sensor_msgs::LaserScan& scan) {
    if (have_laser_pose_) return true;
    try {
      const auto t = tf_buffer_->lookupTransform(base_frame_, scan.header.frame_id, ros::Time(0),
                                                 ros::Duration(laser_tf_timeout_));
      const double yaw = tf2::getYaw(t.transform.rotation);
      options_.laser_pose = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, yaw);
      matcher_.reset(new ScanMatcher(options_));
      have_laser_pose_ = true;
      NODELET_INFO("scan_matcher: laser %s at (%.3f, %.3f, %.1f deg) in %s", scan.header.frame_id.c_str(),
                   options_.laser_pose.x(), options_.laser_pose.y(), yaw * 180 / M_PI, base_frame_.c_str());
    } catch (const tf2::TransformException& e) {
      ++dropped_no_tf_;
      NODELET_WARN_THROTTLE(5.0, "scan_matcher: no transform %s -> %s yet (%s); scan skipped", base_frame_.c_str(),
                            scan.header.frame_id.c_str(), e.what());
      return false;
    }
    return true;
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pending_.empty() && msg->header.stamp <= pending_.back()->header.stamp) {
      ++dropped_out_of_order_;
      NODELET_WARN_THROTTLE(5.0, "scan_matcher: dropped a scan not newer than the last (%lu so far)",
                            dropped_out_of_order_);
      return;
    }
    pending_.push_back(msg);
    // Odometry already past this scan: match now. Odometry silent for max_odometry_wait: match on what there is
    // (a zero increment if the wheels have stopped reporting), so a dead odometry does not stall the matcher.
    while (!pending_.empty() && (pending_.front()->header.stamp <= last_displacement_stamp_ ||
                                 (msg->header.stamp - pending_.front()->header.stamp).toSec() > max_odometry_wait_)) {
      if (pending_.front()->header.stamp > last_displacement_stamp_) ++matched_without_odometry_;
      process(*pending_.front());
      pending_.pop_front();
    }
  }

  // A scan is done once matched, or dropped: the pacing simulator may then go on.
  void process(const sensor_msgs::LaserScan& scan_msg) {
    match(scan_msg);
    pace_.processed(scan_msg.header.stamp);
  }

  void match(const sensor_msgs::LaserScan& scan_msg) {
    const sensor_msgs::LaserScan* msg = &scan_msg;
    if (msg->ranges.empty() || !std::isfinite(msg->angle_min) || !std::isfinite(msg->angle_increment) ||
        msg->angle_increment == 0.0f) {
      ++dropped_malformed_;
      NODELET_WARN_THROTTLE(5.0, "scan_matcher: dropped a malformed scan (%lu so far)", dropped_malformed_);
      return;
    }
    if (have_stamp_ && msg->header.stamp <= last_stamp_) {
      ++dropped_out_of_order_;
      NODELET_WARN_THROTTLE(5.0, "scan_matcher: dropped a scan not newer than the last (%lu so far)",
                            dropped_out_of_order_);
      return;
    }
    if (!laserPose(scan_msg)) return;
    LaserScan2D scan;
    scan.angle_min = msg->angle_min;
    scan.angle_increment = msg->angle_increment;
    scan.range_min = msg->range_min;
    scan.range_max = msg->range_max;
    scan.ranges = msg->ranges;
    size_t nan = 0;
    for (float r : scan.ranges) nan += std::isnan(r);
    nan_readings_ += nan;

    integrateUpTo(msg->header.stamp.toSec());
    const Pose2D& p = since_scan_.pose();
    const Eigen::Vector3d inc(p.x, p.y, p.theta);
    HeadingObservation heading;
    const bool aided = heading_ && imuHeading(msg->header.stamp.toSec(), &heading);
    const ScanMatchResult r = matcher_->update(scan, inc, since_scan_.covariance(), aided ? &heading : nullptr);
    headings_used_ += r.heading_used;
    headings_rejected_ += r.heading_rejected;
    if (r.heading_rejected)
      NODELET_WARN_THROTTLE(5.0, "scan_matcher: an IMU heading %.1f deg off the matcher's was not used (%lu so far)",
                            (heading.heading - r.pose.theta) * 180.0 / M_PI, headings_rejected_);
    since_scan_.reset(Pose2D(), Eigen::Matrix3d::Zero());
    have_stamp_ = true;
    last_stamp_ = msg->header.stamp;
    ++status_counts_[static_cast<int>(r.status)];
    last_status_ = r.status;
    last_score_ = r.score;
    last_far_ = r.far_fraction;
    publish(msg->header.stamp, r);
  }

  // The IMU heading at the scan's stamp in the matcher's frame: relative to the IMU heading at the first aided scan,
  // which the matcher's heading then was.
  bool imuHeading(double t, HeadingObservation* out) {
    double yaw = 0.0, sigma = 0.0;
    if (!headingAt(t, &yaw, &sigma)) {
      ++scans_without_imu_heading_;
      return false;
    }
    if (!have_heading_offset_) {
      heading_offset_ = yaw - matcher_->pose().theta;
      have_heading_offset_ = true;
    }
    out->heading = wrapAngle(yaw - heading_offset_);
    out->variance = sigma * sigma;
    return true;
  }

  void publish(const ros::Time& stamp, const ScanMatchResult& r) {
    const nav_msgs::OdometryPtr odom = rescue_common::toOdometry(
        stamp, odom_frame_, base_frame_, Eigen::Vector3d(r.pose.x, r.pose.y, r.pose.theta), r.covariance);
    odom_pub_.publish(odom);
    if (publish_tf_) tf_.sendTransform(rescue_common::toTransform(*odom));
    // The fused increment in the (d, alpha) form of Displacement2D: the chord length with the sign of the forward
    // component, and the turn. The lateral part of one scan period's correction (millimetres) is folded into d.
    rescue_msgs::Displacement2DPtr inc(new rescue_msgs::Displacement2D);
    inc->header.stamp = stamp;
    inc->header.frame_id = base_frame_;
    inc->agent = prefix_;
    const double chord = r.increment.head<2>().norm();
    inc->d = r.increment.x() < 0.0 ? -chord : chord;
    inc->alpha = r.increment.z();
    inc->absolute_heading = false;
    inc->covariance[0] = r.increment_covariance(0, 0) + r.increment_covariance(1, 1);
    inc->covariance[1] = inc->covariance[2] = r.increment_covariance(0, 2);
    inc->covariance[3] = std::max(r.increment_covariance(2, 2), 1e-12);
    inc_pub_.publish(inc);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    const unsigned long scans =
        status_counts_[0] + status_counts_[1] + status_counts_[2] + status_counts_[3] + status_counts_[4];
    if (scans == 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scan matched yet");
    else if (last_status_ != ScanMatchStatus::MATCHED && last_status_ != ScanMatchStatus::FIRST_SCAN)
      stat.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "odometry only: %s", toString(last_status_));
    else if (dropped_malformed_ + dropped_out_of_order_ + dropped_displacements_ > 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "matching; some input was dropped");
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "matching");
    for (int s = 0; s < 5; ++s)
      stat.add(std::string("scans: ") + toString(static_cast<ScanMatchStatus>(s)), status_counts_[s]);
    stat.add("last match score", last_score_);
    stat.add("last far-reading fraction", last_far_);
    stat.add("displacements integrated", displacements_);
    stat.add("scans matched without odometry", matched_without_odometry_);
    stat.add("scans waiting for odometry", pending_.size());
    stat.add("dropped malformed scans", dropped_malformed_);
    stat.add("dropped out-of-order scans", dropped_out_of_order_);
    stat.add("skipped scans without laser tf", dropped_no_tf_);
    stat.add("dropped displacements", dropped_displacements_);
    stat.add("NaN readings skipped", nan_readings_);
    stat.add("heading aid", heading_ ? "IMU" : "off");
    if (heading_) {
      stat.add("scans aided by the IMU heading", headings_used_);
      stat.add("IMU headings rejected (off the matcher's)", headings_rejected_);
      stat.add("scans without an IMU heading", scans_without_imu_heading_);
      stat.add("dropped IMU messages", dropped_imu_);
      heading_->diagnose(stat);
    }
  }

  struct HeadingSample {
    double t, yaw, sigma;  // s, rad (unwrapped), rad
  };
  std::unique_ptr<ImuHeading> heading_;  // null: absolute_heading off
  std::deque<HeadingSample> headings_;   // the last 2 s of IMU headings
  double imu_timeout_ = 0.2;
  bool have_heading_offset_ = false;
  double heading_offset_ = 0.0;  // rad, IMU heading minus the matcher's at the first aided scan
  unsigned long headings_used_ = 0, headings_rejected_ = 0, scans_without_imu_heading_ = 0, dropped_imu_ = 0;
  rescue_common::PaceReporter pace_;
  ScanMatcherOptions options_;
  MotionNoiseOptions noise_;
  std::unique_ptr<ScanMatcher> matcher_;
  KalmanDeadReckoning since_scan_;
  struct Increment {
    double t;  // s, end of the increment (it starts where the previous one ended)
    double d, alpha;
    Eigen::Matrix2d cov;
  };
  std::deque<Increment> increments_;  // received, not yet integrated into since_scan_ (they end after its scan)
  double applied_until_ = -1e300;     // s, end of what since_scan_ holds
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending_;  // scans waiting for their odometry
  ros::Time last_displacement_stamp_;
  double max_odometry_wait_ = 1.0;  // s of scans to hold back for lagging odometry
  unsigned long matched_without_odometry_ = 0;
  bool publish_tf_ = true, have_laser_pose_ = false, have_stamp_ = false;
  double laser_tf_timeout_ = 0.5;  // s to wait for base_link -> laser
  std::string prefix_, odom_frame_, base_frame_;
  ros::Time last_stamp_;
  std::mutex mutex_;
  unsigned long status_counts_[5] = {0, 0, 0, 0, 0};
  unsigned long displacements_ = 0, dropped_malformed_ = 0, dropped_out_of_order_ = 0, dropped_displacements_ = 0,
                dropped_no_tf_ = 0, nan_readings_ = 0;
  ScanMatchStatus last_status_ = ScanMatchStatus::FIRST_SCAN;
  double last_score_ = 0.0, last_far_ = 0.0;
  ros::Publisher odom_pub_, inc_pub_;
  ros::Subscriber disp_sub_, scan_sub_, imu_sub_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::ScanMatcherNodelet, nodelet::Nodelet)
