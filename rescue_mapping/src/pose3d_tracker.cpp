#include "rescue_mapping/pose3d_tracker.h"

#include <cmath>

namespace rescue_mapping {

void Pose3DTracker::predict(double delta, double phi, double theta) {
  if (!std::isfinite(delta) || !std::isfinite(phi) || !std::isfinite(theta)) return;
  const double cp = std::cos(phi), sp = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
  x_ += Eigen::Vector3d(delta * ct * cp, delta * st * cp, delta * sp);  // eq 5.19
  Eigen::Matrix3d fu;                                                   // eq 5.24, columns (phi, theta, delta)
  fu << -delta * ct * sp, -delta * st * cp, ct * cp, -delta * st * sp, delta * ct * cp, st * cp, delta * cp, 0.0, sp;
  const double sd = o_.sigma_distance_per_meter * std::abs(delta);
  const Eigen::Vector3d su(o_.sigma_pitch * o_.sigma_pitch, o_.sigma_yaw * o_.sigma_yaw, sd * sd);
  cov_ += fu * su.asDiagonal() * fu.transpose();  // eq 5.25 with grad F_l = I
}

bool Pose3DTracker::correctHeight(double h, double var) {
  if (!std::isfinite(h) || !std::isfinite(var) || var <= 0.0) return false;
  const double p = cov_(2, 2);
  if (p <= 0.0) return true;  // the height is exact (at the start): nothing to learn
  // Scalar Kalman update of h; x and y correlated with h move with it.
  const Eigen::Vector3d k = cov_.col(2) / (p + var);
  x_ += k * (h - x_.z());
  cov_ -= k * cov_.row(2);
  cov_ = 0.5 * (cov_ + cov_.transpose());
  return true;
}

bool Pose3DTracker::correctFromMap(const ElevationMap& map) {
  double h, var;
  if (!map.groundHeight(x_.x(), x_.y(), o_.ground_max_spread, &h, &var)) return false;
  const double innovation = h - x_.z(), s2 = var + cov_(2, 2);
  if (innovation * innovation > o_.correction_gate * o_.correction_gate * s2) return false;
  return correctHeight(h, var);
}

}  // namespace rescue_mapping
