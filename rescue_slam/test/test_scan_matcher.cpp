// Scan matcher: likelihood field values and gradients, SE(2) helpers, recovery of a known motion in a synthetic room,
// information fusion in a corridor (only the constrained direction is corrected), the odometry fallbacks, and the
// absolute heading aid.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "rescue_slam/scan_matcher.h"

using rescue_slam::LaserScan2D;
using rescue_slam::LikelihoodField;
using rescue_slam::ScanMatcher;
using rescue_slam::ScanMatcherOptions;
using rescue_slam::ScanMatchStatus;

namespace {

// Ray cast from pose (x, y, theta) against axis-aligned segments; 181 readings over 180 degrees, 20 m max.
struct Segment {
  double x0, y0, x1, y1;
};

LaserScan2D castScan(const std::vector<Segment>& walls, double px, double py, double pth, double range_max = 20.0) {
  LaserScan2D s;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / 180;
  s.range_min = 0.05;
  s.range_max = range_max;
  for (int i = 0; i <= 180; ++i) {
    const double a = pth + s.angle_min + i * s.angle_increment;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = range_max;
    for (const auto& w : walls) {
      const double ex = w.x1 - w.x0, ey = w.y1 - w.y0;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double t = ((w.x0 - px) * ey - (w.y0 - py) * ex) / den;
      const double u = ((w.x0 - px) * dy - (w.y0 - py) * dx) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    s.ranges.push_back(static_cast<float>(best));
  }
  return s;
}

// A 10 x 6 m room with an L-shaped cabinet and a pillar: structure in every direction.
std::vector<Segment> room() {
  return {{0, 0, 10, 0},    {10, 0, 10, 6}, {10, 6, 0, 6},  {0, 6, 0, 0},       {3, 0, 3, 1.5},
          {3, 1.5, 4, 1.5}, {6.5, 4, 7, 4}, {7, 4, 7, 4.5}, {7, 4.5, 6.5, 4.5}, {6.5, 4.5, 6.5, 4}};
}

// A 200 m long, 2 m wide corridor without doors: no structure along x within the 20 m range.
std::vector<Segment> corridor() { return {{-100, -1, 100, -1}, {-100, 1, 100, 1}}; }

}  // namespace

TEST(LikelihoodField, PeakAtPointAndGaussianFalloff) {
  LikelihoodField f;
  f.build({Eigen::Vector2d(1.0, 2.0)}, 0.01, 0.05, 0.5);
  EXPECT_NEAR(f.value(Eigen::Vector2d(1.0, 2.0)), 1.0, 0.01);
  // One sigma away: exp(-1/2).
  EXPECT_NEAR(f.value(Eigen::Vector2d(1.05, 2.0)), std::exp(-0.5), 0.02);
  EXPECT_NEAR(f.value(Eigen::Vector2d(1.0, 2.0 - 0.1)), std::exp(-2.0), 0.02);
  // Beyond 3 sigma and outside the grid: zero.
  EXPECT_EQ(f.value(Eigen::Vector2d(1.2, 2.0)), 0.0);
  EXPECT_EQ(f.value(Eigen::Vector2d(50.0, 2.0)), 0.0);
}

TEST(LikelihoodField, GradientMatchesFiniteDifferences) {
  LikelihoodField f;
  f.build({Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, 0.1)}, 0.01, 0.08, 0.5);
  for (const Eigen::Vector2d p :
       {Eigen::Vector2d(0.05, 0.03), Eigen::Vector2d(0.2, 0.0), Eigen::Vector2d(-0.1, 0.07)}) {
    Eigen::Vector2d g;
    f.value(p, &g);
    const double h = 1e-4;
    const double gx = (f.value(p + Eigen::Vector2d(h, 0)) - f.value(p - Eigen::Vector2d(h, 0))) / (2 * h);
    const double gy = (f.value(p + Eigen::Vector2d(0, h)) - f.value(p - Eigen::Vector2d(0, h))) / (2 * h);
    EXPECT_NEAR(g.x(), gx, 0.05 * std::max(1.0, std::abs(gx)));
    EXPECT_NEAR(g.y(), gy, 0.05 * std::max(1.0, std::abs(gy)));
  }
}

TEST(ScanMatcher, RecoversTrueMotionFromBiasedOdometry) {
  // The robot drives 2 m along x and turns 20 degrees; odometry reports 10 % too far and 3 degrees too little
  // turn per step, so it ends about 0.2 m and 3 degrees off. The matcher must follow the truth.
  const auto walls = room();
  ScanMatcher m(ScanMatcherOptions(), rescue_slam::Pose2D{2.0, 3.0, 0.0});
  const int steps = 20;
  double x = 2.0, th = 0.0, ox = 2.0, oth = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 0.02 * 0.02, 0.02 * 0.02, 0.03 * 0.03;
  m.update(castScan(walls, x, 3.0, th), Eigen::Vector3d::Zero(), cov);
  for (int i = 0; i < steps; ++i) {
    const double step = 0.1, turn = 0.0175;
    x += step * std::cos(th);
    th += turn;
    ox += 1.1 * step * std::cos(oth);
    oth += turn - (i < 1 ? 0.0524 : 0.0);  // one 3-degree heading error early on
    const auto r = m.update(castScan(walls, x, 3.0 + 0.0, th),
                            Eigen::Vector3d(1.1 * step, 0.0, turn - (i < 1 ? 0.0524 : 0.0)), cov);
    EXPECT_EQ(r.status, ScanMatchStatus::MATCHED) << i;
  }
  // 3 cm along x (2 cm before the match counted each metre of wall once: the odometry's claimed 2 cm per step now
  // carries more weight against its 1 cm per step bias).
  EXPECT_NEAR(m.pose().x, x, 0.03);
  EXPECT_NEAR(m.pose().y, 3.0, 0.02);
  EXPECT_NEAR(m.pose().theta, th, 0.005);
  // Odometry alone would be far off: the test can fail.
  EXPECT_GT(std::abs(ox - x), 0.15);
}

TEST(ScanMatcher, CorridorCorrectsOnlyTheConstrainedDirection) {
  // In a featureless corridor the scan fixes y and heading, not x: the fused x must follow odometry, y the scan.
  ScanMatcherOptions o;
  o.revisit_radius = 0.0;
  ScanMatcher m(o, rescue_slam::Pose2D{0.0, 0.0, 0.0});
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02;
  m.update(castScan(corridor(), 0.0, 0.0, 0.0), Eigen::Vector3d::Zero(), cov);
  // Truth: 0.3 m along x, 0 lateral. Odometry: 0.4 m along x and 0.1 m lateral drift.
  const auto r = m.update(castScan(corridor(), 0.3, 0.0, 0.0), Eigen::Vector3d(0.4, 0.1, 0.0), cov);
  ASSERT_EQ(r.status, ScanMatchStatus::MATCHED);
  EXPECT_NEAR(r.pose.y, 0.0, 0.02);  // the walls fix y
  EXPECT_NEAR(r.pose.x, 0.4, 0.05);  // nothing fixes x: odometry's value stands
  // The covariance says so: x stays less certain than y. (Not by orders of magnitude: the few readings where the
  // first scan's 20 m range ended mark an edge of the local map, which a match does feel.)
  EXPECT_GT(r.increment_covariance(0, 0), 2.0 * r.increment_covariance(1, 1));
}

TEST(ScanMatcher, FarReadingsAndEmptyScansFallBackToOdometry) {
  ScanMatcher m(ScanMatcherOptions(), rescue_slam::Pose2D{2.0, 3.0, 0.0});
  const Eigen::Matrix3d cov = 1e-4 * Eigen::Matrix3d::Identity();
  m.update(castScan(room(), 2.0, 3.0, 0.0), Eigen::Vector3d::Zero(), cov);
  // Every reading at range_max: nothing returned.
  LaserScan2D empty = castScan({}, 2.0, 3.0, 0.0);
  auto r = m.update(empty, Eigen::Vector3d(0.1, 0.0, 0.0), cov);
  EXPECT_EQ(r.status, ScanMatchStatus::FAR_READINGS);
  EXPECT_NEAR(r.pose.x, 2.1, 1e-9);
  // NaN readings are skipped, not propagated.
  LaserScan2D nan_scan = castScan(room(), 2.1, 3.0, 0.0);
  for (size_t i = 0; i < nan_scan.ranges.size(); i += 2) nan_scan.ranges[i] = std::nanf("");
  r = m.update(nan_scan, Eigen::Vector3d::Zero(), cov);
  EXPECT_TRUE(std::isfinite(r.pose.x) && std::isfinite(r.pose.y) && std::isfinite(r.pose.theta));
  // An empty range vector: too few points, odometry only.
  LaserScan2D none = nan_scan;
  none.ranges.clear();
  r = m.update(none, Eigen::Vector3d(0.05, 0.0, 0.0), cov);
  EXPECT_NE(r.status, ScanMatchStatus::MATCHED);
  EXPECT_TRUE(r.covariance.allFinite());
}

TEST(ScanMatcher, PointsThatShareTheirErrorsCountOnce) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 10; ++i) pts.emplace_back(0.05 + 0.08 * i, 0.5);  // 10 points along 0.8 m of one wall
  EXPECT_DOUBLE_EQ(rescue_slam::pointGroupInflation(pts, 1.0), 10.0);   // one 1 m group: counted once
  EXPECT_DOUBLE_EQ(rescue_slam::pointGroupInflation(pts, 0.4), 5.0);    // two groups of 0.4 m
  EXPECT_DOUBLE_EQ(rescue_slam::pointGroupInflation(pts, 0.0), 1.0);    // off: every point independent
  pts.emplace_back(-3.0, -3.0);                                         // a second wall far away
  EXPECT_DOUBLE_EQ(rescue_slam::pointGroupInflation(pts, 1.0), 5.5);
  EXPECT_DOUBLE_EQ(rescue_slam::pointGroupInflation({}, 1.0), 1.0);
}

TEST(ScanMatcher, ResidualCorrelationWidensTheMatchCovariance) {
  // The same scans with and without the grouping: the match's covariance grows, so the fused increment leans more
  // on the odometry (here 5 cm too long) and is less certain.
  auto run = [](double length) {
    ScanMatcherOptions o;
    o.residual_correlation_length = length;
    ScanMatcher m(o, rescue_slam::Pose2D{2.0, 3.0, 0.0});
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    cov.diagonal() << 0.02 * 0.02, 0.02 * 0.02, 0.01 * 0.01;
    const auto walls = room();
    m.update(castScan(walls, 2.0, 3.0, 0.0), Eigen::Vector3d::Zero(), cov);
    return m.update(castScan(walls, 2.1, 3.0, 0.0), Eigen::Vector3d(0.15, 0.0, 0.0), cov);
  };
  const auto independent = run(0.0), grouped = run(1.0);
  ASSERT_EQ(independent.status, ScanMatchStatus::MATCHED);
  ASSERT_EQ(grouped.status, ScanMatchStatus::MATCHED);
  std::printf("independent x %.4f var %.3g, grouped x %.4f var %.3g\n", independent.pose.x,
              independent.increment_covariance(0, 0), grouped.pose.x, grouped.increment_covariance(0, 0));
  EXPECT_GT(grouped.increment_covariance(0, 0), 1.5 * independent.increment_covariance(0, 0));
  // Closer to the odometry's 2.15 than the independent fit is.
  EXPECT_GT(grouped.pose.x, independent.pose.x);
  EXPECT_LT(grouped.pose.x, 2.15);
}

TEST(ScanMatcher, AbsoluteHeadingBoundsTheDriftOfTheIncrements) {
  // No returns at all (every scan falls back to odometry) and odometry that turns 0.1 deg too far each step (half
  // its claimed 0.2 deg): the increments alone drift by 5 deg in 50 steps; with a true absolute heading of sigma
  // 0.5 deg at each scan the heading stays within 3 sigma of it (the steady lag of a gain 0.04 / 0.29: 0.6 deg), and
  // its variance is the heading's own (the source's, not less).
  const double bias = 0.1 * M_PI / 180.0, sigma = 0.5 * M_PI / 180.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 1e-4, 1e-4, (0.2 * M_PI / 180.0) * (0.2 * M_PI / 180.0);
  ScanMatcher aided, alone;
  const LaserScan2D empty = castScan({}, 0.0, 0.0, 0.0);
  double true_heading = 0.0;
  rescue_slam::ScanMatchResult r;
  int used = 0;
  for (int i = 0; i < 50; ++i) {
    true_heading += 0.01;
    const Eigen::Vector3d inc(0.1, 0.0, 0.01 + bias);
    rescue_slam::HeadingObservation h;
    h.heading = true_heading;
    h.variance = sigma * sigma;
    r = aided.update(empty, inc, cov, &h);
    used += r.heading_used;
    alone.update(empty, inc, cov);
  }
  EXPECT_NE(r.status, ScanMatchStatus::MATCHED);  // no returns: no keyframe, no match, odometry only
  EXPECT_GT(used, 40);
  EXPECT_NEAR(alone.pose().theta - true_heading, 50 * bias, 1e-9);
  EXPECT_LT(std::abs(aided.pose().theta - true_heading), 3.0 * sigma);
  EXPECT_NEAR(aided.covariance()(2, 2), sigma * sigma, 1e-12);
  // The position follows the corrected heading: over 5 m the drifting track ends about 0.2 m off the aided one.
  EXPECT_GT(std::hypot(alone.pose().x - aided.pose().x, alone.pose().y - aided.pose().y), 0.1);
}

TEST(ScanMatcher, AbsoluteHeadingFarOffOrLessCertainIsNotTaken) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov.diagonal() << 1e-4, 1e-4, 1e-4;  // 0.57 deg per step
  ScanMatcher m;
  const LaserScan2D empty = castScan({}, 0.0, 0.0, 0.0);
  m.update(empty, Eigen::Vector3d(0.1, 0.0, 0.0), cov);
  // 30 deg off with sigma 1 deg: beyond 5 sigma of (pose, heading), an undetected magnetic disturbance.
  rescue_slam::HeadingObservation far;
  far.heading = 30.0 * M_PI / 180.0;
  far.variance = std::pow(M_PI / 180.0, 2);
  auto r = m.update(empty, Eigen::Vector3d(0.1, 0.0, 0.0), cov, &far);
  EXPECT_TRUE(r.heading_rejected);
  EXPECT_FALSE(r.heading_used);
  EXPECT_NEAR(r.pose.theta, 0.0, 1e-12);
  // A heading less certain than the pose's own (variance 1e-2 against the pose's 2e-4): the pose is left alone.
  rescue_slam::HeadingObservation vague;
  vague.heading = 0.01;
  vague.variance = 1e-2;
  const double before = m.covariance()(2, 2);
  r = m.update(empty, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero(), &vague);
  EXPECT_FALSE(r.heading_used);
  EXPECT_FALSE(r.heading_rejected);
  EXPECT_NEAR(r.pose.theta, 0.0, 1e-12);
  EXPECT_NEAR(m.covariance()(2, 2), before, 1e-15);
  // Non-finite: ignored.
  rescue_slam::HeadingObservation nan;
  nan.heading = std::nan("");
  nan.variance = 1e-6;
  r = m.update(empty, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero(), &nan);
  EXPECT_FALSE(r.heading_used);
  EXPECT_TRUE(std::isfinite(r.pose.theta));
}
