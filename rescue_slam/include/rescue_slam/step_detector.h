// Step detection for pedestrian dead reckoning (thesis 3.5, after Ladetto 2000): the magnitude of the body-worn
// acceleration (so the sensor may sit in any orientation: belt, pocket, armband) is low-pass filtered, and each
// sufficiently large local maximum is one foot impact. A walking/standing mode from the signal's variance suppresses
// counts while standing. ROS-free.
#pragma once

#include <cstddef>
#include <deque>
#include <vector>

namespace rescue_slam {

struct StepDetectorOptions {
  double sample_rate = 100.0;       // Hz, nominal; the filter is designed for it
  double cutoff = 3.0;              // Hz, 4th-order Butterworth low-pass (SPEC 3.5 suggestion)
  double min_step_interval = 0.3;   // s between two steps of one person (about 3.3 steps/s at most)
  double threshold_factor = 0.6;    // a peak must rise this many standard deviations above the window mean
  double min_peak = 0.5;            // m/s^2 above the window mean, whatever the deviation
  double window = 2.0;              // s, window of the mean and deviation
  double standing_variance = 0.15;  // (m/s^2)^2: below this variance the person stands still
  double standing_window = 1.0;     // s, window of that variance (SPEC 3.5: 1 s)
};

// Butterworth low-pass of order 4 as two cascaded biquads (bilinear transform). Hand-written: no packaged library
// here (OpenCV, Eigen) offers an online IIR filter, and it is twelve lines.
class LowPass4 {
 public:
  LowPass4(double sample_rate, double cutoff);
  double filter(double x);
  void reset(double value);

 private:
  struct Biquad {
    double b0, b1, b2, a1, a2, z1 = 0, z2 = 0;
    double step(double x);
  };
  Biquad s1_, s2_;
  bool primed_ = false;
};

// Mean and variance of the samples of the last `span` seconds.
class SlidingStats {
 public:
  explicit SlidingStats(double span) : span_(span) {}
  void add(double t, double v);
  double mean() const { return q_.empty() ? 0.0 : sum_ / q_.size(); }
  double variance() const;

 private:
  double span_;
  std::deque<std::pair<double, double>> q_;
  double sum_ = 0.0, sum2_ = 0.0;
};

class StepDetector {
 public:
  explicit StepDetector(const StepDetectorOptions& options = StepDetectorOptions());
  // Feeds one sample (time in s, acceleration in m/s^2 in any frame). Returns the number of steps confirmed by this
  // sample (0 or 1); their times are appended to steps().
  int add(double t, double ax, double ay, double az);
  const std::vector<double>& steps() const { return steps_; }
  bool standing() const { return standing_; }
  double stepFrequency() const;  // Hz, from the last steps; 0 if unknown

 private:
  StepDetectorOptions o_;
  LowPass4 lp_;
  SlidingStats window_;          // of the filtered magnitude, for the peak threshold
  SlidingStats standing_stats_;  // over standing_window, for the standing test
  double prev2_ = 0.0, prev1_ = 0.0, t1_ = 0.0;
  int seen_ = 0;
  bool have_candidate_ = false;
  double cand_t_ = 0.0, cand_v_ = 0.0;
  bool standing_ = true;
  std::vector<double> steps_;
};

}  // namespace rescue_slam
