#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "rescue_sim/simulator.h"

namespace rescue_sim {

std::vector<float> clearanceField(const OccupancyMap& map) {
  const int w = map.width(), h = map.height();
  cv::Mat free(h, w, CV_8U);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) free.at<uint8_t>(j, i) = map.solidCell(i, j) ? 0 : 255;
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  std::vector<float> out(static_cast<size_t>(w) * h);
  // Distance from a cell centre to the nearest solid cell's edge (half a cell less than centre to centre).
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      out[static_cast<size_t>(j) * w + i] =
          std::max(0.0f, (dist.at<float>(j, i) - 0.5f) * static_cast<float>(map.resolution()));
  return out;
}

PathPlanner::PathPlanner(const OccupancyMap& map, double clearance) : map_(map), clearance_(clearance) {
  const std::vector<float> field = clearanceField(map);
  blocked_.resize(field.size());
  for (size_t k = 0; k < field.size(); ++k) blocked_[k] = field[k] < clearance ? 1 : 0;
}

std::vector<std::pair<double, double>> PathPlanner::plan(double x0, double y0, double x1, double y1) const {
  const OccupancyMap& map = map_;
  const int w = map.width(), h = map.height();
  std::vector<uint8_t> blocked = blocked_;
  const int si = map.cellX(x0), sj = map.cellY(y0), gi = map.cellX(x1), gj = map.cellY(y1);
  if (!map.inside(si, sj) || !map.inside(gi, gj)) return {};
  // The agent is where it is: free every non-solid cell within the clearance around the start, so that an agent
  // pushed close to an obstacle can still plan its way out.
  const int r = static_cast<int>(std::ceil(clearance_ / map.resolution())) + 1;
  for (int dj = -r; dj <= r; ++dj)
    for (int di = -r; di <= r; ++di) {
      const int i = si + di, j = sj + dj;
      if (di * di + dj * dj <= r * r && map.inside(i, j) && !map.solidCell(i, j)) blocked[j * w + i] = 0;
    }
  if (blocked[gj * w + gi]) return {};
  std::vector<float> cost(static_cast<size_t>(w) * h, INFINITY);
  std::vector<int> parent(static_cast<size_t>(w) * h, -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int start = sj * w + si, goal = gj * w + gi;
  cost[start] = 0.f;
  open.emplace(0.f, start);
  const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float dc[8] = {1, 1, 1, 1, 1.41421356f, 1.41421356f, 1.41421356f, 1.41421356f};
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    if (c == goal) break;
    const int ci = c % w, cj = c / w;
    const float g = cost[c];
    if (f - std::hypot(float(ci - gi), float(cj - gj)) > g + 1e-3f) continue;  // stale entry
    for (int k = 0; k < 8; ++k) {
      const int ni = ci + di[k], nj = cj + dj[k];
      if (ni < 0 || nj < 0 || ni >= w || nj >= h) continue;
      const int n = nj * w + ni;
      if (blocked[n]) continue;
      if (k >= 4 && (blocked[cj * w + ni] || blocked[nj * w + ci])) continue;  // no corner cutting
      const float ng = g + dc[k];
      if (ng < cost[n]) {
        cost[n] = ng;
        parent[n] = c;
        open.emplace(ng + std::hypot(float(ni - gi), float(nj - gj)), n);
      }
    }
  }
  if (parent[goal] < 0 && goal != start) return {};
  std::vector<int> cells;
  for (int c = goal; c != -1; c = parent[c]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());
  // String pulling: from each kept cell, go on along the path while the straight line stays free on the inflated map.
  auto free_line = [&](int a, int b) {
    const int ai = a % w, aj = a / w, bi = b % w, bj = b / w;
    const int n = 2 * std::max(std::abs(bi - ai), std::abs(bj - aj)) + 1;
    for (int k = 0; k <= n; ++k) {
      const double f = static_cast<double>(k) / n;
      const int i = static_cast<int>(std::lround(ai + f * (bi - ai))),
                j = static_cast<int>(std::lround(aj + f * (bj - aj)));
      if (blocked[j * w + i]) return false;
    }
    return true;
  };
  auto centre = [&](int c) {
    return std::make_pair(map.originX() + (c % w + 0.5) * map.resolution(),
                          map.originY() + (c / w + 0.5) * map.resolution());
  };
  std::vector<std::pair<double, double>> out;
  size_t anchor = 0;
  while (anchor + 1 < cells.size()) {
    size_t next = anchor + 1;
    while (next + 1 < cells.size() && free_line(cells[anchor], cells[next + 1])) ++next;
    if (next + 1 < cells.size()) out.push_back(centre(cells[next]));
    anchor = next;
  }
  out.emplace_back(x1, y1);
  return out;
}

std::vector<std::pair<double, double>> planPath(const OccupancyMap& map, double clearance, double x0, double y0,
                                                double x1, double y1) {
  return PathPlanner(map, clearance).plan(x0, y0, x1, y1);
}

}  // namespace rescue_sim
