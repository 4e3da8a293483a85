// When a robot releases an RFID tag (thesis 4.5.1 and 6.2.1, SPEC.md §5.3): keep one tag per `tag_spacing`, and
// prefer narrow passages (doorways, corridors) that later robots will likely pass. ROS-free.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_explore/local_navigation.h"

namespace rescue_explore {

struct DeploymentOptions {
  double tag_spacing = 1.0;          // m, release when no known tag lies closer (thesis: one tag per metre)
  double narrow_width = 1.2;         // m, a passage narrower than this is narrow
  double narrow_spacing = 0.6;       // m, in a narrow passage release when no tag lies closer than this
  double occupied_threshold = 0.65;  // occupancy at which a cell counts as an obstacle for the width
  double max_probe = 3.0;            // m, search for obstacles this far to each side
};

struct FreeWidth {
  double width = 0.0;  // m between the nearest obstacles left and right (infinite if a side has none in reach)
  double left = 0.0;   // m from the robot centre to the left obstacle (infinite if none)
  double right = 0.0;  // m to the right obstacle
  bool known = false;  // false if the robot is outside the grid
};

// The free width on the line through the robot's centre orthogonal to its heading (robot = x, y, theta), sampled
// at the grid's resolution; never-observed cells are not obstacles.
FreeWidth freeWidth(const PlanningGrid& grid, const Eigen::Vector3d& robot, const DeploymentOptions& options);

struct DeploymentDecision {
  bool deploy = false;
  std::string reason;        // why (or why not): "spacing", "narrow passage", "a tag 0.4 m away", "no tags left"
  double nearest_tag = 0.0;  // m, infinite if none known
};

// known_tags: positions (map coordinates) of every tag the robot knows (its local RFID set and the topological map).
DeploymentDecision decideDeployment(const Eigen::Vector2d& robot, const std::vector<Eigen::Vector2d>& known_tags,
                                    const FreeWidth& width, int tags_left, const DeploymentOptions& options);

}  // namespace rescue_explore
