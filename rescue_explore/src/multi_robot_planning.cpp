#include "rescue_explore/multi_robot_planning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace rescue_explore {

namespace {

// A (vertex, step) pair as one key.
inline long long stateKey(int vertex, int step) { return (static_cast<long long>(vertex) << 32) | (step + 1); }

inline int at(const Plan& plan, int t) { return t >= 0 && t < static_cast<int>(plan.size()) ? plan[t] : -1; }

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

bool PlanEvaluation::betterThan(const PlanEvaluation& other) const {
  if (deadlock() != other.deadlock()) return !deadlock();
  if (unassigned != other.unassigned) return unassigned < other.unassigned;
  if (cost != other.cost) return cost < other.cost;
  if (total != other.total) return total < other.total;
  return conflicts < other.conflicts;
}

double PlanEvaluator::wait(const Plan& plan, int t) const {
  double w = 0.0;
  const int here = at(plan, t);
  if (here < 0) return 0.0;
  if (const int before = at(plan, t - 1); before >= 0) w += graph_.edgeLength(before, here);
  if (const int after = at(plan, t + 1); after >= 0) w += graph_.edgeLength(here, after);
  return w;
}

double PlanEvaluator::pathLength(const Plan& plan) const {
  double length = 0.0;
  for (size_t t = 1; t < plan.size(); ++t) length += graph_.edgeLength(plan[t - 1], plan[t]);
  return length;
}

PlanEvaluation PlanEvaluator::evaluate(const JointPlan& plans) const {
  PlanEvaluation e;
  const int n = static_cast<int>(plans.size());
  e.robot_cost.assign(n, 0.0);
  for (int i = 0; i < n; ++i) e.robot_cost[i] = pathLength(plans[i]);
  int horizon = 0;
  for (const auto& p : plans) horizon = std::max(horizon, static_cast<int>(p.size()));

  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const int common = static_cast<int>(std::min(plans[i].size(), plans[j].size()));
      for (int t = 0; t < common; ++t) {
        if (plans[i][t] == plans[j][t]) {  // a shared state: each waits for the other to clear it (6.9)
          ++e.conflicts;
          e.robot_cost[i] += wait(plans[j], t);
          e.robot_cost[j] += wait(plans[i], t);
        }
        if (t + 1 < common && plans[i][t] != plans[i][t + 1] && plans[i][t] == plans[j][t + 1] &&
            plans[i][t + 1] == plans[j][t]) {
          ++e.swaps;
          if (detect_swaps_) ++e.conflicts;
        }
      }
    }

  // Circular wait: at some t a cycle in the wait-for relation i -> j, P_i(t+1) = P_j(t).
  std::vector<std::vector<int>> waits_for(n);
  for (int t = 0; t + 1 < horizon && !e.circular_wait; ++t) {
    for (auto& w : waits_for) w.clear();
    for (int i = 0; i < n; ++i) {
      const int next = at(plans[i], t + 1);
      if (next < 0) continue;
      for (int j = 0; j < n; ++j)
        if (j != i && at(plans[j], t) == next) waits_for[i].push_back(j);
    }
    std::vector<int> colour(n, 0);  // 0 unvisited, 1 on the stack, 2 done
    std::function<bool(int)> cyclic = [&](int v) {
      colour[v] = 1;
      for (int w : waits_for[v])
        if (colour[w] == 1 || (colour[w] == 0 && cyclic(w))) return true;
      colour[v] = 2;
      return false;
    };
    for (int i = 0; i < n && !e.circular_wait; ++i)
      if (colour[i] == 0 && cyclic(i)) e.circular_wait = true;
  }
  // Infinite wait: i at j's goal at or after the step j parked there.
  for (int j = 0; j < n && !e.infinite_wait; ++j) {
    if (plans[j].empty()) continue;
    const int goal = plans[j].back(), parked = static_cast<int>(plans[j].size()) - 1;
    for (int i = 0; i < n && !e.infinite_wait; ++i)
      if (i != j)
        for (int t = parked; t < static_cast<int>(plans[i].size()); ++t)
          if (plans[i][t] == goal) {
            e.infinite_wait = true;
            break;
          }
  }
  e.total = std::accumulate(e.robot_cost.begin(), e.robot_cost.end(), 0.0);
  e.cost = e.deadlock() ? kInfinity : (n ? *std::max_element(e.robot_cost.begin(), e.robot_cost.end()) : 0.0);
  return e;
}

Solver solverFromName(const std::string& name) {
  if (name == "greedy") return Solver::GREEDY;
  if (name == "assignment_ga") return Solver::ASSIGNMENT_GA;
  if (name == "sequential_ga") return Solver::SEQUENTIAL_GA;
  throw std::invalid_argument("unknown solver '" + name + "' (greedy, assignment_ga or sequential_ga)");
}

const char* solverName(Solver solver) {
  switch (solver) {
    case Solver::GREEDY: return "greedy";
    case Solver::ASSIGNMENT_GA: return "assignment_ga";
    case Solver::SEQUENTIAL_GA: return "sequential_ga";
  }
  return "?";
}

MultiRobotPlanner::MultiRobotPlanner(const WeightedGraph& graph, const PlannerOptions& options)
    : graph_(graph), options_(options), evaluator_(graph, options.detect_swaps) {
  if (options_.population < 2) throw std::invalid_argument("PlannerOptions.population must be at least 2");
  if (!(options_.time_limit_s > 0.0)) throw std::invalid_argument("PlannerOptions.time_limit_s must be positive");
  if (options_.max_evaluations < 0) throw std::invalid_argument("PlannerOptions.max_evaluations must be >= 0");
}

namespace {

void validate(const WeightedGraph& graph, const PlanningProblem& problem) {
  auto check = [&](const std::vector<int>& vertices, const char* what) {
    std::set<int> seen;
    for (int v : vertices) {
      if (v < 0 || v >= graph.size())
        throw std::invalid_argument(std::string("planning problem: a ") + what + " vertex " + std::to_string(v) +
                                    " is not in the graph");
      if (!seen.insert(v).second)
        throw std::invalid_argument(std::string("planning problem: two ") + what + "s at " + graph.id(v));
    }
  };
  check(problem.starts, "start");
  check(problem.goals, "goal");
}

}  // namespace

PlanningResult MultiRobotPlanner::plan(const PlanningProblem& problem) const {
  switch (options_.solver) {
    case Solver::GREEDY: return greedy(problem);
    case Solver::ASSIGNMENT_GA: return assignmentGa(problem);
    case Solver::SEQUENTIAL_GA: return sequentialGa(problem);
  }
  return {};
}

std::vector<ShortestPaths> MultiRobotPlanner::fromGoals(const std::vector<int>& goals) const {
  std::vector<ShortestPaths> sp;
  sp.reserve(goals.size());
  for (int g : goals) sp.push_back(graph_.dijkstra(g));
  return sp;
}

PlanningResult MultiRobotPlanner::greedy(const PlanningProblem& problem) const {
  validate(graph_, problem);
  const auto start_time = std::chrono::steady_clock::now();
  const auto from_goals = fromGoals(problem.goals);
  const int n = static_cast<int>(problem.starts.size()), m = static_cast<int>(problem.goals.size());
  PlanningResult r;
  r.plans.resize(n);
  r.goal.assign(n, -1);
  std::vector<bool> robot_done(n, false), goal_taken(m, false);
  for (;;) {  // the shortest remaining robot/goal pair, until robots or reachable goals run out
    int best_r = -1, best_g = -1;
    double best = kInfinity;
    for (int i = 0; i < n; ++i)
      if (!robot_done[i])
        for (int k = 0; k < m; ++k)
          if (!goal_taken[k] && from_goals[k].distance[problem.starts[i]] < best) {
            best = from_goals[k].distance[problem.starts[i]];
            best_r = i;
            best_g = k;
          }
    if (best_r < 0) break;
    robot_done[best_r] = goal_taken[best_g] = true;
    r.plans[best_r] = from_goals[best_g].pathToSource(problem.starts[best_r]);
    r.goal[best_r] = problem.goals[best_g];
  }
  for (int i = 0; i < n; ++i)
    if (r.plans[i].empty()) r.plans[i] = {problem.starts[i]};
  r.evaluation = evaluator_.evaluate(r.plans);
  r.evaluation.unassigned = static_cast<int>(std::count(r.goal.begin(), r.goal.end(), -1));
  r.evaluations = 1;
  r.time_s = secondsSince(start_time);
  return r;
}

namespace {

// A GA over permutations of 0..size-1 (population, elitism of one, binary tournaments, one-point crossover with
// permutation repair, swap mutation with probability 1/size per position, a cache of evaluated keys), stopped by
// the time limit, the evaluation limit, or when every distinct key has been evaluated.
// start_time: when the solve began (the time limit covers the pre-computation too).
template <class Evaluate>
PlanningResult permutationGa(int size, int key_length, const PlannerOptions& options, Evaluate evaluate,
                             std::chrono::steady_clock::time_point start_time) {
  std::mt19937 rng(options.seed);
  std::map<std::vector<int>, PlanEvaluation> cache;
  PlanningResult best;
  bool have_best = false;
  // How many distinct keys exist (size! / (size - key_length)!), capped where it cannot be reached anyway.
  double distinct = 1.0;
  for (int k = 0; k < key_length; ++k) distinct = std::min(distinct * (size - k), 1e12);

  auto keyOf = [key_length](const std::vector<int>& p) { return std::vector<int>(p.begin(), p.begin() + key_length); };
  // The budget holds for the whole solve: an evaluation is not started if the slowest one so far would overrun it.
  double slowest = 0.0;
  auto limitReached = [&]() {
    if (options.max_evaluations > 0 && static_cast<int>(cache.size()) >= options.max_evaluations) return true;
    if (static_cast<double>(cache.size()) >= distinct) return true;
    return secondsSince(start_time) + slowest > options.time_limit_s;
  };
  auto fitness = [&](const std::vector<int>& p) -> PlanEvaluation {
    const auto key = keyOf(p);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    const auto t0 = std::chrono::steady_clock::now();
    PlanningResult r = evaluate(p);
    slowest = std::max(slowest, secondsSince(t0));
    cache.emplace(key, r.evaluation);
    if (!have_best || r.evaluation.betterThan(best.evaluation)) {
      best = std::move(r);
      have_best = true;
    }
    return cache.at(key);
  };

  std::vector<std::vector<int>> population;
  std::vector<int> identity(size);
  std::iota(identity.begin(), identity.end(), 0);
  population.push_back(identity);
  for (int k = 1; k < options.population; ++k) {
    auto p = identity;
    std::shuffle(p.begin(), p.end(), rng);
    population.push_back(p);
  }
  std::vector<PlanEvaluation> score;
  for (const auto& p : population) {
    score.push_back(fitness(p));
    if (limitReached()) break;
  }
  std::uniform_int_distribution<int> pick(0, options.population - 1), position(0, std::max(0, size - 1));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (static_cast<int>(score.size()) == options.population && !limitReached()) {
    auto tournament = [&]() -> const std::vector<int>& {
      const int a = pick(rng), b = pick(rng);
      return score[a].betterThan(score[b]) ? population[a] : population[b];
    };
    const int elite = static_cast<int>(
        std::min_element(score.begin(), score.end(), [](const auto& a, const auto& b) { return a.betterThan(b); }) -
        score.begin());
    std::vector<std::vector<int>> next{population[elite]};
    std::vector<PlanEvaluation> next_score{score[elite]};
    while (static_cast<int>(next.size()) < options.population && !limitReached()) {
      const auto& a = tournament();
      const auto& b = tournament();
      const int cut = size > 1 ? std::uniform_int_distribution<int>(1, size - 1)(rng) : 0;
      std::vector<int> child(a.begin(), a.begin() + cut);
      std::vector<bool> used(size, false);
      for (int v : child) used[v] = true;
      for (int v : b)
        if (!used[v]) child.push_back(v);
      for (int k = 0; k < size; ++k)
        if (unit(rng) < 1.0 / size) std::swap(child[k], child[position(rng)]);
      next_score.push_back(fitness(child));
      next.push_back(std::move(child));
    }
    population = std::move(next);
    score = std::move(next_score);
  }
  best.evaluations = static_cast<int>(cache.size());
  best.time_s = secondsSince(start_time);
  return best;
}

}  // namespace

PlanningResult MultiRobotPlanner::assignmentGa(const PlanningProblem& problem) const {
  validate(graph_, problem);
  const auto start_time = std::chrono::steady_clock::now();
  const auto from_goals = fromGoals(problem.goals);
  const int n = static_cast<int>(problem.starts.size()), m = static_cast<int>(problem.goals.size());
  // A permutation of the goals; robot i takes goal perm[i] (the first min(n, m) matter) along its Dijkstra path.
  auto evaluate = [&](const std::vector<int>& perm) {
    PlanningResult r;
    r.plans.resize(n);
    r.goal.assign(n, -1);
    for (int i = 0; i < n; ++i) {
      if (i < m) r.plans[i] = from_goals[perm[i]].pathToSource(problem.starts[i]);
      if (r.plans[i].empty())
        r.plans[i] = {problem.starts[i]};
      else
        r.goal[i] = problem.goals[perm[i]];
    }
    r.evaluation = evaluator_.evaluate(r.plans);
    r.evaluation.unassigned = static_cast<int>(std::count(r.goal.begin(), r.goal.end(), -1));
    return r;
  };
  PlanningResult r = m == 0 ? evaluate({}) : permutationGa(m, std::min(n, m), options_, evaluate, start_time);
  r.time_s = secondsSince(start_time);
  return r;
}

PlanningResult MultiRobotPlanner::sequentialPlan(const PlanningProblem& problem, const std::vector<int>& order,
                                                 const std::vector<ShortestPaths>& from_goals) const {
  const int n = static_cast<int>(problem.starts.size());
  PlanningResult r;
  r.plans.assign(n, Plan{});
  r.goal.assign(n, -1);
  std::vector<int> goals = problem.goals;
  std::vector<const ShortestPaths*> heuristic;
  for (const auto& sp : from_goals) heuristic.push_back(&sp);
  JointPlan earlier;
  for (int robot : order) {
    const TimeSpaceSearch s = search(problem.starts[robot], goals, heuristic, earlier);
    if (s.plan.empty()) {
      r.plans[robot] = {problem.starts[robot]};
    } else {
      r.plans[robot] = s.plan;
      r.goal[robot] = s.goal;
      const auto it = std::find(goals.begin(), goals.end(), s.goal);
      heuristic.erase(heuristic.begin() + (it - goals.begin()));
      goals.erase(it);
    }
    earlier.push_back(r.plans[robot]);
  }
  r.evaluation = evaluator_.evaluate(r.plans);
  r.evaluation.unassigned = static_cast<int>(std::count(r.goal.begin(), r.goal.end(), -1));
  return r;
}

PlanningResult MultiRobotPlanner::sequentialGa(const PlanningProblem& problem) const {
  validate(graph_, problem);
  const auto start_time = std::chrono::steady_clock::now();
  const auto from_goals = fromGoals(problem.goals);
  const int n = static_cast<int>(problem.starts.size());
  auto evaluate = [&](const std::vector<int>& order) { return sequentialPlan(problem, order, from_goals); };
  PlanningResult r = n == 0 ? evaluate({}) : permutationGa(n, n, options_, evaluate, start_time);
  r.time_s = secondsSince(start_time);
  return r;
}

TimeSpaceSearch MultiRobotPlanner::timeSpaceAStar(int start, const std::vector<int>& goals,
                                                  const JointPlan& earlier) const {
  const auto tables = fromGoals(goals);
  std::vector<const ShortestPaths*> from_goals;
  for (const auto& sp : tables) from_goals.push_back(&sp);
  return search(start, goals, from_goals, earlier);
}

TimeSpaceSearch MultiRobotPlanner::search(int start, const std::vector<int>& goals,
                                          const std::vector<const ShortestPaths*>& from_goals,
                                          const JointPlan& earlier) const {
  TimeSpaceSearch out;
  if (start < 0 || start >= graph_.size() || goals.empty()) return out;
  std::vector<double> h(graph_.size(), kInfinity);  // h = min over the remaining goals of dd(v, g)
  for (const auto* sp : from_goals)
    for (int v = 0; v < graph_.size(); ++v) h[v] = std::min(h[v], sp->distance[v]);
  if (!std::isfinite(h[start])) return out;
  std::vector<bool> is_goal(graph_.size(), false);
  for (int g : goals) is_goal[g] = true;

  // What the earlier plans occupy: conflict states with their wait, parked goals, the last step at each vertex.
  std::unordered_map<long long, double> conflict_wait;
  std::unordered_map<int, int> parked_from, last_visit;
  for (const auto& p : earlier) {
    for (int t = 0; t < static_cast<int>(p.size()); ++t) {
      conflict_wait[stateKey(p[t], t)] += evaluator_.wait(p, t);
      auto it = last_visit.find(p[t]);
      if (it == last_visit.end() || it->second < t) last_visit[p[t]] = t;
    }
    if (!p.empty()) {
      const int parked = static_cast<int>(p.size()) - 1;
      auto it = parked_from.find(p.back());
      if (it == parked_from.end() || it->second > parked) parked_from[p.back()] = parked;
    }
  }
  auto isSwap = [&](int from, int to, int t) {
    for (const auto& p : earlier)
      if (at(p, t) == to && at(p, t + 1) == from) return true;
    return false;
  };

  struct Node {
    int vertex, step, key_step, parent;
    double g;
  };
  std::vector<Node> nodes;
  using Item = std::pair<double, int>;  // f, node index
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::unordered_map<long long, double> best_g;
  std::set<long long> closed;
  auto push = [&](int vertex, int step, int parent, double g) {
    const auto c = conflict_wait.find(stateKey(vertex, step));
    const int key_step = c != conflict_wait.end() ? step : -1;
    if (c != conflict_wait.end()) g += c->second;
    const long long key = stateKey(vertex, key_step);
    if (closed.count(key)) return;
    const auto b = best_g.find(key);
    if (b != best_g.end() && b->second <= g) return;
    best_g[key] = g;
    nodes.push_back({vertex, step, key_step, parent, g});
    open.push({g + h[vertex], static_cast<int>(nodes.size()) - 1});
  };
  if (const auto p = parked_from.find(start); p != parked_from.end() && p->second <= 0) return out;
  push(start, 0, -1, 0.0);
  while (!open.empty()) {
    const int index = open.top().second;
    open.pop();
    const Node node = nodes[index];
    const long long key = stateKey(node.vertex, node.key_step);
    if (closed.count(key)) continue;
    closed.insert(key);
    out.expanded.push_back({node.vertex, node.key_step, node.g, h[node.vertex]});
    const auto lv = last_visit.find(node.vertex);
    if (is_goal[node.vertex] && (lv == last_visit.end() || lv->second < node.step)) {
      for (int k = index; k != -1; k = nodes[k].parent) out.plan.push_back(nodes[k].vertex);
      std::reverse(out.plan.begin(), out.plan.end());
      out.goal = node.vertex;
      out.cost = node.g;
      return out;
    }
    for (const auto& nb : graph_.neighbours(node.vertex)) {
      const int t = node.step + 1;
      if (const auto p = parked_from.find(nb.vertex); p != parked_from.end() && t >= p->second) continue;
      if (isSwap(node.vertex, nb.vertex, node.step)) continue;
      push(nb.vertex, t, index, node.g + nb.length);
    }
  }
  return out;
}

}  // namespace rescue_explore
