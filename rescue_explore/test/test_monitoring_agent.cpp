// The monitoring agent (SPEC.md §5.6): who is sent out, tag by tag, and what ACCOMPLISHED, FAILURE, silence and a
// stuck step do. Graphs are chains and ladders of tags whose expected plans are worked out by hand.
#include <gtest/gtest.h>

#include "rescue_explore/monitoring_agent.h"

using namespace rescue_explore;

namespace {
std::string tag(int k) { return "T" + std::to_string(k); }

// A robot drives along the chain T0 - T1 - ... - T(n-1): each report adds one edge.
void driveChain(MonitoringAgent& ma, const std::string& robot, int from, int to, double t) {
  const int step = from <= to ? 1 : -1;
  for (int k = from; k != to + step; k += step) ma.robotAt(robot, tag(k), t);
}

MonitoringOptions fastOptions() {
  MonitoringOptions o;
  o.planner.max_evaluations = 200;  // repeatable GA
  o.planner.time_limit_s = 5.0;
  return o;
}
}  // namespace

TEST(MonitoringAgent, SendsAFarRobotTagByTagAndTerminates) {
  MonitoringAgent ma(fastOptions());
  driveChain(ma, "r1", 9, 0, 0.0);  // r1 explored the chain from T9 back to T0
  ma.robotAt("r2", tag(8), 0.0);    // r2 at T8, next to the frontier
  ma.setFrontier(tag(9), true);
  EXPECT_EQ(ma.hopsToFrontier("r1"), 9);
  EXPECT_EQ(ma.hopsToFrontier("r2"), 1);
  auto orders = ma.update(0.0);
  // Only r1 is beyond 5 hops: it is sent to T1 first.
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_EQ(orders[0].robot, "r1");
  EXPECT_EQ(orders[0].type, MonitorOrder::GOTO_RFID);
  EXPECT_EQ(orders[0].uid, tag(1));
  EXPECT_TRUE(ma.onGlobalTask("r1"));
  EXPECT_FALSE(ma.onGlobalTask("r2"));
  EXPECT_EQ(ma.activePlans().at("r1").size(), 10u);  // T0 .. T9
  EXPECT_EQ(ma.stats().plans, 1);
  // A report of another tag than the one sent changes nothing.
  EXPECT_TRUE(ma.taskStatus("r1", tag(5), true, 1.0).empty());
  for (int k = 1; k <= 8; ++k) {
    orders = ma.taskStatus("r1", tag(k), true, k);
    ASSERT_EQ(orders.size(), 1u);
    EXPECT_EQ(orders[0].type, MonitorOrder::GOTO_RFID);
    EXPECT_EQ(orders[0].uid, tag(k + 1));
  }
  orders = ma.taskStatus("r1", tag(9), true, 9.0);
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_EQ(orders[0].type, MonitorOrder::GLOBAL_PLAN_TERMINATION);
  EXPECT_FALSE(ma.onGlobalTask("r1"));
  EXPECT_EQ(ma.stats().accomplished, 9);
  EXPECT_EQ(ma.stats().terminations, 1);
}

TEST(MonitoringAgent, EvaluatesOncePerPeriod) {
  MonitoringOptions o = fastOptions();
  o.period = 30.0;
  MonitoringAgent ma(o);
  driveChain(ma, "r1", 0, 3, 0.0);
  ma.setFrontier(tag(3), true);
  EXPECT_TRUE(ma.update(0.0).empty());  // r1 is at the frontier
  EXPECT_EQ(ma.stats().evaluations, 1);
  driveChain(ma, "r1", 3, 9, 1.0);  // it moves on into explored ground (T3 is still the only frontier)
  EXPECT_TRUE(ma.update(10.0).empty());
  EXPECT_EQ(ma.stats().evaluations, 1);  // too early for the next one
  const auto orders = ma.update(30.0);
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_EQ(orders[0].uid, tag(8));
}

TEST(MonitoringAgent, TwoRobotsGetDistinctGoals) {
  MonitoringAgent ma(fastOptions());
  // A chain T0..T14 with frontiers at both ends; r1 and r2 in the middle, far from both.
  driveChain(ma, "r1", 0, 14, 0.0);
  driveChain(ma, "r1", 14, 7, 0.0);
  ma.robotAt("r2", tag(8), 0.0);
  ma.setFrontier(tag(0), true);
  ma.setFrontier(tag(14), true);
  const auto orders = ma.update(0.0);
  ASSERT_EQ(orders.size(), 2u);
  const auto plans = ma.activePlans();
  ASSERT_EQ(plans.size(), 2u);
  // The cheapest conflict-free plan: r1 (T7) goes to T0 and r2 (T8) to T14, 7 and 6 hops, not across each other.
  EXPECT_EQ(plans.at("r1").back(), tag(0));
  EXPECT_EQ(plans.at("r2").back(), tag(14));
  EXPECT_EQ(ma.stats().conflicts, 0);
  EXPECT_NEAR(ma.stats().last_cost, 7.0, 1e-9);
}

TEST(MonitoringAgent, FailureRemovesTheTagAndReplansAroundIt) {
  MonitoringAgent ma(fastOptions());
  // A ladder: T0 - T1 - T2 - T3 - T4 - T5 - T6 (frontier at T6) and a detour T1 - T20 - T21 - T22 - T3, longer.
  driveChain(ma, "r1", 6, 0, 0.0);
  for (const auto& uid : {"T1", "T20", "T21", "T22", "T3", "T2", "T1", "T0"}) ma.robotAt("r1", uid, 0.0);
  ma.setFrontier(tag(6), true);
  auto orders = ma.update(0.0);
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_EQ(orders[0].uid, tag(1));
  ASSERT_EQ(ma.taskStatus("r1", tag(1), true, 1.0).at(0).uid, tag(2));
  // T2 cannot be reached: it leaves the graph and r1 is sent along the detour from T1.
  orders = ma.taskStatus("r1", tag(2), false, 2.0);
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_EQ(orders[0].type, MonitorOrder::GOTO_RFID);
  EXPECT_EQ(orders[0].uid, "T20");
  EXPECT_EQ(ma.stats().failures, 1);
  EXPECT_EQ(ma.graph().neighbours(ma.graph().index(tag(2))).size(), 0u);
  // A later report of the removed tag does not bring it back.
  ma.robotAt("r2", tag(2), 3.0);
  ma.robotAt("r2", tag(1), 3.0);
  EXPECT_EQ(ma.graph().neighbours(ma.graph().index(tag(2))).size(), 0u);
}

TEST(MonitoringAgent, FailureWithoutAlternativeSendsTheRobotBackToLocalExploration) {
  MonitoringAgent ma(fastOptions());
  driveChain(ma, "r1", 7, 0, 0.0);
  ma.setFrontier(tag(7), true);
  ASSERT_EQ(ma.update(0.0).size(), 1u);
  const auto orders = ma.taskStatus("r1", tag(1), false, 1.0);
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_EQ(orders[0].type, MonitorOrder::GLOBAL_PLAN_TERMINATION);
  EXPECT_FALSE(ma.onGlobalTask("r1"));
}

TEST(MonitoringAgent, SilentRobotIsDroppedAndAStuckStepEnds) {
  MonitoringOptions o = fastOptions();
  o.lost_timeout = 60.0;
  o.step_timeout = 40.0;
  MonitoringAgent ma(o);
  driveChain(ma, "r1", 8, 0, 0.0);
  driveChain(ma, "r2", 8, 1, 0.0);
  ma.setFrontier(tag(7), true);
  ma.setFrontier(tag(8), true);
  ASSERT_EQ(ma.update(0.0).size(), 2u);  // both are beyond 5 hops (7 and 6)
  // r2 keeps reporting (its tag is unchanged: it is stuck); r1 says nothing any more.
  ma.robotAt("r2", tag(1), 30.0);
  ma.robotAt("r2", tag(1), 50.0);
  auto orders = ma.update(50.0);
  // Both steps took more than 40 s: both back to local exploration, and not sent out again for one period.
  ASSERT_EQ(orders.size(), 2u);
  EXPECT_EQ(orders[0].type, MonitorOrder::GLOBAL_PLAN_TERMINATION);
  EXPECT_EQ(ma.stats().timeouts, 2);
  EXPECT_EQ(ma.stats().evaluations, 2);
  orders = ma.update(61.0);
  EXPECT_EQ(ma.stats().lost, 1);
  EXPECT_EQ(ma.robots(), std::vector<std::string>{"r2"});
  EXPECT_FALSE(ma.onGlobalTask("r1"));
}

TEST(MonitoringAgent, NoFrontierNoPlan) {
  MonitoringAgent ma(fastOptions());
  driveChain(ma, "r1", 0, 9, 0.0);
  EXPECT_TRUE(ma.update(0.0).empty());
  EXPECT_EQ(ma.hopsToFrontier("r1"), -1);
  EXPECT_EQ(ma.hopsToFrontier("nobody"), -1);
  EXPECT_THROW(MonitoringAgent(MonitoringOptions{PlannerOptions{}, 0.0}), std::invalid_argument);
}

TEST(MonitoringAgent, MapEdgesGiveTheLengths) {
  MonitoringAgent ma(fastOptions());
  TopologicalMap map;
  EdgeMeasurement m;
  m.from = "A";
  m.to = "B";
  m.displacement = {3.0, 4.0};
  map.addMeasurement("r1/0", m);
  ma.setMap(map);
  EXPECT_NEAR(ma.graph().edgeLength(ma.graph().index("A"), ma.graph().index("B")), 5.0, 1e-12);
  // Edges to START vertices (a robot's start, the team file's join of two starts) are no way to send a robot.
  TopologicalMap starts;
  starts.addVertex("start/r1", VertexKind::START);
  EdgeMeasurement s;
  s.from = "start/r1";
  s.to = "A";
  starts.addMeasurement("r1/1", s);
  ma.setMap(starts);
  EXPECT_EQ(ma.graph().index("start/r1"), -1);
  // A traversal the map does not hold: the nominal tag spacing; a known one keeps the map's length.
  ma.robotAt("r1", "B", 0.0);
  ma.robotAt("r1", "C", 0.0);
  ma.robotAt("r1", "B", 0.0);
  ma.robotAt("r1", "A", 0.0);
  EXPECT_NEAR(ma.graph().edgeLength(ma.graph().index("B"), ma.graph().index("C")), 1.0, 1e-12);
  EXPECT_NEAR(ma.graph().edgeLength(ma.graph().index("A"), ma.graph().index("B")), 5.0, 1e-12);
}
