#include "rescue_slam/step_detector.h"

#include <algorithm>
#include <cmath>

namespace rescue_slam {

double LowPass4::Biquad::step(double x) {
  // Transposed direct form II.
  const double y = b0 * x + z1;
  z1 = b1 * x - a1 * y + z2;
  z2 = b2 * x - a2 * y;
  return y;
}

LowPass4::LowPass4(double fs, double fc) {
  const double k = std::tan(M_PI * std::min(fc, 0.45 * fs) / fs);
  // The two pole pairs of a 4th-order Butterworth: Q = 1 / (2 cos(pi/8)) and 1 / (2 cos(3 pi/8)).
  const double qs[2] = {1.0 / (2.0 * std::cos(M_PI / 8.0)), 1.0 / (2.0 * std::cos(3.0 * M_PI / 8.0))};
  Biquad* s[2] = {&s1_, &s2_};
  for (int i = 0; i < 2; ++i) {
    const double norm = 1.0 / (1.0 + k / qs[i] + k * k);
    s[i]->b0 = k * k * norm;
    s[i]->b1 = 2.0 * s[i]->b0;
    s[i]->b2 = s[i]->b0;
    s[i]->a1 = 2.0 * (k * k - 1.0) * norm;
    s[i]->a2 = (1.0 - k / qs[i] + k * k) * norm;
  }
}

void LowPass4::reset(double v) {
  // Steady state for a constant input v (unit DC gain): y = v, z1 = v - b0 v, z2 = b2 v - a2 v.
  for (Biquad* s : {&s1_, &s2_}) {
    s->z1 = v * (1.0 - s->b0);
    s->z2 = v * (s->b2 - s->a2);
  }
  primed_ = true;
}

double LowPass4::filter(double x) {
  if (!primed_) reset(x);
  return s2_.step(s1_.step(x));
}

void SlidingStats::add(double t, double v) {
  q_.emplace_back(t, v);
  sum_ += v;
  sum2_ += v * v;
  while (!q_.empty() && q_.front().first < t - span_) {
    sum_ -= q_.front().second;
    sum2_ -= q_.front().second * q_.front().second;
    q_.pop_front();
  }
}

double SlidingStats::variance() const {
  if (q_.empty()) return 0.0;
  const double m = mean();
  return std::max(0.0, sum2_ / q_.size() - m * m);
}

StepDetector::StepDetector(const StepDetectorOptions& o)
    : o_(o), lp_(o.sample_rate, o.cutoff), window_(o.window), standing_stats_(o.standing_window) {}

int StepDetector::add(double t, double ax, double ay, double az) {
  if (!std::isfinite(t) || !std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(az)) return 0;
  const double f = lp_.filter(std::sqrt(ax * ax + ay * ay + az * az));
  window_.add(t, f);
  standing_stats_.add(t, f);
  const double mean = window_.mean(), var = window_.variance();
  // Standing: little variance over the last standing_window seconds (shorter than the threshold's window, so that
  // the first steps after a stop count).
  standing_ = standing_stats_.variance() < o_.standing_variance;
  int confirmed = 0;
  // A candidate is confirmed once min_step_interval has passed without a higher peak.
  if (have_candidate_ && t - cand_t_ >= o_.min_step_interval) {
    steps_.push_back(cand_t_);
    have_candidate_ = false;
    confirmed = 1;
  }
  if (seen_ >= 2 && prev1_ > prev2_ && prev1_ >= f && !standing_) {
    const double threshold = mean + std::max(o_.min_peak, o_.threshold_factor * std::sqrt(var));
    const bool spaced = steps_.empty() || t1_ - steps_.back() >= o_.min_step_interval;
    if (prev1_ > threshold && spaced) {
      if (!have_candidate_) {
        have_candidate_ = true;
        cand_t_ = t1_;
        cand_v_ = prev1_;
      } else if (prev1_ > cand_v_) {  // a higher peak within the interval replaces the candidate (heel vs sole)
        cand_t_ = t1_;
        cand_v_ = prev1_;
      }
    }
  }
  prev2_ = prev1_;
  prev1_ = f;
  t1_ = t;
  ++seen_;
  return confirmed;
}

double StepDetector::stepFrequency() const {
  if (steps_.size() < 3) return 0.0;
  const size_t k = std::min<size_t>(steps_.size() - 1, 5);
  return k / (steps_.back() - steps_[steps_.size() - 1 - k]);
}

}  // namespace rescue_slam
