#include "rescue_slam/dead_reckoning.h"

#include <cmath>

namespace rescue_slam {

Eigen::Matrix2d motionCovariance(double d, double alpha, const MotionNoiseOptions& o) {
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  s(0, 0) = std::abs(d) * o.sigma_d * o.sigma_d;
  s(1, 1) = std::abs(alpha) * o.sigma_alpha * o.sigma_alpha + o.sigma_alpha_floor * o.sigma_alpha_floor;
  return s;
}

KalmanDeadReckoning::KalmanDeadReckoning(const Pose2D& start, const Eigen::Matrix3d& start_covariance)
    : pose_(start), covariance_(start_covariance) {}

Pose2D KalmanDeadReckoning::move(const Pose2D& p, double d, double alpha) {
  Pose2D n;
  n.x = p.x + d * std::cos(p.theta);
  n.y = p.y + d * std::sin(p.theta);
  n.theta = wrapAngle(p.theta + alpha);
  return n;
}

Eigen::Matrix3d KalmanDeadReckoning::poseJacobian(double theta, double d) {
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  j(0, 2) = -d * std::sin(theta);
  j(1, 2) = d * std::cos(theta);
  return j;
}

Eigen::Matrix<double, 3, 2> KalmanDeadReckoning::inputJacobian(double theta) {
  Eigen::Matrix<double, 3, 2> j = Eigen::Matrix<double, 3, 2>::Zero();
  j(0, 0) = std::cos(theta);
  j(1, 0) = std::sin(theta);
  j(2, 1) = 1.0;
  return j;
}

void KalmanDeadReckoning::predict(double d, double alpha, const Eigen::Matrix2d& input_covariance) {
  const Eigen::Matrix3d fl = poseJacobian(pose_.theta, d);
  const Eigen::Matrix<double, 3, 2> fu = inputJacobian(pose_.theta);
  covariance_ = fl * covariance_ * fl.transpose() + fu * input_covariance * fu.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());  // keep it exactly symmetric over long runs
  pose_ = move(pose_, d, alpha);
  distance_travelled_ += std::abs(d);
  angle_turned_ += std::abs(alpha);
}

void KalmanDeadReckoning::predictAbsoluteHeading(double d, double heading, const Eigen::Matrix2d& input_covariance) {
  const double c = std::cos(heading), s = std::sin(heading);
  Eigen::Matrix3d fl = Eigen::Matrix3d::Identity();
  fl(2, 2) = 0.0;  // the new heading does not depend on the old one
  Eigen::Matrix<double, 3, 2> fu;
  fu << c, -d * s, s, d * c, 0.0, 1.0;
  covariance_ = fl * covariance_ * fl.transpose() + fu * input_covariance * fu.transpose();
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  angle_turned_ += std::abs(wrapAngle(heading - pose_.theta));
  pose_.x += d * c;
  pose_.y += d * s;
  pose_.theta = wrapAngle(heading);
  distance_travelled_ += std::abs(d);
}

void KalmanDeadReckoning::reset(const Pose2D& pose, const Eigen::Matrix3d& covariance) {
  pose_ = pose;
  covariance_ = covariance;
  distance_travelled_ = 0.0;
  angle_turned_ = 0.0;
}

double HeadingIncrement::update(double absolute_heading) {
  if (!initialised_) {
    initialised_ = true;
    last_ = absolute_heading;
    return 0.0;
  }
  const double delta = wrapAngle(absolute_heading - last_);
  last_ = absolute_heading;
  return delta;
}

}  // namespace rescue_slam
