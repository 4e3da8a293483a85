// The station's joint RFID graph: an analytic two-agent case, marginal covariances, bad input, and a square walked by
// two agents with biased odometry, where the joint solution must beat each agent's dead reckoning.
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "rescue_common/se2.h"
#include "rescue_slam/rfid_slam_graph.h"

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
  const std::vector<Eigen::Vector3d> tags = {{3, 0, 0}, {6, 0, 0}, {6, 3, 0}, {6, 6, 0},
                                             {3, 6, 0}, {0, 6, 0}, {0, 3, 0}, {0, 0.2, 0}};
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
      Eigen::Vector3d d = rescue_common::relativePose(prev, truth);
      const double len = d.head<2>().norm();
      Eigen::Matrix3d cov = Eigen::Vector3d(0.05 * 0.05 * len, 0.05 * 0.05 * len, 0.03 * 0.03).asDiagonal();
      Eigen::Vector3d meas = d;
      meas.z() += bias + 0.01 * n(rng);
      // A heading error at the start of the edge turns its displacement too.
      const double c = std::cos(bias), s = std::sin(bias);
      meas.head<2>() =
          Eigen::Vector2d(c * d.x() - s * d.y(), s * d.x() + c * d.y()) + 0.02 * Eigen::Vector2d(n(rng), n(rng));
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

TEST(RfidSlamGraph, IncrementalResolveMatchesFullSolve) {
  // Two agents walk a 4 x 4 m square of tags in opposite directions with opposite heading biases; the station
  // optimises after every edge. Incrementally (chains extended without a solve, warm starts for a few new edges)
  // and with a full solve every time, the graphs must end at the same estimate.
  const std::vector<Eigen::Vector2d> tags = {{2, 0}, {4, 0}, {4, 2}, {4, 4}, {2, 4}, {0, 4}, {0, 2}, {0, 0.2}};
  rescue_slam::RfidSlamGraphOptions full_options;
  full_options.incremental_max_new_edges = 0;
  RfidSlamGraph inc, full(full_options);
  for (RfidSlamGraph* g : {&inc, &full}) {
    g->addAgent("a", Eigen::Vector3d::Zero(), false);
    g->addAgent("b", Eigen::Vector3d::Zero(), false);
  }
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::map<std::string, Eigen::Vector3d> prev{{"a", Eigen::Vector3d::Zero()}, {"b", Eigen::Vector3d::Zero()}};
  const std::vector<int> oa = {0, 1, 2, 3, 4, 5, 6, 7}, ob = {6, 5, 4, 3, 2, 1, 0, 7};
  int chains_extended = 0, warm = 0;
  for (size_t k = 0; k < oa.size(); ++k) {
    for (const std::string agent : {"a", "b"}) {
      const int tag = agent == "a" ? oa[k] : ob[k];
      Eigen::Vector3d truth(tags[tag].x(), tags[tag].y(), 0.0);
      truth.z() = std::atan2(truth.y() - prev[agent].y(), truth.x() - prev[agent].x());
      Eigen::Vector3d d = rescue_common::relativePose(prev[agent], truth);
      d.z() += (agent == "a" ? 0.04 : -0.04) + 0.01 * n(rng);
      d.head<2>() += 0.03 * Eigen::Vector2d(n(rng), n(rng));
      const double len = d.head<2>().norm();
      const Eigen::Matrix3d cov = Eigen::Vector3d(0.0025 * len, 0.0025 * len, 0.03 * 0.03).asDiagonal();
      prev[agent] = truth;
      for (RfidSlamGraph* g : {&inc, &full}) ASSERT_GE(g->addEdge(agent, "T" + std::to_string(tag), 0.0, d, cov), 0);
      const auto ri = inc.optimize();
      const auto rf = full.optimize();
      chains_extended += ri.message == "incremental: chains extended";
      warm += ri.message.rfind("incremental (warm start)", 0) == 0;
      EXPECT_NEAR(ri.final_chi2, rf.final_chi2, 1e-6 + 1e-6 * rf.final_chi2) << "after tag " << k << " of " << agent;
    }
  }
  EXPECT_GT(chains_extended, 0) << "edges that only extend chains need no solve";
  EXPECT_GT(warm, 0) << "a few new edges with loops start from the last solution";
  for (const auto& kv : full.graph().vertices)
    EXPECT_LT((inc.pose(kv.first).head<2>() - kv.second.head<2>()).norm(), 1e-3) << "vertex " << kv.first;
}

TEST(RfidSlamGraph, RebuiltFromItsEdgesTheGraphIsTheSame) {
  // A station restarted from its mission store adds the stored edges in one go, applies the last alignments and
  // solves once; the live station solved after every edge and had an alignment in the middle. Same edges, same
  // starts: the same graph (every measurement) and the same chi2.
  const std::vector<Eigen::Vector2d> tags = {{2, 0}, {4, 0}, {4, 2}, {4, 4}, {2, 4}, {0, 4}, {0, 2}, {0, 0.2}};
  RfidSlamGraph live, rebuilt;
  for (RfidSlamGraph* g : {&live, &rebuilt}) {
    g->addAgent("a", Eigen::Vector3d::Zero(), false);
    g->addAgent("b", Eigen::Vector3d::Zero(), true);
  }
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::map<std::string, Eigen::Vector3d> prev{{"a", Eigen::Vector3d::Zero()}, {"b", Eigen::Vector3d::Zero()}};
  const std::vector<int> oa = {0, 1, 2, 3, 4, 5, 6, 7}, ob = {6, 5, 4, 3, 2, 1, 0, 7};
  struct Edge {
    std::string agent, uid;
    Eigen::Vector3d d;
    Eigen::Matrix3d cov;
  };
  std::vector<Edge> edges;
  const Eigen::Vector3d aligned(0.3, -0.2, 0.1);  // an operator's alignment of b, halfway through
  for (size_t k = 0; k < oa.size(); ++k) {
    for (const std::string agent : {"a", "b"}) {
      const int tag = agent == "a" ? oa[k] : ob[k];
      Eigen::Vector3d truth(tags[tag].x(), tags[tag].y(), 0.0);
      truth.z() = std::atan2(truth.y() - prev[agent].y(), truth.x() - prev[agent].x());
      Eigen::Vector3d d = rescue_common::relativePose(prev[agent], truth);
      d.z() += (agent == "a" ? 0.05 : -0.05) + 0.01 * n(rng);
      d.head<2>() += 0.03 * Eigen::Vector2d(n(rng), n(rng));
      const double len = d.head<2>().norm();
      const Eigen::Matrix3d cov = Eigen::Vector3d(0.0025 * len, 0.0025 * len, 0.03 * 0.03).asDiagonal();
      prev[agent] = truth;
      edges.push_back({agent, "T" + std::to_string(tag), d, cov});
      ASSERT_GE(live.addEdge(agent, edges.back().uid, 0.0, d, cov), 0);
      live.optimize();
    }
    if (k == 3) {
      ASSERT_TRUE(live.setStart("b", aligned));
      live.optimize();
    }
  }
  for (const Edge& e : edges) ASSERT_GE(rebuilt.addEdge(e.agent, e.uid, 0.0, e.d, e.cov), 0);
  ASSERT_TRUE(rebuilt.setStart("b", aligned));
  const auto rr = rebuilt.optimize();
  const auto rl = live.optimize();  // nothing new: the live graph's own chi2
  EXPECT_GT(live.loopEdges(), 6u);
  ASSERT_EQ(live.graph().edges.size(), rebuilt.graph().edges.size());
  for (size_t k = 0; k < live.graph().edges.size(); ++k) {
    const auto &a = live.graph().edges[k], &b = rebuilt.graph().edges[k];
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_LT((a.measurement - b.measurement).norm(), 1e-12) << "edge " << k;
    EXPECT_TRUE(a.information.isApprox(b.information)) << "edge " << k;
  }
  EXPECT_NEAR(rl.final_chi2, rr.final_chi2, 1e-6 + 1e-6 * rr.final_chi2);
  for (const auto& kv : rebuilt.graph().vertices)
    EXPECT_LT((live.pose(kv.first) - kv.second).norm(), 1e-3) << "vertex " << kv.first;
}

TEST(RfidSlamGraph, AManualAlignmentMovesAnAgentsMapRigidlyUnlessTagsHoldIt) {
  Eigen::Matrix3d cov = Eigen::Vector3d(0.01, 0.01, 1e-4).asDiagonal();
  // Alone: agent a reads T1 2 m ahead and T2 2 m further. Its start moved to (1, 1) turned 90 degrees left: the
  // reads follow rigidly, to (1, 3) and (1, 5).
  RfidSlamGraph g;
  g.addAgent("a", Eigen::Vector3d::Zero(), false);
  const int v1 = g.addEdge("a", "T1", 1.0, Eigen::Vector3d(2, 0, 0), cov);
  const int v2 = g.addEdge("a", "T2", 2.0, Eigen::Vector3d(2, 0, 0), cov);
  g.optimize();
  ASSERT_TRUE(g.setStart("a", Eigen::Vector3d(1.0, 1.0, M_PI / 2)));
  EXPECT_NEAR(g.start("a").y(), 1.0, 1e-12);
  const auto r = g.optimize();
  EXPECT_NE(r.message.find("incremental"), 0u) << "a manual alignment needs a full solve: " << r.message;
  EXPECT_NEAR(g.pose(v1).x(), 1.0, 1e-6);
  EXPECT_NEAR(g.pose(v1).y(), 3.0, 1e-6);
  EXPECT_NEAR(g.pose(v2).y(), 5.0, 1e-6);
  EXPECT_NEAR(g.deadReckonedPose(v2).y(), 5.0, 1e-9);  // dead reckoning from the new start as well
  EXPECT_FALSE(g.setStart("nobody", Eigen::Vector3d::Zero()));
  EXPECT_FALSE(g.setStart("a", Eigen::Vector3d(NAN, 0, 0)));
  EXPECT_TRUE(std::isnan(g.start("nobody").x()));
  // With a tag shared with agent b (fixed at the origin, who read T1 at (2, 0)), moving a's start by 1 m along y
  // leaves a's read of T1 between the two: the loop edge (std 0.4 m) pulls against a's own chain (std 0.1 m).
  RfidSlamGraph h;
  h.addAgent("a", Eigen::Vector3d::Zero(), false);
  h.addAgent("b", Eigen::Vector3d::Zero(), false);
  const int a1 = h.addEdge("a", "T1", 1.0, Eigen::Vector3d(2, 0, 0), cov);
  h.addEdge("b", "T1", 2.0, Eigen::Vector3d(2, 0, 0), cov);
  h.optimize();
  ASSERT_TRUE(h.setStart("a", Eigen::Vector3d(0.0, 1.0, 0.0)));
  h.optimize();
  // Along y: a's read at 1 - e, b's at e', with e / 0.01 = (1 - e - e') / 0.16 = e' / 0.01: e = e' = 1 / 18.
  EXPECT_NEAR(h.pose(a1).y(), 1.0 - 1.0 / 18.0, 1e-3);
}

TEST(RfidSlamGraph, SettledGraphDoesNotDependOnTheArrivalOrder) {
  // Live, agent b's edges arrive interleaved with a's, a solve after each (chain extensions, warm starts); through a
  // link that held b back, a's come first and b's in one burst after the outage. Once the edges stop, each graph gets
  // one full solve: the same edges give the same graph, vertex for vertex.
  const std::vector<Eigen::Vector2d> tags = {{2, 0}, {4, 0}, {4, 2}, {4, 4}, {2, 4}, {0, 4}, {0, 2}, {0, 0.2}};
  struct Edge {
    std::string agent, uid;
    double t;
    Eigen::Vector3d d;
    Eigen::Matrix3d cov;
  };
  std::vector<Edge> a_edges, b_edges;
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 1.0);
  std::map<std::string, Eigen::Vector3d> prev{{"a", Eigen::Vector3d::Zero()}, {"b", Eigen::Vector3d::Zero()}};
  const std::vector<int> oa = {0, 1, 2, 3, 4, 5, 6, 7, 0, 1}, ob = {6, 5, 4, 3, 2, 1, 0, 7, 6, 5};
  for (size_t k = 0; k < oa.size(); ++k) {
    for (const std::string agent : {"a", "b"}) {
      const int tag = agent == "a" ? oa[k] : ob[k];
      Eigen::Vector3d truth(tags[tag].x(), tags[tag].y(), 0.0);
      truth.z() = std::atan2(truth.y() - prev[agent].y(), truth.x() - prev[agent].x());
      Eigen::Vector3d d = rescue_common::relativePose(prev[agent], truth);
      d.z() += (agent == "a" ? 0.15 : -0.12) + 0.05 * n(rng);  // strong heading drift: a non-convex problem
      d.head<2>() += 0.08 * Eigen::Vector2d(n(rng), n(rng));
      const double len = d.head<2>().norm();
      const Eigen::Matrix3d cov = Eigen::Vector3d(0.0025 * len, 0.0025 * len, 0.03 * 0.03).asDiagonal();
      prev[agent] = truth;
      (agent == "a" ? a_edges : b_edges).push_back({agent, "T" + std::to_string(tag), double(k), d, cov});
    }
  }
  RfidSlamGraph live, delayed;
  for (RfidSlamGraph* g : {&live, &delayed}) {
    g->addAgent("a", Eigen::Vector3d::Zero(), false);
    g->addAgent("b", Eigen::Vector3d(0.1, -0.1, 0.05), true);
  }
  for (size_t k = 0; k < a_edges.size(); ++k)
    for (const Edge* e : {&a_edges[k], &b_edges[k]}) {
      ASSERT_GE(live.addEdge(e->agent, e->uid, e->t, e->d, e->cov), 0);
      live.optimize();
    }
  for (const Edge& e : a_edges) {
    ASSERT_GE(delayed.addEdge(e.agent, e.uid, e.t, e.d, e.cov), 0);
    delayed.optimize();
  }
  for (const Edge& e : b_edges) ASSERT_GE(delayed.addEdge(e.agent, e.uid, e.t, e.d, e.cov), 0);
  delayed.optimize();
  for (RfidSlamGraph* g : {&live, &delayed}) {
    g->requireFullSolve();
    if (g == &live) EXPECT_FALSE(g->fullySolved()) << "the live graph's last solve was incremental";
    const auto r = g->optimize();
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_TRUE(g->fullySolved());
  }
  std::map<std::tuple<std::string, std::string, double>, Eigen::Vector3d> by_key;
  for (const auto& v : live.vertices()) by_key[std::make_tuple(v.agent, v.uid, v.t)] = live.pose(v.id);
  ASSERT_EQ(live.vertices().size(), delayed.vertices().size());
  for (const auto& v : delayed.vertices()) {
    const auto it = by_key.find(std::make_tuple(v.agent, v.uid, v.t));
    ASSERT_NE(it, by_key.end()) << v.agent << " " << v.uid;
    EXPECT_LT((it->second.head<2>() - delayed.pose(v.id).head<2>()).norm(), 1e-6) << v.agent << " " << v.uid;
    EXPECT_LT(std::abs(rescue_common::wrapAngle(it->second.z() - delayed.pose(v.id).z())), 1e-6);
  }
}
