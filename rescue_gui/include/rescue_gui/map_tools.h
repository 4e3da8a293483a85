// The map tools' arithmetic (IncidentCommander's Align map): Qt-free and ROS-free.
#pragma once

#include <Eigen/Core>

namespace rescue_gui {

// A robot's entry pose (x, y m, yaw rad; its map's anchor) after a drag from `from` to `to` (map, m): translated by
// to - from, or (rotate) turned about pivot by the angle from (from - pivot) to (to - pivot).
Eigen::Vector3d alignedStart(const Eigen::Vector3d& start, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             bool rotate, const Eigen::Vector2d& pivot);

}  // namespace rescue_gui
