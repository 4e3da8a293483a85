// Analytic checks of the Kalman dead reckoning of thesis eqs 3.3-3.7.
#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "rescue_slam/dead_reckoning.h"

using rescue_slam::KalmanDeadReckoning;
using rescue_slam::MotionNoiseOptions;
using rescue_slam::Pose2D;

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(rescue_slam::wrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(rescue_slam::wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(rescue_slam::wrapAngle(-0.5), -0.5, 1e-12);
  EXPECT_NEAR(rescue_slam::wrapAngle(2.0 * M_PI + 0.25), 0.25, 1e-12);
}

TEST(MotionCovariance, ScalesWithDistanceAndAbsoluteAngle) {
  MotionNoiseOptions o;
  o.sigma_d = 0.1;
  o.sigma_alpha = 0.2;
  o.sigma_alpha_floor = 0.0;
  const Eigen::Matrix2d s = rescue_slam::motionCovariance(-2.0, -0.5, o);
  EXPECT_NEAR(s(0, 0), 2.0 * 0.01, 1e-15);
  EXPECT_NEAR(s(1, 1), 0.5 * 0.04, 1e-15);  // |alpha|, not alpha [SPEC A5]
  EXPECT_EQ(s(0, 1), 0.0);
}

// The Jacobians of eqs 3.6 and 3.7 agree with central differences of F.
TEST(Jacobians, MatchNumericDifferentiation) {
  const Pose2D p{1.0, -2.0, 0.7};
  const double d = 0.35, alpha = -0.2, h = 1e-6;
  const Eigen::Matrix3d jl = KalmanDeadReckoning::poseJacobian(p.theta, d);
  const Eigen::Matrix<double, 3, 2> ju = KalmanDeadReckoning::inputJacobian(p.theta);
  auto asVec = [](const Pose2D& q) { return Eigen::Vector3d(q.x, q.y, q.theta); };
  for (int k = 0; k < 3; ++k) {
    Pose2D a = p, b = p;
    (k == 0 ? a.x : k == 1 ? a.y : a.theta) += h;
    (k == 0 ? b.x : k == 1 ? b.y : b.theta) -= h;
    const Eigen::Vector3d col =
        (asVec(KalmanDeadReckoning::move(a, d, alpha)) - asVec(KalmanDeadReckoning::move(b, d, alpha))) / (2 * h);
    EXPECT_TRUE(col.isApprox(jl.col(k), 1e-7)) << "pose column " << k << ": " << col.transpose();
  }
  const Eigen::Vector3d dd =
      (asVec(KalmanDeadReckoning::move(p, d + h, alpha)) - asVec(KalmanDeadReckoning::move(p, d - h, alpha))) / (2 * h);
  const Eigen::Vector3d da =
      (asVec(KalmanDeadReckoning::move(p, d, alpha + h)) - asVec(KalmanDeadReckoning::move(p, d, alpha - h))) / (2 * h);
  EXPECT_TRUE(dd.isApprox(ju.col(0), 1e-7));
  EXPECT_TRUE(da.isApprox(ju.col(1), 1e-7));
}

// Straight drive along x with distance noise only: Var(x) grows linearly, y and theta stay certain.
TEST(StraightLine, DistanceVarianceIsLinear) {
  KalmanDeadReckoning f;
  MotionNoiseOptions o;
  o.sigma_alpha = 0.0;
  o.sigma_alpha_floor = 0.0;
  for (int i = 0; i < 100; ++i) f.predict(0.05, 0.0, rescue_slam::motionCovariance(0.05, 0.0, o));
  EXPECT_NEAR(f.pose().x, 5.0, 1e-12);
  EXPECT_NEAR(f.pose().y, 0.0, 1e-12);
  EXPECT_NEAR(f.covariance()(0, 0), 5.0 * o.sigma_d * o.sigma_d, 1e-15);
  EXPECT_NEAR(f.covariance()(1, 1), 0.0, 1e-15);
  EXPECT_NEAR(f.distanceTravelled(), 5.0, 1e-12);
}

// Heading noise injected at every step of a straight drive of n steps of length d: the linearised lateral variance
// is sum_{k=1}^{n-1} (k d)^2 ... exactly: step j's heading error moves every later step, so
//   Var(y_n) = s^2 d^2 sum_{j=1}^{n-1} (n - j)^2 = s^2 d^2 (n-1) n (2n-1) / 6, with s^2 the per-step variance.
TEST(StraightLine, LateralVarianceFromHeadingNoise) {
  KalmanDeadReckoning f;
  const int n = 40;
  const double d = 0.1, s2 = 1e-4;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  cov(1, 1) = s2;
  for (int i = 0; i < n; ++i) f.predict(d, 0.0, cov);
  const double expected = s2 * d * d * (n - 1) * n * (2.0 * n - 1) / 6.0;
  EXPECT_NEAR(f.covariance()(1, 1), expected, 1e-12);
  EXPECT_NEAR(f.covariance()(2, 2), n * s2, 1e-15);
  // y and theta are correlated: cov(y, theta) = s^2 d sum_j (n - j) over j = 1..n-1 ... = s^2 d n (n-1) / 2.
  EXPECT_NEAR(f.covariance()(1, 2), s2 * d * n * (n - 1) / 2.0, 1e-12);
}

// n equal steps of (d, 2 pi / n) drive a regular polygon that closes on the start pose.
TEST(Circle, ClosesOnItself) {
  KalmanDeadReckoning f;
  const int n = 360;
  const double d = 0.02;
  MotionNoiseOptions o;
  Eigen::Matrix3d previous = f.covariance();
  for (int i = 0; i < n; ++i) {
    f.predict(d, 2.0 * M_PI / n, rescue_slam::motionCovariance(d, 2.0 * M_PI / n, o));
    EXPECT_GE(f.covariance().trace(), previous.trace());  // uncertainty never shrinks while dead reckoning
    previous = f.covariance();
    if (i == n / 2 - 1) {
      // Half way round: the vertex opposite the start on the polygon's circumcircle (radius r, centre
      // (d/2, r cos(alpha/2))), i.e. at distance 2r in direction pi/2 - alpha/2.
      const double alpha = 2.0 * M_PI / n;
      const double r = d / (2.0 * std::sin(alpha / 2.0));
      EXPECT_NEAR(f.pose().x, 2.0 * r * std::sin(alpha / 2.0), 1e-9);
      EXPECT_NEAR(f.pose().y, 2.0 * r * std::cos(alpha / 2.0), 1e-9);
      EXPECT_NEAR(std::abs(f.pose().theta), M_PI, 1e-9);
    }
  }
  EXPECT_NEAR(f.pose().x, 0.0, 1e-9);
  EXPECT_NEAR(f.pose().y, 0.0, 1e-9);
  EXPECT_NEAR(f.pose().theta, 0.0, 1e-9);
  EXPECT_NEAR(f.angleTurned(), 2.0 * M_PI, 1e-9);
  // The covariance is a valid (positive semi-definite, symmetric) matrix.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(f.covariance());
  EXPECT_GE(es.eigenvalues().minCoeff(), -1e-15);
  EXPECT_TRUE(f.covariance().isApprox(f.covariance().transpose()));
}

TEST(AbsoluteHeading, HeadingVarianceDoesNotAccumulate) {
  KalmanDeadReckoning f;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  cov(0, 0) = 0.0025 * 0.7;  // (0.05 m)^2 per m of a 0.7 m step
  cov(1, 1) = std::pow(15.0 * M_PI / 180.0, 2);
  for (int i = 0; i < 100; ++i) f.predictAbsoluteHeading(0.7, M_PI / 2, cov);
  EXPECT_NEAR(f.pose().x, 0.0, 1e-9);
  EXPECT_NEAR(f.pose().y, 70.0, 1e-9);
  EXPECT_NEAR(f.covariance()(2, 2), cov(1, 1), 1e-15);
  // Along the walk (y) the distance variance sums; across it (x) each step's heading error moves only that step.
  EXPECT_NEAR(f.covariance()(1, 1), 100 * cov(0, 0), 1e-12);
  EXPECT_NEAR(f.covariance()(0, 0), 100 * 0.49 * cov(1, 1), 1e-9);
}

TEST(HeadingIncrement, FirstSetsReferenceThenWrapsDifferences) {
  rescue_slam::HeadingIncrement h;
  EXPECT_EQ(h.update(3.0), 0.0);
  EXPECT_NEAR(h.update(-3.0), 2.0 * M_PI - 6.0, 1e-12);  // crossing +-pi is a small positive turn
  EXPECT_NEAR(h.update(-3.1), -0.1, 1e-12);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
