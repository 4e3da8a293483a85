// SE(2) helpers against hand-computed poses.
#include <cmath>

#include <gtest/gtest.h>

#include "rescue_common/se2.h"

using namespace rescue_common;

TEST(Se2, WrapAngleIntoMinusPiPi) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
  EXPECT_NEAR(wrapAngle(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);  // the interval is (-pi, pi]
  EXPECT_NEAR(wrapAngle(M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(7.0 * M_PI), M_PI, 1e-9);
}

TEST(Se2, ComposeAndRelativeByHand) {
  // A robot at (1, 2) facing +y moves 1 m forward and turns left by 90 degrees: it ends at (1, 3) facing -x.
  const Eigen::Vector3d a(1.0, 2.0, M_PI / 2.0), b(1.0, 0.0, M_PI / 2.0);
  const Eigen::Vector3d c = composePose(a, b);
  EXPECT_NEAR(c.x(), 1.0, 1e-12);
  EXPECT_NEAR(c.y(), 3.0, 1e-12);
  EXPECT_NEAR(c.z(), M_PI, 1e-12);
  const Eigen::Vector3d back = relativePose(a, c);
  EXPECT_TRUE(back.isApprox(b, 1e-12));
  const Eigen::Vector3d i = inversePose(a);  // the origin seen from a: 2 m to its right, 1 m behind
  EXPECT_NEAR(i.x(), -2.0, 1e-12);
  EXPECT_NEAR(i.y(), 1.0, 1e-12);
  EXPECT_NEAR(i.z(), -M_PI / 2.0, 1e-12);
  EXPECT_TRUE(composePose(a, i).isZero(1e-12));
}

TEST(Se2, JacobiansMatchFiniteDifferences) {
  const Eigen::Vector3d a(0.3, -1.2, 0.7), b(0.5, 0.25, -0.4);
  const Eigen::Matrix3d ja = composeJacobianA(a, b), jb = composeJacobianB(a);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    const Eigen::Vector3d na = (composePose(a + d, b) - composePose(a - d, b)) / (2 * h);
    const Eigen::Vector3d nb = (composePose(a, b + d) - composePose(a, b - d)) / (2 * h);
    EXPECT_TRUE(na.isApprox(ja.col(k), 1e-6)) << k;
    EXPECT_TRUE(nb.isApprox(jb.col(k), 1e-6)) << k;
  }
}

TEST(Se2, YawOfQuaternion) {
  const double yaw = 2.5;
  EXPECT_NEAR(yawOfQuaternion(std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)), yaw, 1e-12);
  // Pitched by 30 degrees about y after the yaw: the yaw is unchanged (ZYX convention).
  const double p = M_PI / 6, cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cp = std::cos(p / 2), sp = std::sin(p / 2);
  EXPECT_NEAR(yawOfQuaternion(cy * cp, -sy * sp, cy * sp, sy * cp), yaw, 1e-12);
}
