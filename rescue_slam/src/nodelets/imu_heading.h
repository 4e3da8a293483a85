// The heading of a sensor_msgs/Imu for the nodelets that use one (wheel odometry, PDR): its orientation's yaw, or,
// with the heading filter on, that yaw fused with the gyro's rate about the vertical (rescue_slam/heading_filter.h),
// so that a magnetic disturbance is ridden through on the gyro. ROS side.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <sensor_msgs/Imu.h>
#include <tf2/utils.h>

#include "rescue_slam/heading_filter.h"

namespace rescue_slam {

class ImuHeading {
 public:
  ImuHeading(bool enabled, const HeadingFilterOptions& options)
      : enabled_(enabled), filter_(options), compass_sigma_(options.compass_sigma) {}

  // rad; the orientation must be a unit quaternion (the caller checks). An IMU without a gyro (REP 145: angular
  // velocity covariance -1) gives its yaw unfiltered.
  double yaw(const sensor_msgs::Imu& m) {
    const double compass = tf2::getYaw(m.orientation);
    if (!have_first_) {
      have_first_ = true;
      first_ = compass;
    }
    if (!enabled_ || m.angular_velocity_covariance[0] == -1.0) return compass;
    const Eigen::Quaterniond q(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z);
    const Eigen::Vector3d w(m.angular_velocity.x, m.angular_velocity.y, m.angular_velocity.z);
    filter_.update(m.header.stamp.toSec(), verticalRate(q, w), compass);
    return filter_.initialized() ? filter_.heading() : compass;
  }

  // rad, the spread of the last yaw: the filter's, or the compass's own without the filter.
  double sigma() const { return enabled_ && filter_.initialized() ? filter_.headingSigma() : compass_sigma_; }

  // rad, the heading at the first message: the filter's estimate of it, or the first yaw without the filter.
  bool startHeading(double* heading) const {
    if (enabled_ && filter_.startHeading(heading)) return true;
    *heading = first_;
    return have_first_;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& s) const {
    s.add("heading filter", enabled_ ? "on" : "off");
    if (!enabled_) return;
    s.add("magnetic disturbance now", filter_.disturbed() ? "yes" : "no");
    s.add("magnetic disturbances", filter_.disturbances());
    s.add("compass readings rejected", filter_.rejected());
    s.add("compass taken again after a long disturbance", filter_.reacquired());
    s.add("gyro bias (deg/s)", filter_.gyroBias() * 180.0 / M_PI);
    s.add("heading sigma (deg)", filter_.headingSigma() * 180.0 / M_PI);
  }

 private:
  bool enabled_;
  HeadingFilter filter_;
  double compass_sigma_;
  bool have_first_ = false;
  double first_ = 0.0;
};

}  // namespace rescue_slam
