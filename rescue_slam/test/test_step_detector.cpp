// Step detection and PDR on synthetic gaits with a known number of steps.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rescue_slam/pedestrian_dead_reckoning.h"

using namespace rescue_slam;

TEST(LowPass4, UnitDcGainAndStrongAttenuationAboveCutoff) {
  LowPass4 f(100.0, 3.0);
  double y = 0;
  for (int i = 0; i < 500; ++i) y = f.filter(2.0);
  EXPECT_NEAR(y, 2.0, 1e-9);
  // A 20 Hz sine: 4th order, > 6 octaves... (20/3)^4 ~ 2000 -> amplitude < 1e-3.
  LowPass4 g(100.0, 3.0);
  double peak = 0;
  for (int i = 0; i < 1000; ++i) {
    const double out = g.filter(std::sin(2 * M_PI * 20.0 * i / 100.0));
    if (i > 200) peak = std::max(peak, std::abs(out));
  }
  EXPECT_LT(peak, 2e-3);
  // At the cutoff a Butterworth passes 1/sqrt(2).
  LowPass4 h(100.0, 3.0);
  peak = 0;
  for (int i = 0; i < 3000; ++i) {
    const double out = h.filter(std::sin(2 * M_PI * 3.0 * i / 100.0));
    if (i > 1000) peak = std::max(peak, std::abs(out));
  }
  EXPECT_NEAR(peak, 1.0 / std::sqrt(2.0), 0.02);
}

namespace {
// A walk: `steps` heel strikes at `freq` Hz (Gaussian impulses on gravity, plus a push-off), sensor tilted arbitrarily
// (the magnitude is what counts), noise, then standing still.
int countSynthetic(int steps, double freq, double noise, double standing_s, unsigned seed) {
  StepDetector d;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  const double walk = steps / freq;
  for (int i = 0; i < static_cast<int>((walk + standing_s + 1.0) * 100); ++i) {
    const double t = i / 100.0;
    double a = 9.81;
    if (t < walk) {
      const double ph = t * freq - std::floor(t * freq);
      a += 4.0 * std::exp(-0.5 * std::pow((ph - 0.5) / 0.06, 2)) +
           1.2 * std::exp(-0.5 * std::pow((ph - 0.85) / 0.08, 2)) - 1.0;
    }
    a += n(rng);
    // Tilted sensor: the same magnitude spread over three axes.
    d.add(t, 0.48 * a, 0.6 * a, 0.64 * a);
  }
  d.add(100.0, 0, 0, 9.81);
  return static_cast<int>(d.steps().size());
}
}  // namespace

TEST(StepDetector, CountsEveryStepAtWalkingFrequencies) {
  EXPECT_EQ(countSynthetic(100, 1.8, 0.2, 5.0, 1), 100);
  EXPECT_EQ(countSynthetic(60, 1.2, 0.2, 5.0, 2), 60);  // slow walk; the push-off must not count twice
  EXPECT_EQ(countSynthetic(80, 2.6, 0.2, 5.0, 3), 80);  // brisk walk
}

TEST(StepDetector, StandingStillCountsNothing) { EXPECT_EQ(countSynthetic(0, 1.8, 0.1, 20.0, 4), 0); }

TEST(StepDetector, IgnoresNonFiniteSamples) {
  StepDetector d;
  EXPECT_EQ(d.add(0.0, NAN, 0, 9.8), 0);
  EXPECT_EQ(d.add(NAN, 0, 0, 9.8), 0);
  EXPECT_TRUE(d.steps().empty());
}

TEST(Pdr, StepsBecomeDisplacementsWithTheThesisNoise) {
  rescue_slam::PdrOptions thesis;
  thesis.sigma_d2_per_m = 0.0025;  // (0.05 m)^2 per m (thesis 3.5; the shipped default is calibrated wider)
  PedestrianDeadReckoning pdr(thesis);
  int steps = 0;
  PdrStep s;
  for (int i = 0; i < 2000; ++i) {
    const double t = i / 100.0, ph = t * 1.8 - std::floor(t * 1.8);
    const double a = 9.81 + 4.0 * std::exp(-0.5 * std::pow((ph - 0.5) / 0.06, 2)) - 0.6;
    if (pdr.add(t, 0, 0, a, 0.25, &s)) {
      ++steps;
      EXPECT_DOUBLE_EQ(s.d, 0.7);
      EXPECT_DOUBLE_EQ(s.heading, 0.25);
      EXPECT_NEAR(s.covariance(0, 0), 0.0025 * 0.7, 1e-15);
      EXPECT_NEAR(s.covariance(1, 1), std::pow(15.0 * M_PI / 180.0, 2), 1e-15);
    }
  }
  EXPECT_NEAR(steps, 36, 1);  // 20 s at 1.8 Hz, the last one still pending
  pdr.calibrateStepLength(30.0, 40);
  EXPECT_DOUBLE_EQ(pdr.stepLength(), 0.75);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
