// Thin ROS wrapper of KalmanDeadReckoning: rescue_msgs/Displacement2D in, nav_msgs/Odometry and odom->base_link out.
#include <cmath>
#include <memory>
#include <mutex>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/transform_broadcaster.h>

#include <rescue_msgs/Displacement2D.h>

#include "rescue_common/ros_conversions.h"
#include "rescue_common/ros_frames.h"
#include "rescue_common/ros_parameters.h"
#include "rescue_slam/dead_reckoning.h"
#include "rescue_slam/node_options.h"

namespace rescue_slam {

using rescue_common::prefixedFrame;
using rescue_common::tfPrefix;

class DeadReckoningNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    options_ = rescue_common::loadParameters(pnh, deadReckoningParameters());
    const std::string prefix = tfPrefix(pnh, nh.getNamespace());
    odom_frame_ = prefixedFrame(prefix, options_.odom_frame);
    base_frame_ = prefixedFrame(prefix, options_.base_frame);

    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 50);
    sub_ = nh.subscribe("displacement", 1000, &DeadReckoningNodelet::onDisplacement, this);
    diagnostics_.reset(new diagnostic_updater::Updater(nh, pnh, getName()));
    diagnostics_->setHardwareID(prefix.empty() ? "dead_reckoning" : prefix);
    diagnostics_->add("dead reckoning", this, &DeadReckoningNodelet::diagnose);
    diag_timer_ =
        nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->update(); });
    NODELET_INFO("dead_reckoning: integrating %s into %s -> %s", sub_.getTopic().c_str(), odom_frame_.c_str(),
                 base_frame_.c_str());
  }

 private:
  void onDisplacement(const rescue_msgs::Displacement2D::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!std::isfinite(msg->d) || !std::isfinite(msg->alpha)) {
      ++rejected_non_finite_;
      NODELET_WARN_THROTTLE(5.0, "dead_reckoning: dropped a displacement with non-finite d or alpha (%lu so far)",
                            rejected_non_finite_);
      return;
    }
    if (have_stamp_ && msg->header.stamp < last_stamp_) {
      ++rejected_out_of_order_;
      NODELET_WARN_THROTTLE(5.0, "dead_reckoning: dropped a displacement older than the last one (%lu so far)",
                            rejected_out_of_order_);
      return;
    }
    Eigen::Matrix2d cov_u = Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>(msg->covariance.data());
    const bool given = cov_u.allFinite() && cov_u.cwiseAbs().sum() > 0.0;
    if (msg->absolute_heading) {
      // Absolute headings (PDR's compass) are measurements, not increments: the heading error does not accumulate.
      // The odom frame's x axis is the agent's heading at its first message, as for relative trackers.
      if (!heading_.initialised()) {
        heading_.update(msg->alpha);
        heading_offset_ = msg->alpha;
      }
      if (!given) cov_u = motionCovariance(msg->d, 0.0, options_.noise);
      filter_.predictAbsoluteHeading(msg->d, wrapAngle(msg->alpha - heading_offset_), cov_u);
    } else {
      if (!given) cov_u = motionCovariance(msg->d, msg->alpha, options_.noise);
      filter_.predict(msg->d, msg->alpha, cov_u);
    }
    have_stamp_ = true;
    last_stamp_ = msg->header.stamp;
    ++accepted_;
    publish(msg->header.stamp);
  }

  void publish(const ros::Time& stamp) {
    const Pose2D& p = filter_.pose();
    const nav_msgs::OdometryPtr odom = rescue_common::toOdometry(
        stamp, odom_frame_, base_frame_, Eigen::Vector3d(p.x, p.y, p.theta), filter_.covariance());
    odom_pub_.publish(odom);
    if (options_.publish_tf) tf_.sendTransform(rescue_common::toTransform(*odom));
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (accepted_ == 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no displacement received yet");
    else if (rejected_non_finite_ + rejected_out_of_order_ > 0)
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "some displacements were dropped");
    else
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "integrating");
    stat.add("accepted", accepted_);
    stat.add("dropped non-finite", rejected_non_finite_);
    stat.add("dropped out of order", rejected_out_of_order_);
    stat.add("distance travelled (m)", filter_.distanceTravelled());
  }

  DeadReckoningNodeOptions options_;
  std::string odom_frame_, base_frame_;
  KalmanDeadReckoning filter_;
  HeadingIncrement heading_;
  double heading_offset_ = 0.0;  // absolute heading of the odom frame's x axis
  std::mutex mutex_;
  bool have_stamp_ = false;
  ros::Time last_stamp_;
  unsigned long accepted_ = 0, rejected_non_finite_ = 0, rejected_out_of_order_ = 0;
  ros::Publisher odom_pub_;
  ros::Subscriber sub_;
  tf2_ros::TransformBroadcaster tf_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  ros::WallTimer diag_timer_;
};

}  // namespace rescue_slam

PLUGINLIB_EXPORT_CLASS(rescue_slam::DeadReckoningNodelet, nodelet::Nodelet)
