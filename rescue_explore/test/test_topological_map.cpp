// The topological map: information-weighted merging of edge measurements ([A27]), exchange between robots,
// positions and shortest paths.
#include <gtest/gtest.h>

#include <cmath>

#include "rescue_explore/topological_map.h"

using namespace rescue_explore;

namespace {
EdgeMeasurement edge(const std::string& a, const std::string& b, double dx, double dy, double var) {
  EdgeMeasurement m;
  m.from = a;
  m.to = b;
  m.displacement = {dx, dy};
  m.covariance = var * Eigen::Matrix2d::Identity();
  return m;
}
}  // namespace

TEST(TopologicalMap, InformationWeightedMeanByHand) {
  TopologicalMap map;
  map.addVertex("start/zerg1", VertexKind::START);
  EXPECT_TRUE(map.addMeasurement("zerg1/0", edge("start/zerg1", "A", 1.0, 0.0, 0.01)));
  // The same edge measured the other way round by another robot, less precisely: d = -(1.2, 0), variance 0.04.
  EXPECT_TRUE(map.addMeasurement("zerg2/0", edge("A", "start/zerg1", -1.2, 0.0, 0.04)));
  const auto edges = map.edges();
  ASSERT_EQ(edges.size(), 1u);
  const auto& e = edges[0];
  EXPECT_EQ(e.measurements, 2);
  // Weights 100 and 25: (100 * 1.0 + 25 * 1.2) / 125 = 1.04, variance 1 / 125, oriented from "A" < "start/zerg1".
  EXPECT_EQ(e.from, "A");
  EXPECT_NEAR(e.displacement.x(), -1.04, 1e-12);
  EXPECT_NEAR(e.covariance(0, 0), 0.008, 1e-12);
  EXPECT_NEAR(map.graph().edgeLength(map.graph().index("A"), map.graph().index("start/zerg1")), 1.04, 1e-12);
  EXPECT_EQ(map.vertices().at("start/zerg1"), VertexKind::START);
  EXPECT_EQ(map.vertices().at("A"), VertexKind::TAG);
}

TEST(TopologicalMap, ExchangeCountsEachMeasurementOnce) {
  TopologicalMap a, b;
  a.addMeasurement("zerg1/0", edge("S1", "A", 1.0, 0.0, 0.01));
  a.addMeasurement("zerg1/1", edge("A", "B", 0.0, 1.0, 0.01));
  b.addMeasurement("zerg2/0", edge("S2", "B", -1.0, 0.0, 0.01));
  b.addVertex("victim/1", VertexKind::VICTIM);
  b.addMeasurement("zerg2/1", edge("B", "victim/1", 0.0, 0.5, 0.02));
  EXPECT_EQ(a.merge(b), 2);
  EXPECT_EQ(a.merge(b), 0);  // again: nothing new
  EXPECT_EQ(b.merge(a), 2);
  EXPECT_EQ(a.edges().size(), 4u);
  EXPECT_EQ(b.edges().size(), 4u);
  EXPECT_EQ(a.vertices().at("victim/1"), VertexKind::VICTIM);
  const auto pos = a.positions("S1", {5.0, 5.0});
  EXPECT_NEAR(pos.at("B").x(), 6.0, 1e-12);
  EXPECT_NEAR(pos.at("B").y(), 6.0, 1e-12);
  EXPECT_NEAR(pos.at("S2").x(), 7.0, 1e-12);
  EXPECT_NEAR(pos.at("victim/1").y(), 6.5, 1e-12);
  EXPECT_EQ(a.shortestPath("S1", "victim/1"), (std::vector<std::string>{"S1", "A", "B", "victim/1"}));
  a.removeVertex("B");
  EXPECT_TRUE(a.shortestPath("S1", "victim/1").empty());
  EXPECT_EQ(a.edges().size(), 1u);
}

TEST(TopologicalMap, BadMeasurementsAreRefused) {
  TopologicalMap map;
  EXPECT_THROW(map.addMeasurement("k", edge("A", "A", 1, 0, 0.01)), std::invalid_argument);
  EXPECT_THROW(map.addMeasurement("k", edge("A", "B", std::nan(""), 0, 0.01)), std::invalid_argument);
  EXPECT_THROW(map.addMeasurement("k", edge("A", "B", 1, 0, -0.01)), std::invalid_argument);
  auto skew = edge("A", "B", 1, 0, 0.01);
  skew.covariance(0, 1) = 0.005;
  EXPECT_THROW(map.addMeasurement("k", skew), std::invalid_argument);
  EXPECT_TRUE(map.measurements().empty());
  EXPECT_TRUE(map.addMeasurement("k", edge("A", "B", 1, 0, 0.01)));
  EXPECT_FALSE(map.addMeasurement("k", edge("A", "B", 2, 0, 0.01)));  // a key already held
  EXPECT_NEAR(map.edges()[0].displacement.x(), 1.0, 1e-12);
}

TEST(RobotTopoMap, OwnReadsAndATeammatesMapInTheRobotsOdomFrame) {
  // zerg1's odom x axis points north-east (45 deg); zerg2's is north-aligned.
  RobotTopoMapOptions o1;
  o1.odom_heading = M_PI / 4;
  RobotTopoMap z1("zerg1", o1), z2("zerg2", RobotTopoMapOptions{});
  z1.setStart({0.0, 0.0});
  EXPECT_TRUE(z1.read("A", {1.0, 0.0}));
  EXPECT_FALSE(z1.read("A", {1.1, 0.0}));  // still at A: no edge
  EXPECT_TRUE(z1.read("B", {2.0, 0.0}));
  EXPECT_EQ(z1.at(), "B");
  ASSERT_EQ(z1.map().edges().size(), 2u);  // start-A, A-B
  // A-B measured 1 m along zerg1's x axis = (cos 45, sin 45) in north axes; variance 0.05^2 + 0.05^2 * 1.
  for (const auto& e : z1.map().edges())
    if (e.from == "A" && e.to == "B") {
      EXPECT_NEAR(e.displacement.x(), std::sqrt(0.5), 1e-12);
      EXPECT_NEAR(e.displacement.y(), std::sqrt(0.5), 1e-12);
      EXPECT_NEAR(e.covariance(0, 0), 0.005, 1e-12);
    }
  // zerg2 came from B and went 1 m north (its +y) to C.
  z2.read("B", {5.0, 5.0});
  z2.read("C", {5.0, 6.0});
  EXPECT_EQ(z1.merge(z2.map()), 1);
  const auto p = z1.positions();
  EXPECT_NEAR(p.at("B").x(), 2.0, 1e-12);  // own tags where zerg1 read them
  EXPECT_NEAR(p.at("start/zerg1").norm(), 0.0, 1e-12);
  // C: 1 m north of B; north (0, 1) in zerg1's odom axes (rotated by -45 deg) is (sin 45, cos 45).
  EXPECT_NEAR(p.at("C").x(), 2.0 + std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(p.at("C").y(), std::sqrt(0.5), 1e-9);
  // [A25]: zerg2 is 0.5 m north of its last tag C; zerg1 places it through its own position of C.
  const Eigen::Vector2d d2 = z2.displacementSinceRead({5.0, 6.5});
  EXPECT_NEAR(d2.y(), 0.5, 1e-12);
  const auto placed = z1.placeTeammate(z2.at(), d2);
  ASSERT_TRUE(placed.has_value());
  EXPECT_NEAR(placed->x(), 2.0 + 1.5 * std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(placed->y(), 1.5 * std::sqrt(0.5), 1e-9);
  EXPECT_FALSE(z1.placeTeammate("unknown", d2).has_value());
  EXPECT_FALSE(z1.read("", {0.0, 0.0}));
  EXPECT_FALSE(z1.read("D", {NAN, 0.0}));
  EXPECT_THROW(RobotTopoMap("", RobotTopoMapOptions{}), std::invalid_argument);
}

TEST(RobotTopoMap, TeamStartsJoinTheMapsBeforeAnySharedTag) {
  // zerg1 starts at (0, 0) facing north (odom x = north-aligned y), zerg2 5 m east of it; they share no tag.
  RobotTopoMapOptions o1;
  o1.odom_heading = M_PI / 2;
  RobotTopoMap z1("zerg1", o1), z2("zerg2", RobotTopoMapOptions{});
  z1.setStart({0.0, 0.0});
  z2.setStart({0.0, 0.0});
  z1.addTeammateStart("zerg2", {5.0, 0.0});
  z2.addTeammateStart("zerg1", {-5.0, 0.0});
  z2.read("B", {1.0, 0.0});          // zerg2's first tag, 1 m east of its start
  EXPECT_EQ(z1.merge(z2.map()), 1);  // its start-B edge; the start-start edge has one key for both robots
  // Every key is "<source>/<serial>" (the RfidGraph message carries them as agent and counter).
  for (const auto& [key, m] : z1.map().measurements()) {
    const auto slash = key.rfind('/');
    ASSERT_NE(slash, std::string::npos) << key;
    EXPECT_EQ(key.substr(slash + 1).find_first_not_of("0123456789"), std::string::npos) << key;
  }
  const auto p = z1.positions();
  // B is 6 m east of zerg1's start: in zerg1's odom frame (x north, y west) that is (0, -6).
  EXPECT_NEAR(p.at("B").x(), 0.0, 1e-9);
  EXPECT_NEAR(p.at("B").y(), -6.0, 1e-9);
  const auto placed = z1.placeTeammate("B", {0.0, 1.0});  // zerg2 1 m north of B
  ASSERT_TRUE(placed.has_value());
  EXPECT_NEAR(placed->x(), 1.0, 1e-9);
  EXPECT_NEAR(placed->y(), -6.0, 1e-9);
}
