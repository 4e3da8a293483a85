// The Zerg's wheel-ground contact model (wheel_ground.h) against hand-derived expectations.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "rescue_sim/wheel_ground.h"

using namespace rescue_sim;

namespace {

constexpr double kG = 9.81;
std::array<WheelContact, 4> floorOf(double mu, double crr, double s0 = 0.05) {
  WheelContact c;
  c.friction = mu;
  c.rolling_resistance = crr;
  c.slip_constant = s0;
  return {c, c, c, c};
}

}  // namespace

TEST(WheelGround, CruisingEveryWheelCarriesItsRollingResistance) {
  WheelGroundOptions o;
  const double v = 0.4, mu = 0.8, crr = 0.05;
  const WheelGroundResult r = solveWheelGround(o, v, 0.0, 0.0, floorOf(mu, crr));
  // Each wheel pushes c_rr N0; its slip solves c_rr = mu (1 - exp(-s / s0)).
  const double s = -0.05 * std::log(1.0 - crr / mu);
  for (int w = 0; w < 4; ++w) {
    EXPECT_NEAR(r.traction[w], crr, 1e-9);
    EXPECT_NEAR(r.slip[w], s, 1e-9);
    EXPECT_NEAR(r.wheel_speed[w], v * (1.0 + s), 1e-9);
    EXPECT_NEAR(r.load[w], 1.0, 1e-12);
  }
  EXPECT_FALSE(r.clipped);
}

TEST(WheelGround, StandingStillNothingSlips) {
  const WheelGroundResult r = solveWheelGround(WheelGroundOptions(), 0.0, 0.0, 0.0, floorOf(0.5, 0.1));
  for (int w = 0; w < 4; ++w) {
    EXPECT_NEAR(r.wheel_speed[w], 0.0, 1e-9);
    EXPECT_NEAR(r.slip[w], 0.0, 1e-9);
  }
}

TEST(WheelGround, AcceleratingTheUnloadedFrontWheelsSlipMore) {
  WheelGroundOptions o;
  const double v = 0.3, a = 1.5, mu = 0.4, crr = 0.02;
  const WheelGroundResult r = solveWheelGround(o, v, 0.0, a, floorOf(mu, crr));
  const double transfer = 2.0 * a * o.com_height / (kG * o.axle_distance);
  for (int side = 0; side < 2; ++side) {
    const int f = side, rr = side + 2;
    EXPECT_NEAR(r.load[f], 1.0 - transfer, 1e-12);
    EXPECT_NEAR(r.load[rr], 1.0 + transfer, 1e-12);
    // The side pushes m a / 2 plus its rolling resistance: 2 a / g + 2 c_rr in units of N0.
    EXPECT_NEAR(r.traction[f] + r.traction[rr], 2.0 * a / kG + crr * 2.0, 1e-9);
    EXPECT_GT(r.slip[f], r.slip[rr]);
    EXPECT_GT(r.slip[rr], 0.0);
    EXPECT_GT(r.wheel_speed[f], r.wheel_speed[rr]);  // the front wheel pushes less, so its motor turns faster
    EXPECT_LT(r.traction[f], r.traction[rr]);
    // One motor line per side: speed + drop x load is the same for both wheels.
    EXPECT_NEAR(r.wheel_speed[f] + o.motor_speed_drop * r.traction[f],
                r.wheel_speed[rr] + o.motor_speed_drop * r.traction[rr], 1e-9);
  }
}

TEST(WheelGround, BrakingTheWheelsTurnSlowerThanTheGround) {
  const WheelGroundResult r = solveWheelGround(WheelGroundOptions(), 0.4, 0.0, -2.0, floorOf(0.35, 0.02));
  for (int w = 0; w < 4; ++w) {
    EXPECT_LT(r.slip[w], 0.0);
    EXPECT_LT(r.wheel_speed[w], 0.4);
  }
}

TEST(WheelGround, SkidTurnOuterWheelsPushInnerWheelsBrake) {
  WheelGroundOptions o;
  o.com_height = 0.0;  // no load transfer: the side forces are the turning moment's alone
  const double v = 0.2, omega = 0.6, mu = 0.8, crr = 0.02;
  const WheelGroundResult r = solveWheelGround(o, v, omega, 0.0, floorOf(mu, crr));
  // Moment of the scrubbing wheels: 4 mu_lat N0 L/2 tanh(|omega| L/2 / v_scrub) with mu_lat = mu / sqrt(1 + (L/B)^2);
  // the sides answer with -+ M / B.
  const double share = 1.0 / std::hypot(1.0, o.axle_distance / o.wheel_base);  // friction circle
  const double m = 4.0 * share * mu * 0.5 * o.axle_distance * std::tanh(omega * 0.5 * o.axle_distance / o.scrub_speed);
  const double left = r.traction[0] + r.traction[2], right = r.traction[1] + r.traction[3];
  EXPECT_NEAR(right - left, 2.0 * m / o.wheel_base, 1e-9);
  EXPECT_NEAR(right + left, 4.0 * crr, 1e-9);
  const double ground_left = v - 0.5 * omega * o.wheel_base, ground_right = v + 0.5 * omega * o.wheel_base;
  EXPECT_GT(r.wheel_speed[1], ground_right);  // outer (right, turning left) wheels over-report
  EXPECT_LT(r.wheel_speed[0], ground_left);   // inner wheels under-report
  // So the wheels alone see more rotation than the body made (why the Zerg takes its rotation from the IMU).
  const double wheel_rate =
      (0.5 * (r.wheel_speed[1] + r.wheel_speed[3]) - 0.5 * (r.wheel_speed[0] + r.wheel_speed[2])) / o.wheel_base;
  EXPECT_GT(wheel_rate, omega * 1.02);
  // Both wheels of a side are alike (same floor, same load).
  EXPECT_NEAR(r.wheel_speed[0], r.wheel_speed[2], 1e-9);
}

TEST(WheelGround, TurningOnTheSpotStaysFinite) {
  const WheelGroundResult r = solveWheelGround(WheelGroundOptions(), 0.0, 1.0, 0.0, floorOf(0.8, 0.02));
  for (int w = 0; w < 4; ++w) EXPECT_TRUE(std::isfinite(r.wheel_speed[w]) && std::isfinite(r.slip[w]));
  EXPECT_GT(r.wheel_speed[1], 0.0);
  EXPECT_LT(r.wheel_speed[0], 0.0);
}

TEST(WheelGround, TheWheelOnAWetPatchSpinsTheOtherTakesTheLoad) {
  WheelGroundOptions o;
  const double v = 0.4, crr = 0.12;  // loose debris
  std::array<WheelContact, 4> floor = floorOf(0.5, crr);
  floor[0].friction = 0.08;  // left front on a puddle
  const WheelGroundResult r = solveWheelGround(o, v, 0.0, 0.0, floor);
  EXPECT_LE(r.traction[0], 0.08 + 1e-12);  // it cannot push more than its traction
  EXPECT_NEAR(r.traction[0] + r.traction[2], 2.0 * crr, 1e-9);
  EXPECT_GT(r.traction[2], crr);                          // the rear wheel carries the rest
  EXPECT_GT(r.slip[0], 0.05);                             // spins: above the simulator's slip threshold
  EXPECT_GT(r.wheel_speed[0] - r.wheel_speed[2], 0.02);   // a front-rear difference the classifier can see
  EXPECT_NEAR(r.wheel_speed[1], r.wheel_speed[3], 1e-9);  // the right side is untouched
  EXPECT_FALSE(r.clipped);
}

TEST(WheelGround, MoreThanTheFloorCanGiveIsClipped) {
  const WheelGroundResult r = solveWheelGround(WheelGroundOptions(), 0.3, 0.0, 5.0, floorOf(0.2, 0.02));
  EXPECT_TRUE(r.clipped);
  for (int w = 0; w < 4; ++w) {
    EXPECT_TRUE(std::isfinite(r.slip[w]));
    EXPECT_GT(r.slip[w], 0.15);  // near the top of the slip curve
  }
}

TEST(WheelGround, PresetsByName) {
  Surface s;
  ASSERT_TRUE(surfacePreset("wet_floor", &s));
  EXPECT_NEAR(s.friction, 0.35, 1e-12);
  ASSERT_TRUE(surfacePreset("loose_debris", &s));
  EXPECT_NEAR(s.rolling_resistance, 0.12, 1e-12);
  EXPECT_FALSE(surfacePreset("ice", &s));
  EXPECT_NEAR(s.rolling_resistance, 0.12, 1e-12);  // untouched
}

TEST(WheelGround, GroundThatShearsSlipsMoreForTheSamePush) {
  // The same traction demand on a hard floor (s0 0.05) and on sand-like ground (s0 0.25): slip scales with s0.
  const WheelGroundResult hard = solveWheelGround(WheelGroundOptions(), 0.4, 0.0, 0.0, floorOf(0.5, 0.1, 0.05));
  const WheelGroundResult soft = solveWheelGround(WheelGroundOptions(), 0.4, 0.0, 0.0, floorOf(0.5, 0.1, 0.25));
  for (int w = 0; w < 4; ++w) EXPECT_NEAR(soft.slip[w], 5.0 * hard.slip[w], 1e-9);
}
