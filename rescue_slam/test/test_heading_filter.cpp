// HeadingFilter: gyro + compass fusion with magnetic-disturbance rejection, on synthetic IMU streams whose truth is
// known sample by sample.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "rescue_slam/heading_filter.h"

using rescue_slam::HeadingFilter;
using rescue_slam::HeadingFilterOptions;

namespace {
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Truth: turning at 0.2 rad/s for 5 s, straight for 5 s, repeated; 100 Hz.
double truthRate(double t) { return std::fmod(t, 10.0) < 5.0 ? 0.2 : 0.0; }

struct HeadingRun {
  double max_error = 0.0;          // rad, over the whole run (after the first second)
  double max_error_in_zone = 0.0;  // rad, while the compass is disturbed
  bool disturbed_in_zone = false, disturbed_after = false;
};

// compass = truth + offset(t) + noise; gyro = rate + bias + noise.
template <class Offset>
HeadingRun simulate(HeadingFilter* f, double seconds, double gyro_bias, Offset offset, double zone0 = 1e9,
                    double zone1 = -1e9) {
  std::mt19937 rng(7);
  std::normal_distribution<double> compass_noise(0.0, 0.035), gyro_noise(0.0, 0.005);
  HeadingRun run;
  double truth = 3.0;  // near +pi: the heading crosses the wrap
  const double dt = 0.01;
  for (int k = 0; k <= static_cast<int>(seconds / dt); ++k) {
    const double t = k * dt;
    const double rate = truthRate(t);
    truth += rate * dt;
    f->update(t, rate + gyro_bias + gyro_noise(rng), wrap(truth + offset(t) + compass_noise(rng)));
    const double e = std::abs(wrap(f->heading() - truth));
    if (t > 1.0) run.max_error = std::max(run.max_error, e);
    if (t >= zone0 && t < zone1) {
      run.max_error_in_zone = std::max(run.max_error_in_zone, e);
      run.disturbed_in_zone |= f->disturbed();
    }
    if (t > zone1 + 0.5) run.disturbed_after |= f->disturbed();
  }
  return run;
}
}  // namespace

TEST(HeadingFilter, TracksTheTruthAndCrossesTheWrap) {
  HeadingFilter f;
  const HeadingRun r = simulate(&f, 60.0, 0.0, [](double) { return 0.0; });
  EXPECT_LT(r.max_error, 0.02);     // compass sigma 0.035 rad per sample, 100 Hz: the fused heading is far tighter
  EXPECT_EQ(f.disturbances(), 0u);  // lone noisy readings are rejected, not taken for a disturbance
}

TEST(HeadingFilter, EstimatesTheGyroBias) {
  HeadingFilter f;
  simulate(&f, 120.0, 0.02, [](double) { return 0.0; });
  EXPECT_NEAR(f.gyroBias(), 0.02, 0.003);
}

TEST(HeadingFilter, RidesThroughAMagneticDisturbanceOnTheGyro) {
  // The compass is 20 degrees off for 15 s (thesis 1240's north-east wing), while the agent keeps turning.
  HeadingFilter f;
  const double bias = 20.0 * M_PI / 180.0;
  const HeadingRun r = simulate(
      &f, 60.0, 0.003, [&](double t) { return t >= 20.0 && t < 35.0 ? bias : 0.0; }, 20.0, 35.0);
  EXPECT_TRUE(r.disturbed_in_zone);
  EXPECT_FALSE(r.disturbed_after);
  EXPECT_LT(r.max_error_in_zone, 1.0 * M_PI / 180.0);  // a raw compass would be 20 degrees off
  EXPECT_LT(r.max_error, 2.0 * M_PI / 180.0);
  EXPECT_EQ(f.disturbances(), 1u);
  EXPECT_EQ(f.reacquired(), 0u);
}

TEST(HeadingFilter, TakesTheCompassAgainAfterALongDisturbance) {
  // A compass that stays 20 degrees off: after max_disturbance the filter follows it again (a gyro-only heading
  // cannot be trusted for ever).
  HeadingFilterOptions o;
  o.max_disturbance = 10.0;
  HeadingFilter f(o);
  const double off = 20.0 * M_PI / 180.0;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.035);
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * 0.01;
    f.update(t, 0.0, (t >= 5.0 ? off : 0.0) + n(rng));
  }
  EXPECT_EQ(f.reacquired(), 1u);
  EXPECT_NEAR(f.heading(), off, 0.02);
}

TEST(HeadingFilter, SkipsNonFiniteSamplesAndOldStamps) {
  HeadingFilter f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(f.update(0.0, nan, 0.0));
  EXPECT_FALSE(f.initialized());
  EXPECT_TRUE(f.update(0.0, 0.0, 1.0));
  EXPECT_FALSE(f.update(0.01, 0.0, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(f.update(0.0, 0.0, 1.0));  // not newer
  EXPECT_TRUE(f.update(0.02, 0.0, 1.0));
  EXPECT_EQ(f.invalid(), 2u);
  EXPECT_NEAR(f.heading(), 1.0, 1e-9);
}

TEST(HeadingFilter, AGapLetsTheCompassPlaceTheHeadingAgain) {
  HeadingFilter f;
  for (int k = 0; k < 100; ++k) f.update(k * 0.01, 0.0, 0.5);
  // 5 s without samples, during which the agent turned 90 degrees: the first compass reading after is accepted.
  f.update(6.0, 0.0, 0.5 + M_PI / 2);
  EXPECT_FALSE(f.disturbed());
  EXPECT_NEAR(f.heading(), 0.5 + M_PI / 2, 0.01);
}

TEST(HeadingFilter, KnowsTheStartHeadingBetterAsTimeGoesOn) {
  // The heading at the first sample, from the current estimate turned back by the gyro: every compass reading since
  // informs it (one reading's noise is 2 degrees). A gap ends that knowledge.
  HeadingFilter f;
  simulate(&f, 30.0, 0.0, [](double) { return 0.0; });
  double start = 0.0;
  ASSERT_TRUE(f.startHeading(&start));
  EXPECT_NEAR(wrap(start - 3.0), 0.0, 0.01);  // simulate() starts at 3.0 rad
  f.update(40.0, 0.0, 0.0);                   // 10 s after its last sample
  EXPECT_FALSE(f.startHeading(&start));
}

TEST(HeadingFilter, VerticalRateOfATiltedImu) {
  const Eigen::Vector3d about_body_y(0.0, 0.3, 0.0);
  EXPECT_NEAR(rescue_slam::verticalRate(Eigen::Quaterniond::Identity(), about_body_y), 0.0, 1e-12);
  // Rolled 90 degrees: the body's y axis points up, so a turn about it is a turn of the heading.
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(rescue_slam::verticalRate(rolled, about_body_y), 0.3, 1e-12);
}
