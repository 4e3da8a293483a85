// Kalman dead reckoning of a planar pose from (distance, turned angle) increments (thesis 3.2.1, eqs 3.3-3.7).
// Shared by every pose tracker of the stack. ROS-free: depends on Eigen only.
#pragma once

#include <Eigen/Core>

#include "rescue_common/se2.h"

namespace rescue_slam {

using rescue_common::wrapAngle;  // (-pi, pi]

struct Pose2D {
  double x = 0.0;      // m
  double y = 0.0;      // m
  double theta = 0.0;  // rad, in (-pi, pi]
};

// Noise model of one increment u = (d, alpha), eq 3.5 with |alpha| [SPEC A5]:
//   Sigma_u = diag(|d| sigma_d^2, |alpha| sigma_alpha^2 + sigma_alpha_floor^2).
struct MotionNoiseOptions {
  double sigma_d = 0.00816;   // m / sqrt(m): thesis 3.3, normal (no slip) Zerg odometry, 0.816 cm/m
  double sigma_alpha = 0.02;  // rad / sqrt(rad): heading noise per radian turned (SPEC 3.1 suggestion)
  // rad per increment: IMU yaw noise even when not turning. 0.03 deg: at 20 Hz about 1 deg of heading uncertainty
  // per minute, the drift of an MTi-class gyro between magnetometer corrections (0.2 deg per step, SPEC 3.1s
  // suggestion, would claim 5 deg after a minute and make every bound meaninglessly loose).
  double sigma_alpha_floor = 0.0005;
};

Eigen::Matrix2d motionCovariance(double d, double alpha, const MotionNoiseOptions& options);

class KalmanDeadReckoning {
 public:
  explicit KalmanDeadReckoning(const Pose2D& start = Pose2D(),
                               const Eigen::Matrix3d& start_covariance = Eigen::Matrix3d::Zero());

  // One prediction step (eqs 3.3, 3.4): move d along the current heading, then turn by alpha.
  // input_covariance is the 2x2 covariance of (d, alpha).
  void predict(double d, double alpha, const Eigen::Matrix2d& input_covariance);

  // One step with an absolute heading measurement (compass/IMU, thesis 3.5 [SPEC A9]): move d along the measured
  // heading, which becomes the new heading. input_covariance is that of (d, heading); the heading's variance does not
  // accumulate, the position's does.
  void predictAbsoluteHeading(double d, double heading, const Eigen::Matrix2d& input_covariance);

  void reset(const Pose2D& pose, const Eigen::Matrix3d& covariance);

  const Pose2D& pose() const { return pose_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  // Summed absolute distance (m) and absolute turned angle (rad) since construction or reset.
  double distanceTravelled() const { return distance_travelled_; }
  double angleTurned() const { return angle_turned_; }

  // Jacobians of F with respect to the pose (eq 3.6) and the input (eq 3.7), at heading theta.
  static Eigen::Matrix3d poseJacobian(double theta, double d);
  static Eigen::Matrix<double, 3, 2> inputJacobian(double theta);
  // The motion function F itself (eq 3.3).
  static Pose2D move(const Pose2D& pose, double d, double alpha);

 private:
  Pose2D pose_;
  Eigen::Matrix3d covariance_;
  double distance_travelled_ = 0.0;
  double angle_turned_ = 0.0;
};

// Turns a stream of absolute headings (IMU or compass yaw) into heading increments. The first heading only sets the
// reference and yields no rotation, so the tracker's own frame keeps the heading it started with.
class HeadingIncrement {
 public:
  // Returns the wrapped change since the previous call (0 on the first call).
  double update(double absolute_heading);
  bool initialised() const { return initialised_; }
  void reset() { initialised_ = false; }

 private:
  bool initialised_ = false;
  double last_ = 0.0;
};

}  // namespace rescue_slam
