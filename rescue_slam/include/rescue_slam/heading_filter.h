// Heading of an IMU from its gyro and its compass (magnetometer heading), as an AHRS fuses them, with magnetic
// disturbance rejection. ROS-free.
//
// A two-state Kalman filter: heading and gyro bias. The gyro (rate about the world vertical) predicts; each compass
// heading corrects unless its innovation lies outside gate_sigmas of its predicted spread. Steel, cables and
// reinforced concrete bend the earth's field near them: the compass then jumps by tens of degrees at once (thesis
// 1240's north-east wing: 20 degrees) while the gyro does not, so those readings fail the gate and the heading goes
// on from the gyro alone. The gate widens as the gyro-only heading's variance grows, so a compass that stays off for
// long is accepted again eventually; max_disturbance bounds that explicitly (a failed gyro must not lock the compass
// out for good).
#pragma once

#include <cmath>

#include <Eigen/Geometry>

namespace rescue_slam {

// Rate of turn about the world vertical (rad/s) of an IMU with this orientation and body angular velocity: the
// heading's rate also when the IMU is tilted (a body-worn one, a robot on a ramp).
inline double verticalRate(const Eigen::Quaterniond& orientation, const Eigen::Vector3d& angular_velocity) {
  return (orientation * angular_velocity).z();
}

struct HeadingFilterOptions {
  double compass_sigma = 2.0 * M_PI / 180.0;  // rad, white noise of one compass heading
  double gyro_noise_density = 0.001;          // rad/sqrt(s): heading random walk from the gyro's white noise
  double gyro_bias_random_walk = 1e-4;        // rad/s/sqrt(s): drift of the gyro bias
  double initial_bias_sigma = 0.01;           // rad/s, prior spread of the bias
  double gate_sigmas = 4.0;                   // a compass heading this many innovation sigmas off is rejected
  double min_disturbance = 0.1;               // s of continuous rejection before the compass counts as disturbed
  double max_disturbance = 120.0;             // s of continuous rejection after which the compass is taken again
  double max_gyro_gap = 0.5;                  // s; a longer gap between samples: the gyro is not integrated over it
};

class HeadingFilter {
 public:
  explicit HeadingFilter(const HeadingFilterOptions& options = HeadingFilterOptions()) : o_(options) {}

  // One IMU sample: time (s), rate of turn about the world vertical (rad/s), compass heading (rad). Non-finite
  // rates or headings are skipped (counted). Returns false if the sample was not used at all.
  bool update(double t, double gyro_z, double compass);

  bool initialized() const { return initialized_; }
  double heading() const;       // rad in (-pi, pi]
  double headingSigma() const;  // rad
  double gyroBias() const { return bias_; }
  // The heading at the first sample, as known now: the current estimate turned back by the gyro's (bias-corrected)
  // turn since then, so every compass reading so far informs it. False after a gap or a re-acquisition.
  bool startHeading(double* heading) const;
  // The compass has been rejected for min_disturbance or longer up to the last reading.
  bool disturbed() const { return rejecting_since_ >= 0.0 && t_ - rejecting_since_ >= o_.min_disturbance; }
  unsigned long rejected() const { return rejected_; }          // compass readings rejected so far
  unsigned long disturbances() const { return disturbances_; }  // stretches of rejection that became disturbances
  unsigned long reacquired() const { return reacquired_; }      // stretches ended by max_disturbance
  unsigned long invalid() const { return invalid_; }            // non-finite samples skipped

 private:
  HeadingFilterOptions o_;
  bool initialized_ = false;
  double t_ = 0.0;
  double heading_ = 0.0, bias_ = 0.0;  // rad (unwrapped), rad/s
  double turned_ = 0.0;                // rad turned by the gyro since the first sample
  bool start_known_ = false;
  double p00_ = 0.0, p01_ = 0.0, p11_ = 0.0;  // covariance of (heading, bias)
  double rejecting_since_ = -1.0;             // s, first reading of the current rejection; < 0: none
  bool counted_ = false;                      // the current stretch is counted as a disturbance
  unsigned long rejected_ = 0, disturbances_ = 0, reacquired_ = 0, invalid_ = 0;
  void reset(double t, double compass);
};

}  // namespace rescue_slam
