// Global task assignment and multi-robot path planning on the RFID graph (thesis 6.4, SPEC.md §5.5): plans in unit
// hops, their conflicts, deadlocks and cost c(P), and the three solvers -- greedy, the assignment GA and the
// sequential GA over robot orderings with a time-space A* on conflict states. ROS-free: the standard library only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rescue_explore/graph.h"

namespace rescue_explore {

// One robot's plan: the vertex it occupies at each unit step t = 0 .. size()-1 (Def 6.4.1).
using Plan = std::vector<int>;
// One plan per robot, in the robots' order (Def 6.4.2).
using JointPlan = std::vector<Plan>;

struct PlanEvaluation {
  double cost = kInfinity;         // c(P), m: the largest robot cost; infinite with a deadlock (6.7)
  double total = kInfinity;        // sum of the robot costs, m (tie-break between plans of equal c(P))
  std::vector<double> robot_cost;  // cost(P, i), m (6.8)
  int conflicts = 0;               // states shared by two robots (Def 6.4.3), plus head-on swaps if detected
  int swaps = 0;                   // head-on edge swaps between two robots ([A28])
  bool circular_wait = false;      // Def 6.4.4
  bool infinite_wait = false;      // Def 6.4.4: a robot passes a goal where another has already parked
  int unassigned = 0;              // robots left without a goal (set by the planners)
  bool deadlock() const { return circular_wait || infinite_wait; }
  // Strict order of quality: no deadlock before deadlock, then fewer robots without a goal (a robot idled is no
  // saving), then lower c(P), then lower total, then fewer conflicts.
  bool betterThan(const PlanEvaluation& other) const;
};

// c(P) and its parts for plans on a graph. d(u, v) is the edge length (0 for staying at a vertex).
class PlanEvaluator {
 public:
  PlanEvaluator(const WeightedGraph& graph, bool detect_swaps) : graph_(graph), detect_swaps_(detect_swaps) {}

  // wait(P_j, t) = d(P_j(t-1), P_j(t)) + d(P_j(t), P_j(t+1)), missing terms 0 (6.10).
  double wait(const Plan& plan, int t) const;
  // The length of a plan's path.
  double pathLength(const Plan& plan) const;
  PlanEvaluation evaluate(const JointPlan& plans) const;

  const WeightedGraph& graph() const { return graph_; }
  bool detectSwaps() const { return detect_swaps_; }

 private:
  const WeightedGraph& graph_;
  bool detect_swaps_;
};

enum class Solver { GREEDY, ASSIGNMENT_GA, SEQUENTIAL_GA };
// "greedy", "assignment_ga", "sequential_ga"; throws std::invalid_argument for anything else.
Solver solverFromName(const std::string& name);
const char* solverName(Solver solver);

struct PlannerOptions {
  Solver solver = Solver::SEQUENTIAL_GA;
  double time_limit_s = 1.0;  // s, wall time of a GA (the thesis's budget)
  int max_evaluations = 0;    // GA fitness evaluations at most, 0: no limit (tests set it for repeatable results)
  int population = 10;        // GA population (elitism keeps the best one)
  uint32_t seed = 1;          // GA random seed
  bool detect_swaps = true;   // count head-on edge swaps as conflicts ([A28]); they are circular waits anyway
};

struct PlanningProblem {
  std::vector<int> starts;  // S_L: each robot's current tag, distinct
  std::vector<int> goals;   // U: frontier tags, distinct
};

struct PlanningResult {
  JointPlan plans;        // per robot; a robot without a goal (or without a path) stays: {start}
  std::vector<int> goal;  // per robot, -1 if none
  PlanEvaluation evaluation;
  int evaluations = 0;  // fitness evaluations (GAs), 1 for greedy
  double time_s = 0.0;  // wall time of the solve
};

// The time-space A* of the sequential planner, exposed for tests: its expansion order and its result.
struct TimeSpaceSearch {
  Plan plan;  // empty if no remaining goal is reachable
  int goal = -1;
  double cost = kInfinity;  // cost(P, i) of the plan against the earlier ones
  struct Expanded {
    int vertex;
    int conflict_step;  // t of a conflict state <v, t>, -1 for <v, none>
    double g, h;
  };
  std::vector<Expanded> expanded;  // in the order popped
};

class MultiRobotPlanner {
 public:
  MultiRobotPlanner(const WeightedGraph& graph, const PlannerOptions& options);

  // Validates the problem (vertices exist, starts distinct, goals distinct; std::invalid_argument otherwise) and
  // solves it with the configured solver.
  PlanningResult plan(const PlanningProblem& problem) const;
  PlanningResult greedy(const PlanningProblem& problem) const;
  PlanningResult assignmentGa(const PlanningProblem& problem) const;
  PlanningResult sequentialGa(const PlanningProblem& problem) const;

  // One robot from `start` to the most convenient of `goals`, against the `earlier` plans only: states <v, t> that
  // an earlier plan occupies are kept apart (conflict states, cost += the earlier robots' wait); every other time at
  // v is one state <v, none>. Moves that would be a head-on swap with an earlier robot or pass an earlier robot's
  // parked goal are not expanded (they would make c(P) infinite), and a goal is not taken where an earlier robot
  // passes later.
  TimeSpaceSearch timeSpaceAStar(int start, const std::vector<int>& goals, const JointPlan& earlier) const;

  const PlanEvaluator& evaluator() const { return evaluator_; }

 private:
  // Dijkstra from every vertex that is a goal in `goals` (indexed like `goals`).
  std::vector<ShortestPaths> fromGoals(const std::vector<int>& goals) const;
  // The time-space A* with the Dijkstra tables of `goals` (same order).
  TimeSpaceSearch search(int start, const std::vector<int>& goals, const std::vector<const ShortestPaths*>& from_goals,
                         const JointPlan& earlier) const;
  PlanningResult sequentialPlan(const PlanningProblem& problem, const std::vector<int>& order,
                                const std::vector<ShortestPaths>& from_goals) const;

  const WeightedGraph& graph_;
  PlannerOptions options_;
  PlanEvaluator evaluator_;
};

}  // namespace rescue_explore
