#include "rescue_slam/heading_filter.h"

#include <algorithm>
#include <cmath>

namespace rescue_slam {
namespace {
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

void HeadingFilter::reset(double t, double compass) {
  initialized_ = true;
  t_ = t;
  heading_ = compass;
  p00_ = o_.compass_sigma * o_.compass_sigma;
  p01_ = 0.0;
  if (!(p11_ > 0.0)) p11_ = o_.initial_bias_sigma * o_.initial_bias_sigma;  // a re-acquisition keeps the bias
}

bool HeadingFilter::update(double t, double gyro_z, double compass) {
  if (!std::isfinite(t) || !std::isfinite(gyro_z) || !std::isfinite(compass)) {
    ++invalid_;
    return false;
  }
  if (!initialized_) {
    bias_ = 0.0;
    reset(t, compass);
    start_known_ = true;
    return true;
  }
  const double dt = t - t_;
  if (!(dt > 0.0)) return false;  // out of order or repeated
  t_ = t;
  if (dt <= o_.max_gyro_gap) {
    // Predict: heading += (gyro - bias) dt; F = [1 -dt; 0 1].
    heading_ += (gyro_z - bias_) * dt;
    turned_ += (gyro_z - bias_) * dt;
    const double q0 = o_.gyro_noise_density * o_.gyro_noise_density * dt;
    const double q1 = o_.gyro_bias_random_walk * o_.gyro_bias_random_walk * dt;
    const double n00 = p00_ - 2.0 * dt * p01_ + dt * dt * p11_ + q0;
    const double n01 = p01_ - dt * p11_;
    p00_ = n00, p01_ = n01, p11_ += q1;
  } else {
    // Over a gap the turn is unknown: the compass alone places the heading again.
    p00_ += M_PI * M_PI;
    start_known_ = false;
  }
  const double r = o_.compass_sigma * o_.compass_sigma;
  const double innovation = wrap(compass - heading_);
  const double s = p00_ + r;
  if (innovation * innovation > o_.gate_sigmas * o_.gate_sigmas * s) {
    ++rejected_;
    if (rejecting_since_ < 0.0) {
      rejecting_since_ = t;
      counted_ = false;
    }
    if (!counted_ && disturbed()) {
      counted_ = true;
      ++disturbances_;
    }
    if (t - rejecting_since_ > o_.max_disturbance) {
      ++reacquired_;
      start_known_ = false;
      rejecting_since_ = -1.0;
      reset(t, compass);
    }
    return true;
  }
  rejecting_since_ = -1.0;
  const double k0 = p00_ / s, k1 = p01_ / s;
  heading_ += k0 * innovation;
  bias_ += k1 * innovation;
  const double a00 = (1.0 - k0) * p00_, a01 = (1.0 - k0) * p01_, a11 = p11_ - k1 * p01_;
  p00_ = a00, p01_ = a01, p11_ = a11;
  return true;
}

double HeadingFilter::heading() const { return wrap(heading_); }

bool HeadingFilter::startHeading(double* heading) const {
  if (!initialized_ || !start_known_) return false;
  *heading = wrap(heading_ - turned_);
  return true;
}
double HeadingFilter::headingSigma() const { return std::sqrt(std::max(0.0, p00_)); }

}  // namespace rescue_slam
