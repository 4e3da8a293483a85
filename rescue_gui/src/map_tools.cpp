#include "rescue_gui/map_tools.h"

#include <cmath>

namespace rescue_gui {

Eigen::Vector3d alignedStart(const Eigen::Vector3d& start, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             bool rotate, const Eigen::Vector2d& pivot) {
  if (!rotate) return Eigen::Vector3d(start.x() + to.x() - from.x(), start.y() + to.y() - from.y(), start.z());
  const Eigen::Vector2d a = from - pivot, b = to - pivot;
  const double angle = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Vector2d p = start.head<2>() - pivot;
  return Eigen::Vector3d(pivot.x() + c * p.x() - s * p.y(), pivot.y() + s * p.x() + c * p.y(),
                         std::remainder(start.z() + angle, 2.0 * M_PI));
}

}  // namespace rescue_gui
