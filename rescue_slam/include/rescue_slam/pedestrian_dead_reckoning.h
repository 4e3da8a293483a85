// Pedestrian dead reckoning (thesis 3.5): one displacement per detected step, of the calibrated step length along
// the absolute heading of the body-worn IMU, with sigma_d^2 = (0.05 m)^2 d and sigma_theta = 15 degrees. ROS-free.
#pragma once

#include <Eigen/Core>

#include "rescue_slam/step_detector.h"

namespace rescue_slam {

struct PdrOptions {
  StepDetectorOptions steps;
  double step_length = 0.7;  // m, until calibrated (e.g. from GNSS distance)
  // m^2 per m: (0.122 m)^2 d. The thesis's (0.05 m)^2 d left the truth inside PDR's 2-sigma region in only 54-86 %
  // of the samples (mean NEES 5-11): with a fixed step length the error along the walk is the step's, not 5 cm/sqrt(m).
  // Calibrated by NEES on the simulator's walkers (bench/covariance_consistency); recalibrate on real walks.
  double sigma_d2_per_m = 0.015;
  double sigma_theta = 15.0 * M_PI / 180.0;  // rad (thesis)
};

struct PdrStep {
  double stamp = 0.0;                                    // s, time of the foot impact
  double d = 0.0;                                        // m
  double heading = 0.0;                                  // rad, absolute (IMU/compass) at the impact
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // of (d, heading)
};

class PedestrianDeadReckoning {
 public:
  explicit PedestrianDeadReckoning(const PdrOptions& options = PdrOptions()) : o_(options), detector_(options.steps) {}
  // One IMU sample: time (s), specific force (m/s^2, any frame), absolute heading (rad). True if a step was confirmed;
  // *step then holds it.
  bool add(double t, double ax, double ay, double az, double heading, PdrStep* step);
  // Calibration from an independent distance (GNSS, tags): step length = distance / steps counted over it.
  void calibrateStepLength(double distance, int steps);
  double stepLength() const { return o_.step_length; }
  const StepDetector& detector() const { return detector_; }

 private:
  PdrOptions o_;
  StepDetector detector_;
  // Heading history to look up the heading at the (slightly earlier) confirmed impact.
  double headings_t_[256] = {0};
  double headings_[256] = {0};
  unsigned head_ = 0;
};

}  // namespace rescue_slam
