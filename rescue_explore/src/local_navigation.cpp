#include "rescue_explore/local_navigation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>

namespace rescue_explore {

bool PlanningGrid::cellOf(const Eigen::Vector2d& p, int* i, int* j) const {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
  const double fi = std::floor((p.x() - origin.x()) / resolution), fj = std::floor((p.y() - origin.y()) / resolution);
  if (fi < 0 || fj < 0 || fi >= width || fj >= height) return false;
  *i = static_cast<int>(fi);
  *j = static_cast<int>(fj);
  return true;
}

Eigen::Vector2d PlanningGrid::center(int i, int j) const {
  return origin + Eigen::Vector2d((i + 0.5) * resolution, (j + 0.5) * resolution);
}

double PlanningGrid::occupancy(int i, int j, double unknown_probability) const {
  const int8_t v = value(i, j);
  return v < 0 ? unknown_probability : std::min(100, static_cast<int>(v)) / 100.0;
}

GridPath planGridPath(const PlanningGrid& grid, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                      const std::vector<Eigen::Vector2d>& teammates, const GridPathOptions& o) {
  GridPath out;
  if (!grid.valid()) {
    out.reason = "the planning grid is empty or malformed";
    return out;
  }
  int si, sj, gi, gj;
  if (!grid.cellOf(start, &si, &sj)) {
    out.reason = "the start lies outside the grid";
    return out;
  }
  if (!grid.cellOf(goal, &gi, &gj)) {
    out.reason = "the goal lies outside the grid";
    return out;
  }
  if (grid.occupancy(gi, gj, o.unknown_occupancy) >= o.occ_block && !(gi == si && gj == sj)) {
    out.reason = "the goal cell is blocked";
    return out;
  }
  const int w = grid.width, n = grid.width * grid.height;
  const double res = grid.resolution;
  // Teammate cost per cell, once.
  std::vector<float> extra;
  if (!teammates.empty() && o.teammate_cost > 0.0) {
    extra.assign(n, 0.0f);
    const int r = static_cast<int>(std::ceil(o.teammate_radius / res));
    for (const auto& t : teammates) {
      int ti, tj;
      if (!std::isfinite(t.x()) || !std::isfinite(t.y())) continue;
      const double fi = std::floor((t.x() - grid.origin.x()) / res), fj = std::floor((t.y() - grid.origin.y()) / res);
      if (fi < -r || fj < -r || fi >= w + r || fj >= grid.height + r) continue;
      ti = static_cast<int>(fi);
      tj = static_cast<int>(fj);
      for (int j = std::max(0, tj - r); j <= std::min(grid.height - 1, tj + r); ++j)
        for (int i = std::max(0, ti - r); i <= std::min(w - 1, ti + r); ++i)
          if ((grid.center(i, j) - t).norm() <= o.teammate_radius) extra[size_t(j) * w + i] = o.teammate_cost;
    }
  }
  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<uint8_t> closed(n, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const Eigen::Vector2d goal_center = grid.center(gi, gj);
  auto h = [&](int i, int j) { return (grid.center(i, j) - goal_center).norm(); };
  const int s = sj * w + si, goal_index = gj * w + gi;
  g[s] = 0.0;
  open.push({h(si, sj), s});
  static const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const int c = open.top().second;
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    if (++out.expansions > o.max_expansions) {
      out.reason = "the search exceeded max_expansions";
      return out;
    }
    if (c == goal_index) break;
    const int ci = c % w, cj = c / w;
    for (int k = 0; k < 8; ++k) {
      const int ni = ci + di[k], nj = cj + dj[k];
      if (!grid.inside(ni, nj)) continue;
      const int nc = nj * w + ni;
      if (closed[nc]) continue;
      const double occ = grid.occupancy(ni, nj, o.unknown_occupancy);
      if (occ >= o.occ_block) continue;
      // A diagonal step must not cut the corner of a blocked cell.
      if (k >= 4 && (grid.occupancy(ci + di[k], cj, o.unknown_occupancy) >= o.occ_block ||
                     grid.occupancy(ci, cj + dj[k], o.unknown_occupancy) >= o.occ_block))
        continue;
      const double d = (k < 4 ? 1.0 : 2.0) * res;  // Manhattan distance between the centres
      const double ng = g[c] + d * (1.0 + o.alpha_occ * occ) + (extra.empty() ? 0.0 : extra[nc]);
      if (ng < g[nc]) {
        g[nc] = ng;
        parent[nc] = c;
        open.push({ng + h(ni, nj), nc});
      }
    }
  }
  if (!closed[goal_index]) {
    out.reason = "no path: the goal is not connected to the start through free cells";
    return out;
  }
  for (int c = goal_index; c != -1; c = parent[c]) out.cells.push_back({c % w, c / w});
  std::reverse(out.cells.begin(), out.cells.end());
  for (const auto& c : out.cells) {
    out.points.push_back(grid.center(c.i, c.j));
    if (out.points.size() > 1) out.length += (out.points.back() - out.points[out.points.size() - 2]).norm();
  }
  out.cost = g[goal_index];
  out.found = true;
  return out;
}

std::vector<Frontier> findFrontiers(const PlanningGrid& grid, const FrontierOptions& o) {
  std::vector<Frontier> out;
  if (!grid.valid()) return out;
  const int w = grid.width, hgt = grid.height;
  auto freeCell = [&](int i, int j) {
    return grid.inside(i, j) && !grid.unknown(i, j) && grid.occupancy(i, j) < o.free_threshold;
  };
  std::vector<uint8_t> frontier(size_t(w) * hgt, 0);
  for (int j = 0; j < hgt; ++j)
    for (int i = 0; i < w; ++i)
      if (grid.unknown(i, j) && (freeCell(i + 1, j) || freeCell(i - 1, j) || freeCell(i, j + 1) || freeCell(i, j - 1)))
        frontier[size_t(j) * w + i] = 1;
      else if (o.border_is_frontier && (i == 0 || j == 0 || i == w - 1 || j == hgt - 1) && freeCell(i, j))
        frontier[size_t(j) * w + i] = 1;
  std::vector<uint8_t> seen(frontier.size(), 0);
  for (int j = 0; j < hgt; ++j)
    for (int i = 0; i < w; ++i) {
      const size_t c = size_t(j) * w + i;
      if (!frontier[c] || seen[c]) continue;
      // Breadth first from this cell, so that consecutive cells are neighbours and a long cluster can be cut into
      // connected pieces.
      std::vector<Cell> cluster{{i, j}};
      seen[c] = 1;
      for (size_t head = 0; head < cluster.size(); ++head) {
        const Cell cur = cluster[head];
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int ni = cur.i + di, nj = cur.j + dj;
            if (!grid.inside(ni, nj)) continue;
            const size_t nc = size_t(nj) * w + ni;
            if (frontier[nc] && !seen[nc]) {
              seen[nc] = 1;
              cluster.push_back({ni, nj});
            }
          }
      }
      if (static_cast<int>(cluster.size()) < o.min_cluster_cells) continue;
      const size_t piece = static_cast<size_t>(std::max(o.min_cluster_cells, o.max_cluster_cells));
      const size_t pieces = (cluster.size() + piece - 1) / piece;
      for (size_t p = 0; p < pieces; ++p) {
        Frontier f;
        // Equal pieces (the last one is not a small remainder).
        const size_t begin = p * cluster.size() / pieces, end = (p + 1) * cluster.size() / pieces;
        f.cells.assign(cluster.begin() + begin, cluster.begin() + end);
        for (const auto& cell : f.cells) f.centroid += grid.center(cell.i, cell.j);
        f.centroid /= static_cast<double>(f.cells.size());
        double best = std::numeric_limits<double>::infinity();
        for (const auto& cell : f.cells) {
          const double d = (grid.center(cell.i, cell.j) - f.centroid).squaredNorm();
          if (d < best) {
            best = d;
            f.target = grid.center(cell.i, cell.j);
          }
        }
        out.push_back(std::move(f));
      }
    }
  return out;
}

double headingMembership(double delta) {
  const double a = std::fabs(std::remainder(delta, 2.0 * M_PI));
  return std::max(0.0, 1.0 - a / M_PI);
}

double visitedPoseTerm(const Eigen::Vector2d& location, const std::vector<VisitedPose>& visited, double min_distance) {
  double sum = 0.0;
  for (const auto& p : visited) sum += p.count / std::max((p.position - location).norm(), min_distance);
  return sum;
}

double frontierUtility(const Eigen::Vector3d& robot, const Eigen::Vector2d& frontier,
                       const std::vector<VisitedPose>& visited, const UtilityOptions& o) {
  const double phi = std::atan2(frontier.y() - robot.y(), frontier.x() - robot.x());
  return o.gamma1 * headingMembership(phi - robot.z()) - o.gamma2 * visitedPoseTerm(frontier, visited, o.min_distance);
}

ExplorationChoice chooseFrontier(const PlanningGrid& grid, const Eigen::Vector3d& robot,
                                 const std::vector<Frontier>& frontiers, const std::vector<VisitedPose>& visited,
                                 const std::vector<Eigen::Vector2d>& teammates, const UtilityOptions& utility,
                                 const GridPathOptions& path, const std::vector<double>* bonus) {
  ExplorationChoice out;
  if (frontiers.empty()) {
    out.reason = "no frontier left";
    return out;
  }
  std::vector<double> u(frontiers.size());
  for (size_t k = 0; k < frontiers.size(); ++k)
    u[k] = frontierUtility(robot, frontiers[k].target, visited, utility) +
           (bonus && k < bonus->size() ? (*bonus)[k] : 0.0);
  std::vector<int> order(frontiers.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return u[a] > u[b]; });
  for (int k : order) {
    ++out.tried;
    GridPath p = planGridPath(grid, robot.head<2>(), frontiers[k].target, teammates, path);
    if (p.found) {
      out.found = true;
      out.frontier = k;
      out.utility = u[k];
      out.path = std::move(p);
      return out;
    }
  }
  out.reason = "no frontier is reachable";
  return out;
}

}  // namespace rescue_explore
