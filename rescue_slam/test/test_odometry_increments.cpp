// Increments from odometry poses: they rebuild the path under the dead-reckoning model, and resets, gaps, NaNs and
// stale poses are refused without losing the accepted motion.
#include <cmath>

#include <gtest/gtest.h>

#include "rescue_slam/odometry_increments.h"

using namespace rescue_slam;

TEST(OdometryIncrements, IncrementsRebuildTheOdometryPath) {
  // A robot driving an arc (0.4 m/s, 0.3 rad/s) sampled at 20 Hz: integrating the increments through the model
  // of eq 3.3 (KalmanDeadReckoning) ends where the odometry ends.
  OdometryIncrements inc;
  KalmanDeadReckoning dr;
  Pose2D p;
  p.x = 3.0, p.y = -1.0, p.theta = 2.0;  // the odometry frame's origin is not the robot's start
  OdometryIncrement u;
  EXPECT_EQ(inc.add(0.0, p, &u), OdometryIncrements::FIRST);
  Pose2D start = p;
  for (int k = 1; k <= 400; ++k) {
    const double t = 0.05 * k;
    Pose2D q;
    // Exact arc: radius 0.4 / 0.3.
    const double r = 0.4 / 0.3, th = start.theta + 0.3 * t;
    q.x = start.x + r * (std::sin(th) - std::sin(start.theta));
    q.y = start.y - r * (std::cos(th) - std::cos(start.theta));
    q.theta = wrapAngle(th);
    ASSERT_EQ(inc.add(t, q, &u), OdometryIncrements::INCREMENT);
    EXPECT_LT(std::abs(u.lateral), 1e-3);  // a car-like path: almost no sideways motion
    dr.predict(u.d, u.alpha, Eigen::Matrix2d::Identity() * 1e-6);
    p = q;
  }
  // In the start frame: the odometry's end relative to its start.
  const double c = std::cos(start.theta), s = std::sin(start.theta);
  const double ex = c * (p.x - start.x) + s * (p.y - start.y), ey = -s * (p.x - start.x) + c * (p.y - start.y);
  EXPECT_NEAR(dr.pose().x, ex, 0.01);
  EXPECT_NEAR(dr.pose().y, ey, 0.01);
  EXPECT_NEAR(wrapAngle(dr.pose().theta - (p.theta - start.theta)), 0.0, 1e-9);
}

TEST(OdometryIncrements, ReversingAndStrafingAreWhatTheyAre) {
  Pose2D a, b;
  a.theta = M_PI / 2;  // facing +y
  b.x = 0.1, b.y = -0.5, b.theta = M_PI / 2 + 0.2;
  const OdometryIncrement u = incrementBetween(a, b);
  EXPECT_NEAR(u.d, -0.5, 1e-12);        // backwards
  EXPECT_NEAR(u.lateral, -0.1, 1e-12);  // to the right
  EXPECT_NEAR(u.alpha, 0.2, 1e-12);
}

TEST(OdometryIncrements, BadPosesAreDroppedAndResetsStartOver) {
  OdometryIncrements inc;
  OdometryIncrement u;
  Pose2D p;
  ASSERT_EQ(inc.add(1.0, p, &u), OdometryIncrements::FIRST);
  Pose2D nan = p;
  nan.x = std::nan("");
  EXPECT_EQ(inc.add(1.1, nan, &u), OdometryIncrements::NON_FINITE);
  p.x = 0.1;
  EXPECT_EQ(inc.add(1.0, p, &u), OdometryIncrements::OUT_OF_ORDER);  // not after the last accepted one
  ASSERT_EQ(inc.add(1.2, p, &u), OdometryIncrements::INCREMENT);
  EXPECT_NEAR(u.d, 0.1, 1e-12);  // from the last accepted pose: the NaN and the stale one changed nothing
  Pose2D reset;
  reset.x = 50.0;  // the driver reset its odometry
  EXPECT_EQ(inc.add(1.3, reset, &u), OdometryIncrements::JUMP);
  reset.x = 50.2;
  ASSERT_EQ(inc.add(1.4, reset, &u), OdometryIncrements::INCREMENT);  // motion goes on from the new origin
  EXPECT_NEAR(u.d, 0.2, 1e-12);
  reset.x = 50.3;
  EXPECT_EQ(inc.add(10.0, reset, &u), OdometryIncrements::GAP);
  reset.x = 50.4;
  ASSERT_EQ(inc.add(10.1, reset, &u), OdometryIncrements::INCREMENT);
  EXPECT_NEAR(u.d, 0.1, 1e-12);
}
