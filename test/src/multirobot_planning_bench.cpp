// bench/multirobot_planning: the three multi-robot planners of thesis 6.4 (rescue_explore core) on random weakly
// connected tag graphs and on a tag graph over a real building map, teams of 2-20, several start/goal sets each,
// every solver with the same time budget; on small teams also an optimal conflict-free reference (conflict-based
// search over the same unit-step model, this file only). One JSON line per (graph, team size).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "rescue_explore/multi_robot_planning.h"
#include "rescue_sim/map.h"

using namespace rescue_explore;

namespace {

struct Point {
  double x, y;
};

struct TagGraph {
  std::string name;
  WeightedGraph graph;
  std::vector<Point> positions;
};

// n points in a square sized for about one tag per square metre; their Euclidean minimum spanning tree plus, with
// probability `extra`, the edges between points closer than 1.5 m: connected and sparse, like a deployed tag graph.
TagGraph randomGraph(int n, double extra, std::mt19937& rng) {
  TagGraph t;
  t.name = "random" + std::to_string(n);
  const double side = std::sqrt(static_cast<double>(n));
  std::uniform_real_distribution<double> u(0.0, side), unit(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    t.positions.push_back({u(rng), u(rng)});
    t.graph.addVertex("t" + std::to_string(k));
  }
  auto dist = [&](int a, int b) {
    return std::hypot(t.positions[a].x - t.positions[b].x, t.positions[a].y - t.positions[b].y);
  };
  // Prim's MST.
  std::vector<double> best(n, kInfinity);
  std::vector<int> parent(n, -1);
  std::vector<bool> in(n, false);
  best[0] = 0.0;
  for (int it = 0; it < n; ++it) {
    int v = -1;
    for (int k = 0; k < n; ++k)
      if (!in[k] && (v < 0 || best[k] < best[v])) v = k;
    in[v] = true;
    if (parent[v] >= 0) t.graph.setEdge(v, parent[v], dist(v, parent[v]));
    for (int k = 0; k < n; ++k)
      if (!in[k] && dist(v, k) < best[k]) {
        best[k] = dist(v, k);
        parent[k] = v;
      }
  }
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (dist(a, b) < 1.5 && std::isinf(t.graph.edgeLength(a, b)) && unit(rng) < extra)
        t.graph.setEdge(a, b, dist(a, b));
  return t;
}

// Tags over the free space of a map_server map as a thorough exploration would leave them: one tag per `spacing`
// (Poisson-disc sampling of the cells with 0.25 m clearance, in a seeded random order), each joined to the tags
// within 2 spacings that it sees (no wall between); the largest connected part.
TagGraph mapGraph(const std::string& map_yaml, double spacing, std::mt19937& rng) {
  const auto map = rescue_sim::OccupancyMap::loadYaml(map_yaml);
  auto clear = [&](double x, double y) {
    for (int k = 0; k < 8; ++k)
      if (map.solid(x + 0.25 * std::cos(k * M_PI / 4), y + 0.25 * std::sin(k * M_PI / 4))) return false;
    return !map.solid(x, y);
  };
  std::vector<Point> candidates;
  const double step = 0.25;
  for (double y = map.originY() + step / 2; y < map.originY() + map.height() * map.resolution(); y += step)
    for (double x = map.originX() + step / 2; x < map.originX() + map.width() * map.resolution(); x += step)
      if (clear(x, y)) candidates.push_back({x, y});
  std::shuffle(candidates.begin(), candidates.end(), rng);
  // A coarse bucket grid for the spacing test.
  std::map<std::pair<int, int>, std::vector<int>> buckets;
  std::vector<Point> pts;
  auto bucket = [&](const Point& p) {
    return std::make_pair(static_cast<int>(std::floor(p.x / spacing)), static_cast<int>(std::floor(p.y / spacing)));
  };
  auto near = [&](const Point& p, double r, std::vector<int>* out) {
    const auto b = bucket(p);
    const int span = static_cast<int>(std::ceil(r / spacing));
    for (int dj = -span; dj <= span; ++dj)
      for (int di = -span; di <= span; ++di) {
        const auto it = buckets.find({b.first + di, b.second + dj});
        if (it == buckets.end()) continue;
        for (int q : it->second)
          if (std::hypot(pts[q].x - p.x, pts[q].y - p.y) < r) out->push_back(q);
      }
  };
  for (const auto& c : candidates) {
    std::vector<int> close;
    near(c, spacing, &close);
    if (!close.empty()) continue;
    buckets[bucket(c)].push_back(static_cast<int>(pts.size()));
    pts.push_back(c);
  }
  std::vector<std::vector<int>> adj(pts.size());
  for (size_t a = 0; a < pts.size(); ++a) {
    std::vector<int> close;
    near(pts[a], 2.0 * spacing, &close);
    for (int b : close)
      if (b > static_cast<int>(a) && map.wallsBetween(pts[a].x, pts[a].y, pts[b].x, pts[b].y) == 0) {
        adj[a].push_back(b);
        adj[b].push_back(static_cast<int>(a));
      }
  }
  // The largest connected component.
  std::vector<int> comp(pts.size(), -1);
  int best_c = -1, best_size = 0, c = 0;
  for (size_t s = 0; s < pts.size(); ++s, ++c) {
    if (comp[s] >= 0) continue;
    std::vector<int> stack{static_cast<int>(s)};
    comp[s] = c;
    int size = 0;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      ++size;
      for (int w : adj[v])
        if (comp[w] < 0) comp[w] = c, stack.push_back(w);
    }
    if (size > best_size) best_size = size, best_c = c;
  }
  std::fprintf(stderr, "map graph: %zu tags over the free space, %d in the largest connected part\n", pts.size(),
               best_size);
  TagGraph t;
  t.name = "willow";
  std::vector<int> to_new(pts.size(), -1);
  for (size_t v = 0; v < pts.size(); ++v)
    if (comp[v] == best_c) {
      to_new[v] = t.graph.addVertex("t" + std::to_string(v));
      t.positions.push_back(pts[v]);
    }
  for (size_t v = 0; v < pts.size(); ++v)
    if (to_new[v] >= 0)
      for (int w : adj[v])
        if (to_new[w] > to_new[v])
          t.graph.setEdge(to_new[v], to_new[w], std::hypot(pts[v].x - pts[w].x, pts[v].y - pts[w].y));
  return t;
}

// ---- Optimal conflict-free reference: conflict-based search (Sharon et al. 2015) over the planners' unit-step
// model (a step is a hop, no waiting), minimising c(P) = the longest path, for each assignment of goals to robots.
// Conflicts: a shared vertex at a step, a head-on swap, and passing a robot parked at its goal. ----
// Shortest path of one robot in (vertex, step) under its constraints; arrival must be later than `min_arrival`.
struct Constraints {
  std::set<std::pair<int, int>> vertices;     // (vertex, step) not to be occupied
  std::set<std::tuple<int, int, int>> moves;  // (from, to, step arrived) not to be made
  int min_arrival = -1;                       // arrive at the goal later than this step
};

Plan lowLevel(const WeightedGraph& g, int start, int goal, const Constraints& c, int horizon, double* length) {
  const auto& forbidden = c.vertices;
  const int min_arrival = c.min_arrival;
  using Item = std::pair<double, long long>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::map<long long, double> best;
  std::map<long long, long long> parent;
  auto key = [&](int v, int t) { return static_cast<long long>(t) * g.size() + v; };
  const auto h = g.dijkstra(goal);
  if (forbidden.count({start, 0}) || std::isinf(h.distance[start])) return {};
  best[key(start, 0)] = 0.0;
  open.push({h.distance[start], key(start, 0)});
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    const int v = static_cast<int>(k % g.size()), t = static_cast<int>(k / g.size());
    const double gv = best[k];
    if (f > gv + h.distance[v] + 1e-12) continue;
    if (v == goal && t > min_arrival) {
      Plan p;
      for (long long c = k;; c = parent[c]) {
        p.push_back(static_cast<int>(c % g.size()));
        if (!parent.count(c)) break;
      }
      std::reverse(p.begin(), p.end());
      *length = gv;
      return p;
    }
    if (t + 1 > horizon) continue;
    for (const auto& n : g.neighbours(v)) {
      if (forbidden.count({n.vertex, t + 1}) || c.moves.count({v, n.vertex, t + 1})) continue;
      const long long nk = key(n.vertex, t + 1);
      const double ng = gv + n.length;
      const auto it = best.find(nk);
      if (it == best.end() || ng < it->second - 1e-12) {
        best[nk] = ng;
        parent[nk] = k;
        open.push({ng + h.distance[n.vertex], nk});
      }
    }
  }
  return {};
}

struct CbsResult {
  double cost = kInfinity;
  bool complete = true;  // false: the node limit was reached on some assignment
};

// The best conflict-free plan of robots with fixed goals; kInfinity if none within the node limit.
double cbs(const WeightedGraph& g, const std::vector<int>& starts, const std::vector<int>& goals, double bound,
           int node_limit, bool* complete) {
  const int n = static_cast<int>(starts.size()), horizon = 2 * g.size();
  struct Node {
    std::vector<Constraints> constraints;
    JointPlan plans;
    std::vector<double> lengths;
    double cost;
  };
  auto replan = [&](Node& node, int i) {
    double len = 0.0;
    node.plans[i] = lowLevel(g, starts[i], goals[i], node.constraints[i], horizon, &len);
    node.lengths[i] = node.plans[i].empty() ? kInfinity : len;
    node.cost = *std::max_element(node.lengths.begin(), node.lengths.end());
  };
  Node root{std::vector<Constraints>(n), JointPlan(n), std::vector<double>(n, 0.0), 0.0};
  for (int i = 0; i < n; ++i) replan(root, i);
  auto cmp = [](const Node& a, const Node& b) { return a.cost > b.cost; };
  std::priority_queue<Node, std::vector<Node>, decltype(cmp)> open(cmp);
  if (std::isfinite(root.cost)) open.push(root);
  int expanded = 0;
  while (!open.empty()) {
    Node node = open.top();
    open.pop();
    if (node.cost >= bound) return kInfinity;  // cannot beat the best assignment so far
    if (++expanded > node_limit) {
      *complete = false;
      return kInfinity;
    }
    // The first conflict.
    int ci = -1, cj = -1, cv = -1, ct = -1, kind = 0;
    for (int i = 0; i < n && ci < 0; ++i)
      for (int j = 0; j < n && ci < 0; ++j) {
        if (i == j) continue;
        const Plan &a = node.plans[i], &b = node.plans[j];
        for (int t = 0; t < static_cast<int>(a.size()) && ci < 0; ++t) {
          if (j > i && t < static_cast<int>(b.size()) && a[t] == b[t])
            ci = i, cj = j, cv = a[t], ct = t, kind = 0;
          else if (j > i && t + 1 < static_cast<int>(std::min(a.size(), b.size())) && a[t] == b[t + 1] &&
                   a[t + 1] == b[t] && a[t] != a[t + 1])
            ci = i, cj = j, cv = a[t + 1], ct = t + 1, kind = 1;  // i may not enter b[t] at t+1 / j may not enter a[t]
          else if (t >= static_cast<int>(b.size()) - 1 && a[t] == b.back())
            ci = i, cj = j, cv = a[t], ct = t, kind = 2;  // i passes j's parked goal
        }
      }
    if (ci < 0) return node.cost;
    // Two children, each forbidding one side.
    for (int side = 0; side < 2; ++side) {
      Node child = node;
      const int r = side ? cj : ci;
      if (kind == 0) {
        child.constraints[r].vertices.insert({cv, ct});
      } else if (kind == 1) {  // the swap between ct - 1 and ct: forbid one robot's move
        const Plan& mine = node.plans[r];
        child.constraints[r].moves.insert({mine[ct - 1], mine[ct], ct});
      } else if (side == 0) {  // i passes j's parked goal at ct: i not there then, or j parks later
        child.constraints[r].vertices.insert({cv, ct});
      } else {
        child.constraints[r].min_arrival = std::max(child.constraints[r].min_arrival, ct);
      }
      replan(child, r);
      if (std::isfinite(child.cost)) open.push(std::move(child));
    }
  }
  return kInfinity;
}

CbsResult optimalReference(const WeightedGraph& g, const PlanningProblem& p, int node_limit) {
  CbsResult r;
  const int n = static_cast<int>(p.starts.size()), m = static_cast<int>(p.goals.size());
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  std::set<std::vector<int>> seen;
  do {
    std::vector<int> goals(n);
    for (int i = 0; i < n; ++i) goals[i] = p.goals[perm[i]];
    if (!seen.insert(goals).second) continue;
    // A lower bound first: the longest shortest path of this assignment.
    double lb = 0.0;
    for (int i = 0; i < n; ++i) lb = std::max(lb, g.dijkstra(goals[i]).distance[p.starts[i]]);
    if (lb >= r.cost) continue;
    bool complete = true;
    r.cost = std::min(r.cost, cbs(g, p.starts, goals, r.cost, node_limit, &complete));
    r.complete &= complete;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return r;
}

std::vector<int> parseList(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_yaml;
  std::vector<int> teams{2, 5, 10, 15, 20};
  int sets = 10, seed = 1, cbs_max_team = 3, random_nodes = 100;
  double budget = 1.0, spacing = 1.0;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::cerr << "multirobot_planning_bench: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--map")
      map_yaml = next();
    else if (a == "--teams")
      teams = parseList(next());
    else if (a == "--sets")
      sets = std::stoi(next());
    else if (a == "--seed")
      seed = std::stoi(next());
    else if (a == "--budget")
      budget = std::stod(next());
    else if (a == "--spacing")
      spacing = std::stod(next());
    else if (a == "--cbs-max-team")
      cbs_max_team = std::stoi(next());
    else if (a == "--random-nodes")
      random_nodes = std::stoi(next());
    else {
      std::cerr << "usage: multirobot_planning_bench [--map M.yaml] [--teams 2,5,10] [--sets N] [--seed S] "
                   "[--budget s] [--spacing m] [--cbs-max-team n] [--random-nodes n]\n";
      return 2;
    }
  }
  std::mt19937 rng(seed);
  std::vector<TagGraph> graphs;
  for (int k = 0; k < 3; ++k) graphs.push_back(randomGraph(random_nodes, 0.3, rng));
  if (!map_yaml.empty()) {
    try {
      graphs.push_back(mapGraph(map_yaml, spacing, rng));
    } catch (const std::exception& e) {
      std::cerr << "multirobot_planning_bench: " << e.what() << "\n";
      return 1;
    }
  }
  for (auto& tg : graphs) {
    if (tg.name.rfind("random", 0) == 0) tg.name += "_" + std::to_string(&tg - &graphs[0]);
    for (int team : teams) {
      const int n_goals = 2 * team;
      if (team + n_goals > tg.graph.size()) continue;
      struct Stat {
        double cost = 0.0, time = 0.0, max_time = 0.0;
        int conflicts = 0, deadlocks = 0, finite = 0, best = 0, fewest_conflicts = 0;
      };
      std::map<std::string, Stat> stat;
      double ratio_sum = 0.0;
      int ratio_n = 0, cbs_incomplete = 0;
      for (int s = 0; s < sets; ++s) {
        std::vector<int> vertices(tg.graph.size());
        std::iota(vertices.begin(), vertices.end(), 0);
        std::shuffle(vertices.begin(), vertices.end(), rng);
        PlanningProblem p;
        p.starts.assign(vertices.begin(), vertices.begin() + team);
        p.goals.assign(vertices.begin() + team, vertices.begin() + team + n_goals);
        std::map<std::string, PlanEvaluation> results;
        for (Solver solver : {Solver::GREEDY, Solver::ASSIGNMENT_GA, Solver::SEQUENTIAL_GA}) {
          PlannerOptions o;
          o.solver = solver;
          o.time_limit_s = budget;
          o.seed = static_cast<uint32_t>(seed * 1000 + s);
          const auto t0 = std::chrono::steady_clock::now();
          const auto r = MultiRobotPlanner(tg.graph, o).plan(p);
          const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          auto& st = stat[solverName(solver)];
          st.time += dt;
          st.max_time = std::max(st.max_time, dt);
          st.conflicts += r.evaluation.conflicts;
          if (r.evaluation.deadlock()) ++st.deadlocks;
          results[solverName(solver)] = r.evaluation;
        }
        // Each solver's mean c(P) over its own deadlock-free plans; per set, is the sequential GA's c(P) (infinite
        // with a deadlock) the lowest of the three, and does it have the fewest conflicts?
        double lowest = kInfinity;
        int fewest = 1 << 30;
        for (const auto& [name, e] : results) {
          lowest = std::min(lowest, e.cost);
          fewest = std::min(fewest, e.conflicts);
          if (!e.deadlock()) {
            stat[name].cost += e.cost;
            ++stat[name].finite;
          }
        }
        for (const auto& [name, e] : results) {
          if (e.cost <= lowest * (1.0 + 1e-9) || (std::isinf(lowest) && std::isinf(e.cost))) ++stat[name].best;
          if (e.conflicts == fewest) ++stat[name].fewest_conflicts;
        }
        if (team <= cbs_max_team) {
          const auto ref = optimalReference(tg.graph, p, 20000);
          if (!ref.complete) ++cbs_incomplete;
          if (std::isfinite(ref.cost) && !results["sequential_ga"].deadlock()) {
            ratio_sum += results["sequential_ga"].cost / ref.cost;
            ++ratio_n;
          }
        }
      }
      std::printf(
          "{\"graph\": \"%s\", \"vertices\": %d, \"edges\": %d, \"team\": %d, \"goals\": %d, \"sets\": %d, "
          "\"budget_s\": %.2f",
          tg.name.c_str(), tg.graph.size(), tg.graph.edgeCount(), team, n_goals, sets, budget);
      for (const auto& [name, st] : stat)
        std::printf(
            ", \"%s\": {\"mean_cost\": %.4f, \"deadlock_free_sets\": %d, \"lowest_cost_sets\": %d, "
            "\"fewest_conflict_sets\": %d, \"conflicts\": %d, \"deadlocks\": %d, \"mean_time_s\": %.4f, "
            "\"max_time_s\": %.4f}",
            name.c_str(), st.finite ? st.cost / st.finite : 0.0, st.finite, st.best, st.fewest_conflicts, st.conflicts,
            st.deadlocks, st.time / sets, st.max_time);
      if (team <= cbs_max_team)
        std::printf(", \"optimal_ratio\": %.4f, \"optimal_sets\": %d, \"optimal_incomplete\": %d",
                    ratio_n ? ratio_sum / ratio_n : 0.0, ratio_n, cbs_incomplete);
      std::printf("}\n");
      std::fflush(stdout);
    }
  }
  return 0;
}
