#include "rescue_mapping/global_elevation.h"

#include <algorithm>
#include <cmath>

namespace rescue_mapping {

ElevationPatch cutPatch(const ElevationMap& map, const std::vector<uint32_t>& cells, const std::string& anchor,
                        const Eigen::Vector3d& anchor_pose) {
  ElevationPatch p;
  p.anchor = anchor;
  p.anchor_pose = anchor_pose;
  p.cell_size = map.cellSize();
  const double c = std::cos(anchor_pose.z()), s = std::sin(anchor_pose.z());
  for (uint32_t k : cells) {
    int i, j;
    ElevationMap::cellOfIndex(k, map.cells(), &i, &j);
    if (!map.inside(i, j) || !map.cell(i, j).known()) continue;
    const Eigen::Vector2d w = map.cellCenter(i, j) - anchor_pose.head<2>();
    p.cells.push_back({static_cast<float>(c * w.x() + s * w.y()), static_cast<float>(-s * w.x() + c * w.y()),
                       map.cell(i, j).height, static_cast<float>(map.inflatedVariance(i, j))});
  }
  return p;
}

ElevationMap mergePatches(const std::vector<ElevationPatch>& patches,
                          const std::map<std::string, Eigen::Vector3d>& anchors, const ElevationMapOptions& options,
                          GlobalElevationStats* stats, int max_cells) {
  GlobalElevationStats st;
  st.patches = patches.size();
  // Where every cell goes, then a map that holds them all.
  struct Placed {
    double x, y;
    float h, var;
  };
  std::vector<Placed> all;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& p : patches) {
    auto a = anchors.find(p.anchor);
    if (a == anchors.end() || !a->second.allFinite()) {
      ++st.missing_anchor;
      continue;
    }
    ++st.placed;
    const double c = std::cos(a->second.z()), s = std::sin(a->second.z());
    for (const auto& q : p.cells) {
      const double x = a->second.x() + c * q.x - s * q.y, y = a->second.y() + s * q.x + c * q.y;
      all.push_back({x, y, q.height, q.variance});
      lo = lo.cwiseMin(Eigen::Vector2d(x, y));
      hi = hi.cwiseMax(Eigen::Vector2d(x, y));
    }
  }
  ElevationMapOptions o = options;
  if (all.empty()) {
    o.cells = 3;
    if (stats) *stats = st;
    return ElevationMap(o);
  }
  const double side = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  o.cells = std::min(max_cells, static_cast<int>(std::ceil(side / o.cell_size)) + 4);
  o.variance_per_meter = o.variance_per_radian = 0.0;  // the patches' variances are already those of the cut
  ElevationMap m(o, 0.5 * (lo + hi));
  for (const auto& q : all) {
    int i, j;
    if (!m.cellOf(q.x, q.y, &i, &j)) continue;
    m.updateCell(i, j, q.h, q.var);
  }
  // Rotated patches leave single-cell holes on the new lattice: the smoothed layer fills them.
  m.smoothAll();
  for (int j = 0; j < m.cells(); ++j)
    for (int i = 0; i < m.cells(); ++i) st.cells += m.cell(i, j).known();
  if (stats) *stats = st;
  return m;
}

}  // namespace rescue_mapping
