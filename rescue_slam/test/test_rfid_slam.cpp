// RFID edge estimation and trajectory interpolation (eq 4.45) on hand-checked cases.
#include <cmath>

#include <gtest/gtest.h>

#include "rescue_slam/rfid_slam.h"

using namespace rescue_slam;

TEST(RfidEdgeEstimator, EdgesBetweenConsecutiveTagsInTheFirstTagsFrame) {
  RfidEdgeEstimator e;
  const Eigen::Matrix2d cov = Eigen::Vector2d(1e-4, 1e-6).asDiagonal();
  EXPECT_FALSE(e.detection("A", 0.0));                      // the first tag opens the first edge
  for (int i = 0; i < 10; ++i) e.increment(0.1, 0.0, cov);  // 1 m straight
  e.increment(0.0, M_PI / 2, cov);                          // turn left
  for (int i = 0; i < 5; ++i) e.increment(0.1, 0.0, cov);   // 0.5 m
  const auto edge = e.detection("B", 3.0);
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->from_uid, "A");
  EXPECT_EQ(edge->to_uid, "B");
  EXPECT_NEAR(edge->displacement.x(), 1.0, 1e-12);
  EXPECT_NEAR(edge->displacement.y(), 0.5, 1e-12);
  EXPECT_NEAR(edge->displacement.z(), M_PI / 2, 1e-12);
  EXPECT_GT(edge->covariance(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(edge->t_from, 0.0);
  EXPECT_DOUBLE_EQ(edge->t_to, 3.0);
  // The filter restarted at B.
  e.increment(0.2, 0.0, cov);
  const auto next = e.detection("C", 4.0);
  ASSERT_TRUE(next);
  EXPECT_NEAR(next->displacement.x(), 0.2, 1e-12);
  EXPECT_NEAR(next->covariance(0, 0), 1e-4, 1e-15);  // one increment's variance only
}

TEST(RfidEdgeEstimator, NoSelfEdgeWhileStandingOnATagButALoopBackCounts) {
  RfidEdgeEstimator e;
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-6;
  e.detection("A", 0.0);
  e.increment(0.1, 0.0, cov);
  EXPECT_FALSE(e.detection("A", 0.5));                                      // 10 cm < rearm distance: still on the tag
  for (int i = 0; i < 20; ++i) e.increment(0.1, i == 9 ? M_PI : 0.0, cov);  // 1 m out, turn back, 1 m in
  const auto loop = e.detection("A", 10.0);
  ASSERT_TRUE(loop);
  EXPECT_EQ(loop->from_uid, "A");
  EXPECT_EQ(loop->to_uid, "A");
  EXPECT_NEAR(loop->displacement.head<2>().norm(), 0.1, 1e-9);  // back where it started (plus the 10 cm)
}

TEST(TimeAlignedEdgeEstimator, AReadEndsItsEdgeAtItsTimeWithinAnIncrement) {
  TimeAlignedEdgeEstimator e;
  const Eigen::Matrix2d cov = Eigen::Vector2d(4e-4, 1e-6).asDiagonal();
  e.start("A", 0.0);
  EXPECT_TRUE(e.increment(0.0, 0.0, 0.0, Eigen::Matrix2d::Zero()).empty());  // the stream starts at t = 0
  EXPECT_TRUE(e.increment(1.0, 1.0, 0.0, cov).empty());                      // 1 m in [0, 1] s
  // A read at 1.25 s arrives before the increment that covers it (keyframes lag the reads).
  EXPECT_TRUE(e.detection("B", 1.25).empty());
  EXPECT_EQ(e.waiting(), 1u);
  const auto edges = e.increment(2.0, 1.0, 0.0, cov);  // 1 m in [1, 2] s: B was read a quarter of the way
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_EQ(edges[0].to_uid, "B");
  EXPECT_NEAR(edges[0].displacement.x(), 1.25, 1e-12);
  EXPECT_DOUBLE_EQ(edges[0].t_to, 1.25);
  // Variance in proportion: one and a quarter increments' worth.
  EXPECT_NEAR(edges[0].covariance(0, 0), 1.25 * 4e-4, 1e-12);
  // The rest of that increment belongs to the next edge.
  const auto next = e.detection("C", 2.0);  // at the end of the last increment: taken at once
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NEAR(next[0].displacement.x(), 0.75, 1e-12);
  EXPECT_EQ(e.lateReads(), 1u);
}

TEST(TimeAlignedEdgeEstimator, TwoReadsInOneIncrementAndATurnSplitInProportion) {
  TimeAlignedEdgeEstimator e;
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-6;
  e.start("A", 0.0);
  e.increment(0.0, 0.0, 0.0, cov);
  e.detection("C", 0.8);  // out of order on arrival: kept by time
  e.detection("B", 0.4);
  const auto edges = e.increment(1.0, 0.0, M_PI / 2, cov);  // a turn on the spot over [0, 1] s
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0].to_uid, "B");
  EXPECT_NEAR(edges[0].displacement.z(), 0.4 * M_PI / 2, 1e-12);
  EXPECT_EQ(edges[1].to_uid, "C");
  EXPECT_NEAR(edges[1].displacement.z(), 0.4 * M_PI / 2, 1e-12);
}

TEST(TimeAlignedEdgeEstimator, AbsoluteHeadingsAreInterpolated) {
  TimeAlignedEdgeEstimator e;
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-6;
  e.start("A", 0.0);
  e.increment(0.0, 0.0, 0.2, cov, true);  // standing, heading 0.2 rad
  e.detection("B", 0.5);
  const auto edges = e.increment(1.0, 0.0, 0.6, cov, true);  // turned to 0.6 rad over [0, 1] s
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_NEAR(edges[0].displacement.z(), 0.2, 1e-9);  // half of the 0.4 rad turn, relative to the heading at A
}

TEST(TimeAlignedEdgeEstimator, AReadOfAStandingAgentGoesOutAfterTheWait) {
  RfidEdgeEstimatorOptions o;
  o.max_read_wait = 1.0;
  TimeAlignedEdgeEstimator e(o);
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-6;
  e.start("A", 0.0);
  e.increment(0.0, 0.0, 0.0, cov);
  e.increment(1.0, 0.6, 0.0, cov);
  e.detection("B", 1.5);
  EXPECT_TRUE(e.flush(2.0).empty()) << "half a second: still waiting";
  const auto edges = e.flush(2.6);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_NEAR(edges[0].displacement.x(), 0.6, 1e-12);
  EXPECT_EQ(e.waiting(), 0u);
}

TEST(InterpolateTrajectory, ShiftsByTheNearerAnchorsOffset) {
  // A straight trajectory along x from 0 to 10 m; the tags at 0 and 10 m were corrected by (0, 0) and (0, -1).
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k <= 10; ++k) x.emplace_back(k, 0.0, 0.0);
  std::vector<TrajectoryAnchor> anchors = {{0, Eigen::Vector3d(0, 0, 0)}, {10, Eigen::Vector3d(10, -1, 0)}};
  const auto y = interpolateTrajectory(x, anchors, InterpolationWeight::ARC_LENGTH);
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(y[k].y(), -0.1 * k, 1e-12) << k;  // linear blend of the offsets
  EXPECT_NEAR(y[10].x(), 10.0, 1e-12);
  // Euclidean weights (thesis): the same on a straight line where |r - x| equals the arc length.
  const auto ye = interpolateTrajectory(x, {{0, Eigen::Vector3d(0, 0, 0)}, {10, Eigen::Vector3d(10, 0, 0)}});
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(ye[k].y(), 0.0, 1e-12);
}

TEST(InterpolateTrajectory, BeforeTheFirstAndAfterTheLastTheNearestOffset) {
  std::vector<Eigen::Vector3d> x;
  for (int k = 0; k <= 10; ++k) x.emplace_back(k, 0.0, 0.1);
  const auto y = interpolateTrajectory(x, {{3, Eigen::Vector3d(3, 0.5, 0.0)}, {6, Eigen::Vector3d(6, 0.5, 0.0)}});
  for (int k : {0, 1, 2, 7, 8, 9, 10}) {
    EXPECT_NEAR(y[k].y(), 0.5, 1e-12) << k;
    EXPECT_NEAR(y[k].z(), 0.0, 1e-12) << k;  // heading offset 0.1 removed
  }
  EXPECT_NEAR(y[3].y(), 0.5, 1e-12);  // at the anchors the corrected poses themselves
  EXPECT_NEAR(y[6].y(), 0.5, 1e-12);
}
