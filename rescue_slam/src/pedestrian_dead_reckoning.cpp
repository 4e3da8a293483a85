#include "rescue_slam/pedestrian_dead_reckoning.h"

#include <cmath>

namespace rescue_slam {

bool PedestrianDeadReckoning::add(double t, double ax, double ay, double az, double heading, PdrStep* step) {
  if (!std::isfinite(heading)) return false;
  headings_t_[head_ % 256] = t;
  headings_[head_ % 256] = heading;
  ++head_;
  if (!detector_.add(t, ax, ay, az)) return false;
  const double impact = detector_.steps().back();
  // The heading nearest the impact time among the last 256 samples (2.5 s at 100 Hz > the confirmation delay).
  double best = heading, best_dt = 1e9;
  const unsigned n = head_ < 256 ? head_ : 256;
  for (unsigned k = 0; k < n; ++k) {
    const double dt = std::abs(headings_t_[k] - impact);
    if (dt < best_dt) {
      best_dt = dt;
      best = headings_[k];
    }
  }
  step->stamp = impact;
  step->d = o_.step_length;
  step->heading = best;
  step->covariance.setZero();
  step->covariance(0, 0) = o_.sigma_d2_per_m * step->d;
  step->covariance(1, 1) = o_.sigma_theta * o_.sigma_theta;
  return true;
}

void PedestrianDeadReckoning::calibrateStepLength(double distance, int steps) {
  if (steps > 0 && distance > 0 && std::isfinite(distance)) o_.step_length = distance / steps;
}

}  // namespace rescue_slam
