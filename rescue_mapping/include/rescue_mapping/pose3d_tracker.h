// 3D pose tracking for elevation mapping (thesis 5.3.5, eqs 5.19-5.25, SPEC 4.3.5): the distance delta driven along
// the surface (visual odometry, scan matching) is projected with the IMU's pitch phi and yaw theta into (x, y, h);
// the covariance is propagated with the Jacobian of eq 5.24 (columns phi, theta, delta [A23]); the height is
// corrected by the elevation map's estimate of the cell under the robot (the scalar Kalman rule of eq 5.10).
// Convention: phi > 0 climbs (the thesis's). REP 103 pitch is positive nose down: phi = -pitch. ROS-free.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "rescue_mapping/elevation_map.h"

namespace rescue_mapping {

struct Pose3DTrackerOptions {
  // rad, IMU pitch noise. Larger than the IMU's white noise so that a bias of a few degrees (thesis Fig. 5.4: -2)
  // leaves room for the map's correction: bench/elevation_accuracy, -2 deg bias: 0.5 deg gives 1.2 m RMS, 3 deg 0.12 m.
  double sigma_pitch = 3.0 * 3.14159265358979 / 180.0;
  double sigma_yaw = 1.0 * 3.14159265358979 / 180.0;  // rad, IMU yaw noise
  double sigma_distance_per_meter = 0.05;             // m/m: delta's std is this times |delta|
  double correction_gate = 5.0;     // a map height further than this many sigmas from the prediction is ignored
  double ground_max_spread = 0.03;  // m: no correction where the 3x3 cells under the robot span more (an edge)
};

class Pose3DTracker {
 public:
  explicit Pose3DTracker(const Pose3DTrackerOptions& options = Pose3DTrackerOptions(),
                         const Eigen::Vector3d& start = Eigen::Vector3d::Zero())
      : o_(options), x_(start) {}
  // Eqs 5.19-5.25: delta (m, along the surface), phi (rad, climbing positive), theta (rad, yaw).
  void predict(double delta, double phi, double theta);
  // Fuses a height observation (m, m^2) of the ground under the robot (eq 5.10); false if it is not finite.
  bool correctHeight(double h, double var);
  // The height correction from the map (thesis 5.3.5): the ground under the robot (ElevationMap::groundHeight,
  // smooth ground only) fused if within the gate. Returns true if a correction was made.
  bool correctFromMap(const ElevationMap& map);
  const Eigen::Vector3d& position() const { return x_; }  // (x, y, h), m
  const Eigen::Matrix3d& covariance() const { return cov_; }
  void reset(const Eigen::Vector3d& start) { x_ = start, cov_.setZero(); }
  // When a planar localisation (odometry in its frame, scan matching) gives x, y, the tracker keeps only its height
  // (and the map the robot is corrected against is in that localisation's frame).
  void setPlanarPosition(double x, double y) {
    if (std::isfinite(x) && std::isfinite(y)) x_.x() = x, x_.y() = y;
  }

 private:
  Pose3DTrackerOptions o_;
  Eigen::Vector3d x_;
  Eigen::Matrix3d cov_ = Eigen::Matrix3d::Zero();
};

}  // namespace rescue_mapping
