// The station's joint RFID graph: an analytic two-agent case, marginal covariances, bad input, and a square walked by
// two agents with biased odometry, where the joint solution must beat each agent's dead reckoning.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "rescue_slam/rfid_slam_graph.h"
#include "rescue_slam/scan_matcher.h"

using rescue_slam::RfidSlamGraph;

TEST(RfidSlamGraph, TwoAgentsMeetAtATagAnalytic) {
  // Both start at the origin (fixed). A measures the tag 2.2 m ahead, B 1.8 m, each with variance 0.01 m^2 along x;
  // the loop edge ties the two observations with std 2 d_M = 0.4 m. Closed form along x: each moves by
  // delta = 0.4 / 18 towards the other (see the derivation in the commit: -delta/0.01 + (0.4 - 2 delta)/0.16 = 0).
  RfidSlamGraph g;
  g.addAgent("a", Eigen::Vector3d::Zero(), false);
  g.addAgent("b", Eigen::Vector3d::Zero(), false);
  Eigen::Matrix3d cov = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
  const int va = g.addEdge("a", "T1", 1.0, Eigen::Vector3d(2.2, 0, 0), cov);
  const int vb = g.addEdge("b", "T1", 2.0, Eigen::Vector3d(1.8, 0, 0), cov);
  ASSERT_GE(va, 0);
  ASSERT_GE(vb, 0);
  EXPECT_EQ(g.loopEdges(), 1u);
  const auto r = g.optimize();
  EXPECT_TRUE(r.converged) << r.message;
  const double delta = 0.4 / 18.0;
  EXPECT_NEAR(g.pose(va).x(), 2.2 - delta, 1e-4);
  EXPECT_NEAR(g.pose(vb).x(), 1.8 + delta, 1e-4);
  EXPECT_NEAR(g.deadReckonedPose(va).x(), 2.2, 1e-12);
}

TEST(RfidSlamGraph, MarginalOfOneEdgeIsItsCovariance) {
  RfidSlamGraph g;
  g.addAgent("a", Eigen::Vector3d(1.0, 2.0, 0.0), true);
  Eigen::Matrix3d cov;
  cov << 0.04, 0.01, 0.0, 0.01, 0.09, 0.002, 0.0, 0.002, 0.01;
  const int v = g.addEdge("a", "T1", 1.0, Eigen::Vector3d(3.0, 0.0, 0.0), cov);
  g.optimize();
  const auto m = g.marginalCovariances();
  // The start has heading 0, so the edge frame is the map frame: the marginal is the edge covariance (plus the
  // tiny regularisation).
  EXPECT_TRUE(m.at(v).isApprox(cov, 1e-3)) << m.at(v);
  EXPECT_TRUE(m.at(0).isZero());
}

TEST(RfidSlamGraph, RejectsUnknownAgentsAndNonFiniteEdges) {
  RfidSlamGraph g;
  g.addAgent("a", Eigen::Vector3d::Zero(), false);
  EXPECT_EQ(g.addEdge("nobody", "T1", 0.0, Eigen::Vector3d(1, 0, 0), Eigen::Matrix3d::Identity()), -1);
  EXPECT_EQ(g.addEdge("a", "T1", 0.0, Eigen::Vector3d(NAN, 0, 0), Eigen::Matrix3d::Identity()), -1);
  EXPECT_EQ(g.vertices().size(), 1u);
}

TEST(RfidSlamGraph, JointCorrectionBeatsEachAgentAlone) {
  // Eight tags on a 6 x 6 m square. Agent a walks it counter-clockwise, agent b clockwise, both from the corner at
  // the origin, each with a heading bias of 2 degrees per edge plus noise: alone each drifts, together (loop edges
  // at every shared tag, and at the start corner) they correct each other.
  const std::vector<Eigen::Vector3d> tags = {{3, 0, 0}, {6, 0, 0}, {6, 3, 0}, {6, 6, 0}, {3, 6, 0}, {0, 6, 0}, {0, 3, 0}, {0, 0.2, 0}};
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  RfidSlamGraph g;
  g.addAgent("a", Eigen::Vector3d::Zero(), false);
  g.addAgent("b", Eigen::Vector3d::Zero(), false);
  auto walk = [&](const std::string& agent, const std::vector<int>& order, double bias) {
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    std::vector<std::pair<int, int>> ids;
    for (int k : order) {
      Eigen::Vector3d truth = tags[k];
      // The agent's heading at the tag: towards the next corner, as if walking the square.
      truth.z() = std::atan2(truth.y() - prev.y(), truth.x() - prev.x());
      Eigen::Vector3d d = rescue_slam::relativePose(prev, truth);
      const double len = d.head<2>().norm();
      Eigen::Matrix3d cov = Eigen::Vector3d(0.05 * 0.05 * len, 0.05 * 0.05 * len, 0.03 * 0.03).asDiagonal();
      Eigen::Vector3d meas = d;
      meas.z() += bias + 0.01 * n(rng);
      // A heading error at the start of the edge turns its displacement too.
      const double c = std::cos(bias), s = std::sin(bias);
      meas.head<2>() = Eigen::Vector2d(c * d.x() - s * d.y(), s * d.x() + c * d.y()) + 0.02 * Eigen::Vector2d(n(rng), n(rng));
      ids.emplace_back(g.addEdge(agent, "T" + std::to_string(k), 0.0, meas, cov), k);
      prev = truth;
    }
    return ids;
  };
  const auto ia = walk("a", {0, 1, 2, 3, 4, 5, 6, 7}, 0.035);
  const auto ib = walk("b", {6, 5, 4, 3, 2, 1, 0, 7}, -0.035);
  auto error = [&](const std::vector<std::pair<int, int>>& ids, bool optimised) {
    double sum = 0.0;
    for (const auto& p : ids) {
      const Eigen::Vector3d x = optimised ? g.pose(p.first) : g.deadReckonedPose(p.first);
      sum += (x.head<2>() - tags[p.second].head<2>()).squaredNorm();
    }
    return std::sqrt(sum / ids.size());
  };
  const double before_a = error(ia, false), before_b = error(ib, false);
  g.optimize();
  const double after_a = error(ia, true), after_b = error(ib, true);
  EXPECT_GT(g.loopEdges(), 6u);
  EXPECT_LT(after_a, 0.5 * before_a) << before_a << " -> " << after_a;
  EXPECT_LT(after_b, 0.5 * before_b) << before_b << " -> " << after_b;
}
