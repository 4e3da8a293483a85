// Planar poses (x, y, theta) as Eigen vectors: composition, the relative pose and their Jacobians, shared by every
// package (the estimators, the station, the maps, the simulator's consumers). ROS-free: Eigen only.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace rescue_common {

// An angle wrapped to (-pi, pi].
inline double wrapAngle(double angle) {
  double a = std::fmod(angle + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

// a (+) b: the pose b, given in the frame of a, in a's parent frame.
inline Eigen::Vector3d composePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  return {a.x() + c * b.x() - s * b.y(), a.y() + s * b.x() + c * b.y(), wrapAngle(a.z() + b.z())};
}

// a^-1 (+) b: the pose b in the frame of a.
inline Eigen::Vector3d relativePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  return {c * dx + s * dy, -s * dx + c * dy, wrapAngle(b.z() - a.z())};
}

// a^-1.
inline Eigen::Vector3d inversePose(const Eigen::Vector3d& a) { return relativePose(a, Eigen::Vector3d::Zero()); }

// The pose a fraction w (0..1) of the way from a to b: positions linear, heading along the shorter arc.
inline Eigen::Vector3d interpolatePose(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w) {
  return {a.x() + w * (b.x() - a.x()), a.y() + w * (b.y() - a.y()), wrapAngle(a.z() + w * wrapAngle(b.z() - a.z()))};
}

// Jacobians of a (+) b with respect to a and to b.
inline Eigen::Matrix3d composeJacobianA(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  j(0, 2) = -s * b.x() - c * b.y();
  j(1, 2) = c * b.x() - s * b.y();
  return j;
}
inline Eigen::Matrix3d composeJacobianB(const Eigen::Vector3d& a) {
  const double c = std::cos(a.z()), s = std::sin(a.z());
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  j(0, 0) = c;
  j(0, 1) = -s;
  j(1, 0) = s;
  j(1, 1) = c;
  return j;
}

// Yaw of a unit quaternion (w, x, y, z), for the cores that receive one as numbers (the ROS side uses
// tf2::getYaw on messages).
inline double yawOfQuaternion(double w, double x, double y, double z) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace rescue_common
