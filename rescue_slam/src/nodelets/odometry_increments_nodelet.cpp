// Thin ROS wrapper of OdometryIncrements: a generic robot's nav_msgs/Odometry on "odom_in" becomes
// rescue_msgs/Displacement2D on "displacement" (covariance left zero: each consumer applies its noise model), so that
// the scan matcher, the dead reckoning and the RFID edge estimator run on any ROS robot. Resets, gaps, NaNs and stale
// messages are dropped and counted; no odometry at all is an error in the log and in diagnostics.
#include <cmath>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/utils.h>

#include <rescue_msgs/Displacement2D.h>

#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_slam/node_options.h"
#include "rescue_slam/odometry_increments.h"

namespace rescue_slam {

class OdometryIncrementsNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    options_ = rescue_common::loadParameters(pnh, odometryIncrementsParameters());
    const std::string prefix = rescue_common::tfPrefix(pnh, nh.getNamespace());
    agent_ = prefix;
    base_frame_ = rescue_common::prefixedFrame(prefix, options_.base_frame);
    increments_.reset(new OdometryIncrements(options_.increments));
    pub_ = nh.advertise<rescue_msgs::Displacement2D>("displacement", 100);
    sub_ = nh.subscribe("odom_in", 200, &OdometryIncrementsNodelet::onOdometry, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix.empty() ? "odometry_increments" : prefix);
    diagnostics_->add("odometry increments", this, &OdometryIncrementsNodelet::diagnose);
    started_ = ros::Time::now();
    timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
      diagnostics_->update();
      std::lock_guard<std::mutex> lock(mutex_);
      if (received_ == 0 && !ros::Time::now().isZero() && !started_.isZero() &&
          (ros::Time::now() - started_).toSec() > options_.odometry_timeout)
        NODELET_ERROR_THROTTLE(30.0,
                               "odometry_increments: no nav_msgs/Odometry on %s after %.0f s: a generic robot needs "
                               "its odometry there (generic_robot.launch odom_topic:=...)",
                               sub_.getTopic().c_str(), options_.odometry_timeout);
      if (started_.isZero()) started_ = ros::Time::now();
    });
    NODELET_INFO("odometry_increments: %s -> %s", sub_.getTopic().c_str(), pub_.getTopic().c_str());
  }

 private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++received_;
    Pose2D p;
    p.x = m->pose.pose.position.x;
    p.y = m->pose.pose.position.y;
    const auto& q = m->pose.pose.orientation;
    const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    p.theta = std::isfinite(norm) && norm > 1e-6 ? tf2::getYaw(tf2::Quaternion(q.x, q.y, q.z, q.w).normalized())
                                                 : std::nan("");
    OdometryIncrement u;
    switch (increments_->add(m->header.stamp.toSec(), p, &u)) {
      case OdometryIncrements::FIRST: return;
      case OdometryIncrements::NON_FINITE:
        ++non_finite_;
        NODELET_WARN_THROTTLE(5.0, "odometry_increments: dropped odometry with a non-finite pose or stamp (%lu)",
                              non_finite_);
        return;
      case OdometryIncrements::OUT_OF_ORDER:
        ++out_of_order_;
        NODELET_WARN_THROTTLE(5.0, "odometry_increments: dropped odometry not newer than the last (%lu)",
                              out_of_order_);
        return;
      case OdometryIncrements::JUMP:
        ++jumps_;
        NODELET_WARN("odometry_increments: odometry jumped (a reset?): starting over from the new pose");
        return;
      case OdometryIncrements::GAP:
        ++gaps_;
        NODELET_WARN("odometry_increments: %.1f s without odometry: starting over", options_.increments.max_gap);
        return;
      case OdometryIncrements::INCREMENT: break;
    }
    lateral_ += std::abs(u.lateral);
    distance_ += std::abs(u.d);
    rescue_msgs::Displacement2DPtr out(new rescue_msgs::Displacement2D);
    out->header.stamp = m->header.stamp;
    out->header.frame_id = base_frame_;
    out->agent = agent_;
    out->d = u.d;
    out->alpha = u.alpha;
    out->absolute_heading = false;
    pub_.publish(out);
    ++published_;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    using S = diagnostic_msgs::DiagnosticStatus;
    if (received_ == 0)
      stat.summary(S::ERROR, "no odometry received on " + sub_.getTopic());
    else if (non_finite_ + out_of_order_ + jumps_ + gaps_ > 0)
      stat.summary(S::WARN, "some odometry dropped");
    else if (distance_ > 1.0 && lateral_ > 0.1 * distance_)
      stat.summary(S::WARN, "the base moves sideways: (d, alpha) increments lose that motion");
    else
      stat.summary(S::OK, "converting");
    stat.add("odometry messages", received_);
    stat.add("increments published", published_);
    stat.add("dropped non-finite", non_finite_);
    stat.add("dropped out of order", out_of_order_);
    stat.add("resets (jumps)", jumps_);
    stat.add("gaps", gaps_);
    stat.add("distance (m)", distance_);
    stat.add("sideways motion lost (m)", lateral_);
  }

  OdometryIncrementsNodeOptions options_;
  std::unique_ptr<OdometryIncrements> increments_;
  std::string agent_, base_frame_;
  std::mutex mutex_;
  ros::Time started_;
  unsigned long received_ = 0, published_ = 0, non_finite_ = 0, out_of_order_ = 0, jumps_ = 0, gaps_ = 0;
  double distance_ = 0.0, lateral_ = 0.0;
  ros::Publisher pub_;
  ros::Subscriber sub_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::OdometryIncrementsNodelet, nodelet::Nodelet)
