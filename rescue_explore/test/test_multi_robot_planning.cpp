// Multi-robot planning (thesis 6.4): the cost terms by hand, the worked example of 6.4.2 (SPEC.md §5.5), deadlocks,
// and each solver against an exhaustive search on instances small enough to enumerate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <numeric>

#include "rescue_explore/multi_robot_planning.h"

using namespace rescue_explore;

namespace {

// The worked example's graph (edges as reconstructed in SPEC.md §5.5; N2-G1 of any length).
struct Example {
  WeightedGraph g;
  int R1, N1, N2, G1, R2, G2;
  Example() {
    R1 = g.addVertex("R1");
    N1 = g.addVertex("N1");
    N2 = g.addVertex("N2");
    G1 = g.addVertex("G1");
    R2 = g.addVertex("R2");
    G2 = g.addVertex("G2");
    g.setEdge(R1, N1, 0.8);
    g.setEdge(N1, N2, 0.8);
    g.setEdge(R2, R1, 1.2);
    g.setEdge(R2, N1, 1.0);
    g.setEdge(R1, G2, 1.4);
    g.setEdge(N1, G2, 1.0);
    g.setEdge(N2, G1, 0.7);
  }
};

// A path graph v0 - v1 - ... - v(n-1), unit edges.
WeightedGraph corridor(int n) {
  WeightedGraph g;
  for (int k = 0; k < n; ++k) g.addVertex("c" + std::to_string(k));
  for (int k = 1; k < n; ++k) g.setEdge(k - 1, k, 1.0);
  return g;
}

PlannerOptions exhaustive(Solver solver) {
  PlannerOptions o;
  o.solver = solver;
  o.time_limit_s = 30.0;  // the GA stops when every distinct ordering/assignment has been evaluated
  return o;
}

}  // namespace

TEST(Graph, DijkstraPathsAndBadEdges) {
  Example e;
  const auto sp = e.g.dijkstra(e.G2);
  EXPECT_DOUBLE_EQ(sp.distance[e.R2], 2.0);  // R2-N1-G2 (1.0 + 1.0) beats R2-R1-G2 (2.6)
  EXPECT_EQ(sp.pathToSource(e.R2), (std::vector<int>{e.R2, e.N1, e.G2}));
  const int lonely = e.g.addVertex("lonely");
  EXPECT_TRUE(std::isinf(e.g.dijkstra(e.G2).distance[lonely]));
  EXPECT_TRUE(e.g.dijkstra(e.G2).pathToSource(lonely).empty());
  EXPECT_THROW(e.g.setEdge(e.R1, e.R1, 1.0), std::invalid_argument);
  EXPECT_THROW(e.g.setEdge(e.R1, e.N2, std::nan("")), std::invalid_argument);
  EXPECT_THROW(e.g.setEdge(e.R1, e.N2, -1.0), std::invalid_argument);
  EXPECT_EQ(e.g.addVertex("R1"), e.R1);
  EXPECT_EQ(e.g.edgeCount(), 7);
  e.g.removeVertexEdges(e.N1);
  EXPECT_EQ(e.g.edgeCount(), 3);
  EXPECT_TRUE(std::isinf(e.g.edgeLength(e.R1, e.N1)));
}

TEST(PlanEvaluator, WaitAndCostByHand) {
  Example e;
  const PlanEvaluator ev(e.g, true);
  const Plan p1{e.R1, e.N1, e.N2, e.G1};
  EXPECT_DOUBLE_EQ(ev.wait(p1, 0), 0.8);        // no term before t = 0
  EXPECT_DOUBLE_EQ(ev.wait(p1, 1), 0.8 + 0.8);  // into N1 and out of it
  EXPECT_DOUBLE_EQ(ev.wait(p1, 3), 0.7);        // no term after the goal
  EXPECT_DOUBLE_EQ(ev.pathLength(p1), 2.3);
  // r2 through N1 at t = 1, where r1 is: cost 1.0 + 1.0 + wait(P1, 1) = 3.6; r1 waits for r2: 2.3 + 2.0.
  const auto conflicting = ev.evaluate({p1, {e.R2, e.N1, e.G2}});
  EXPECT_EQ(conflicting.conflicts, 1);
  EXPECT_NEAR(conflicting.robot_cost[1], 3.6, 1e-12);
  EXPECT_NEAR(conflicting.robot_cost[0], 4.3, 1e-12);
  EXPECT_NEAR(conflicting.cost, 4.3, 1e-12);
  EXPECT_FALSE(conflicting.deadlock());
  // r2 around over R1 at t = 1 (r1 has left it): no conflict, c(P) = max(2.3, 2.6).
  const auto apart = ev.evaluate({p1, {e.R2, e.R1, e.G2}});
  EXPECT_EQ(apart.conflicts, 0);
  EXPECT_NEAR(apart.cost, 2.6, 1e-12);
  EXPECT_NEAR(apart.total, 4.9, 1e-12);
  EXPECT_TRUE(apart.betterThan(conflicting));
  EXPECT_FALSE(conflicting.betterThan(apart));
}

TEST(PlanEvaluator, Deadlocks) {
  const WeightedGraph g = corridor(4);
  const PlanEvaluator ev(g, true);
  // Head-on swap of c1 and c2 between t = 0 and 1: a two-robot circular wait.
  const auto swap = ev.evaluate({{1, 2, 3}, {2, 1, 0}});
  EXPECT_EQ(swap.swaps, 1);
  EXPECT_EQ(swap.conflicts, 1);
  EXPECT_TRUE(swap.circular_wait);
  EXPECT_TRUE(std::isinf(swap.cost));
  EXPECT_EQ(PlanEvaluator(g, false).evaluate({{1, 2, 3}, {2, 1, 0}}).conflicts, 0);  // swaps not counted
  // Following in line is no wait cycle.
  const auto follow = ev.evaluate({{0, 1, 2}, {1, 2, 3}});
  EXPECT_FALSE(follow.deadlock());
  EXPECT_DOUBLE_EQ(follow.cost, 2.0);
  // Infinite wait: r2 parks at c1 at t = 1; r1 passes c1 at t = 1 too (t1 >= t2) -- and again r1 at t = 2 after.
  const auto parked = ev.evaluate({{0, 0, 1, 2}, {2, 1}});
  EXPECT_TRUE(parked.infinite_wait);
  EXPECT_TRUE(std::isinf(parked.cost));
  // Passing c1 before r2 parks there is fine.
  const auto before = ev.evaluate({{0, 1, 2, 3}, {3, 2, 2, 1}});
  EXPECT_FALSE(before.infinite_wait);
}

// The worked example of 6.4.2: r1 has planned (R1,0),(N1,1),(N2,2),(G1,3); r2 plans from R2 to G2.
TEST(TimeSpaceAStar, WorkedExample) {
  Example e;
  const MultiRobotPlanner planner(e.g, PlannerOptions{});
  const auto s = planner.timeSpaceAStar(e.R2, {e.G2}, {{e.R1, e.N1, e.N2, e.G1}});
  EXPECT_EQ(s.plan, (std::vector<int>{e.R2, e.R1, e.G2}));
  EXPECT_EQ(s.goal, e.G2);
  EXPECT_NEAR(s.cost, 2.6, 1e-12);
  // Expansion order R2 -> <R1, none> (g 1.2, h 1.4) -> G2; <N1, 1> (g 0.8 + 0.8 + 1.0 = 2.6, f 3.6) stays open.
  ASSERT_EQ(s.expanded.size(), 3u);
  EXPECT_EQ(s.expanded[0].vertex, e.R2);
  EXPECT_EQ(s.expanded[1].vertex, e.R1);
  EXPECT_EQ(s.expanded[1].conflict_step, -1);
  EXPECT_NEAR(s.expanded[1].g, 1.2, 1e-12);
  EXPECT_NEAR(s.expanded[1].h, 1.4, 1e-12);
  EXPECT_EQ(s.expanded[2].vertex, e.G2);
  // Without the earlier plan the straight way through N1 (2.0) wins.
  const auto alone = planner.timeSpaceAStar(e.R2, {e.G2}, {});
  EXPECT_EQ(alone.plan, (std::vector<int>{e.R2, e.N1, e.G2}));
  EXPECT_NEAR(alone.cost, 2.0, 1e-12);
  // No goal reachable: empty plan.
  WeightedGraph split = e.g;
  const int island = split.addVertex("island");
  EXPECT_TRUE(MultiRobotPlanner(split, PlannerOptions{}).timeSpaceAStar(e.R2, {island}, {}).plan.empty());
}

TEST(TimeSpaceAStar, AvoidsSwapsAndParkedGoals) {
  // A ring c0..c5: r1 goes c1 -> c2 -> c3. r2 at c2 with goal c1 would swap with r1 on c1-c2: it goes the other way
  // round, behind r1 through c3 (which r1 reaches only after r2 has left it).
  WeightedGraph g;
  for (int k = 0; k < 6; ++k) g.addVertex("c" + std::to_string(k));
  for (int k = 0; k < 6; ++k) g.setEdge(k, (k + 1) % 6, 1.0);
  const MultiRobotPlanner planner(g, PlannerOptions{});
  const JointPlan earlier{{1, 2, 3}};
  const auto s = planner.timeSpaceAStar(2, {1}, earlier);
  EXPECT_EQ(s.plan, (std::vector<int>{2, 3, 4, 5, 0, 1}));
  EXPECT_DOUBLE_EQ(s.cost, 5.0);
  const auto e = planner.evaluator().evaluate({earlier[0], s.plan});
  EXPECT_FALSE(e.deadlock());
  EXPECT_EQ(e.swaps, 0);
  EXPECT_EQ(planner.evaluator().evaluate({earlier[0], {2, 1}}).swaps, 1);  // what it avoided

  // A corridor c0..c4 with a detour c1 - d - c3: r1 parks at c3 at t = 1, so every way from c0 to c4 passes a
  // parked robot: no plan (rather than an infinite wait).
  WeightedGraph h = corridor(5);
  const int d = h.addVertex("d");
  h.setEdge(1, d, 1.5);
  h.setEdge(d, 3, 1.5);
  const MultiRobotPlanner blocked(h, PlannerOptions{});
  EXPECT_TRUE(blocked.timeSpaceAStar(0, {4}, {{2, 3}}).plan.empty());
  // r1 coming the other way (c2 -> c1 -> c0, parked on r2's start after r2 has left): the head-on meeting at c1, t = 1,
  // is a conflict state (not a swap): allowed at the cost of r1's wait there (1 + 1).
  const auto meet = blocked.timeSpaceAStar(0, {4}, {{2, 1, 0}});
  EXPECT_EQ(meet.plan, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(meet.cost, 6.0);
}

namespace {

// The best joint plan over every robot ordering, each planned sequentially (brute force).
PlanEvaluation bestSequential(const WeightedGraph& g, const PlanningProblem& p) {
  std::vector<int> order(p.starts.size());
  std::iota(order.begin(), order.end(), 0);
  const MultiRobotPlanner planner(g, PlannerOptions{});
  PlanEvaluation best;
  bool first = true;
  do {
    JointPlan plans(order.size()), earlier;
    std::vector<int> goals = p.goals;
    for (int r : order) {
      const auto s = planner.timeSpaceAStar(p.starts[r], goals, earlier);
      plans[r] = s.plan.empty() ? Plan{p.starts[r]} : s.plan;
      if (!s.plan.empty()) goals.erase(std::find(goals.begin(), goals.end(), s.goal));
      earlier.push_back(plans[r]);
    }
    auto e = planner.evaluator().evaluate(plans);
    e.unassigned = static_cast<int>(goals.size() + order.size() - p.goals.size());
    e.unassigned = std::max(0, e.unassigned);
    if (first || e.betterThan(best)) best = e;
    first = false;
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// A 4 x 4 grid graph with unit edges, vertex (x, y) = 4 y + x.
WeightedGraph grid4() {
  WeightedGraph g;
  for (int k = 0; k < 16; ++k) g.addVertex("g" + std::to_string(k));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      if (x < 3) g.setEdge(4 * y + x, 4 * y + x + 1, 1.0);
      if (y < 3) g.setEdge(4 * y + x, 4 * (y + 1) + x, 1.0);
    }
  return g;
}

}  // namespace

TEST(Solvers, SequentialGaFindsTheBestOrdering) {
  const WeightedGraph g = grid4();
  const PlanningProblem p{{0, 3, 12, 15}, {5, 6, 9, 10, 1}};
  const auto r = MultiRobotPlanner(g, exhaustive(Solver::SEQUENTIAL_GA)).plan(p);
  EXPECT_EQ(r.evaluations, 24);  // 4! orderings, each once (the cache)
  const auto best = bestSequential(g, p);
  EXPECT_DOUBLE_EQ(r.evaluation.cost, best.cost);
  EXPECT_DOUBLE_EQ(r.evaluation.total, best.total);
  EXPECT_FALSE(r.evaluation.deadlock());
  // Every robot got a distinct goal and its plan starts at its start and ends there.
  std::set<int> goals;
  for (size_t i = 0; i < p.starts.size(); ++i) {
    ASSERT_GE(r.goal[i], 0);
    goals.insert(r.goal[i]);
    EXPECT_EQ(r.plans[i].front(), p.starts[i]);
    EXPECT_EQ(r.plans[i].back(), r.goal[i]);
    for (size_t t = 1; t < r.plans[i].size(); ++t)
      EXPECT_TRUE(std::isfinite(g.edgeLength(r.plans[i][t - 1], r.plans[i][t])));
  }
  EXPECT_EQ(goals.size(), 4u);
}

TEST(Solvers, AssignmentGaFindsTheBestAssignment) {
  const WeightedGraph g = grid4();
  const PlanningProblem p{{0, 3, 12}, {5, 6, 9, 15}};
  const MultiRobotPlanner planner(g, exhaustive(Solver::ASSIGNMENT_GA));
  const auto r = planner.plan(p);
  EXPECT_EQ(r.evaluations, 24);  // 4 * 3 * 2 assignments of 4 goals to 3 robots
  // Brute force over the assignments with Dijkstra paths.
  PlanEvaluation best;
  bool first = true;
  std::vector<int> perm{0, 1, 2, 3};
  do {
    JointPlan plans;
    for (int i = 0; i < 3; ++i) plans.push_back(g.dijkstra(p.goals[perm[i]]).pathToSource(p.starts[i]));
    const auto e = planner.evaluator().evaluate(plans);
    if (first || e.betterThan(best)) best = e;
    first = false;
  } while (std::next_permutation(perm.begin(), perm.end()));
  EXPECT_DOUBLE_EQ(r.evaluation.cost, best.cost);
}

TEST(Solvers, GreedyDeadlocksWhereTheSequentialGaDoesNot) {
  WeightedGraph g = corridor(5);
  const int beyond = g.addVertex("beyond");
  g.setEdge(4, beyond, 1.0);
  // A corridor c0..c4 and one vertex beyond; r1 at c0, r2 at c3, goals c4 and beyond. Greedy: r2 -> c4 (1 hop),
  // then r1 -> beyond through c4, where r2 has parked: infinite wait. The sequential GA sends r2 beyond and r1 to c4
  // (r1 arrives after r2 has passed). Planning r2 first would leave r1 without a goal: an unassigned robot ranks
  // a plan below every plan that gives each robot a goal.
  const PlanningProblem p{{0, 3}, {4, beyond}};
  const auto greedy = MultiRobotPlanner(g, exhaustive(Solver::GREEDY)).plan(p);
  EXPECT_TRUE(greedy.evaluation.deadlock());
  const auto seq = MultiRobotPlanner(g, exhaustive(Solver::SEQUENTIAL_GA)).plan(p);
  EXPECT_FALSE(seq.evaluation.deadlock());
  EXPECT_EQ(seq.goal[1], beyond);
  EXPECT_EQ(seq.goal[0], 4);
  EXPECT_DOUBLE_EQ(seq.evaluation.cost, 4.0);
}

TEST(Solvers, RepeatableWithASeedAndAnEvaluationLimit) {
  const WeightedGraph g = grid4();
  const PlanningProblem p{{0, 3, 12, 15, 1, 2}, {5, 6, 9, 10, 13, 14, 7}};
  PlannerOptions o;
  o.max_evaluations = 40;
  o.time_limit_s = 30.0;
  const auto a = MultiRobotPlanner(g, o).plan(p);
  const auto b = MultiRobotPlanner(g, o).plan(p);
  EXPECT_EQ(a.plans, b.plans);
  EXPECT_EQ(a.evaluations, 40);
}

TEST(Solvers, UnreachableGoalsAndBadProblems) {
  WeightedGraph g = corridor(3);
  const int island = g.addVertex("island");
  for (Solver s : {Solver::GREEDY, Solver::ASSIGNMENT_GA, Solver::SEQUENTIAL_GA}) {
    const MultiRobotPlanner planner(g, exhaustive(s));
    const auto r = planner.plan({{0, island}, {2}});
    EXPECT_EQ(r.goal[0], 2) << solverName(s);
    EXPECT_EQ(r.goal[1], -1) << solverName(s);
    EXPECT_EQ(r.plans[1], Plan{island}) << solverName(s);
    EXPECT_THROW(planner.plan({{0, 0}, {2}}), std::invalid_argument);
    EXPECT_THROW(planner.plan({{0}, {2, 2}}), std::invalid_argument);
    EXPECT_THROW(planner.plan({{9}, {2}}), std::invalid_argument);
    EXPECT_EQ(planner.plan({{0, 1}, {}}).plans, (JointPlan{{0}, {1}}));
  }
  EXPECT_EQ(solverFromName("sequential_ga"), Solver::SEQUENTIAL_GA);
  EXPECT_THROW(solverFromName("optimal"), std::invalid_argument);
  PlannerOptions bad;
  bad.population = 1;
  EXPECT_THROW(MultiRobotPlanner(g, bad), std::invalid_argument);
}
