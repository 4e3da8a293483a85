#include "rescue_explore/deployment.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace rescue_explore {

FreeWidth freeWidth(const PlanningGrid& grid, const Eigen::Vector3d& robot, const DeploymentOptions& o) {
  FreeWidth w;
  int i0, j0;
  if (!grid.valid() || !grid.cellOf(robot.head<2>(), &i0, &j0)) return w;
  w.known = true;
  const Eigen::Vector2d left_dir(-std::sin(robot.z()), std::cos(robot.z()));
  auto probe = [&](const Eigen::Vector2d& dir) {
    const double step = 0.5 * grid.resolution;
    for (double s = step; s <= o.max_probe; s += step) {
      int i, j;
      if (!grid.cellOf(robot.head<2>() + s * dir, &i, &j)) break;
      if (!grid.unknown(i, j) && grid.occupancy(i, j) >= o.occupied_threshold) return s;
    }
    return std::numeric_limits<double>::infinity();
  };
  w.left = probe(left_dir);
  w.right = probe(-left_dir);
  w.width = w.left + w.right;
  return w;
}

DeploymentDecision decideDeployment(const Eigen::Vector2d& robot, const std::vector<Eigen::Vector2d>& known_tags,
                                    const FreeWidth& width, int tags_left, const DeploymentOptions& o) {
  DeploymentDecision d;
  d.nearest_tag = std::numeric_limits<double>::infinity();
  for (const auto& t : known_tags)
    if (t.allFinite()) d.nearest_tag = std::min(d.nearest_tag, (t - robot).norm());
  std::ostringstream why;
  why.precision(2);
  if (tags_left <= 0) {
    d.reason = "no tags left";
    return d;
  }
  if (d.nearest_tag > o.tag_spacing) {
    d.deploy = true;
    d.reason = "spacing";
    return d;
  }
  if (width.known && width.width < o.narrow_width && d.nearest_tag > o.narrow_spacing) {
    d.deploy = true;
    why << std::fixed << "narrow passage (" << width.width << " m)";
    d.reason = why.str();
    return d;
  }
  why << std::fixed << "a tag " << d.nearest_tag << " m away";
  d.reason = why.str();
  return d;
}

}  // namespace rescue_explore
