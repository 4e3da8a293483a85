// A globally consistent elevation map (the thesis's future work, 5.6 and 9.2): the robot's local elevation map is
// cut into patches, each anchored to the RFID-graph vertex (tag read) the robot had last passed when it mapped those
// cells, in that vertex's frame. When the station corrects the graph, every patch is moved rigidly with its anchor
// and all are merged into one map by the same cell rules as the local map (the highest surface wins beyond the
// gate, agreeing heights are fused). Heights are kept: the RFID graph is planar. ROS-free: Eigen only.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rescue_mapping/elevation_map.h"

namespace rescue_mapping {

struct ElevationPatch {
  std::string anchor;  // RFID graph vertex the patch hangs on (e.g. the tag UID of the read)
  Eigen::Vector3d anchor_pose = Eigen::Vector3d::Zero();  // (x, y, yaw) of the anchor in the local map's frame
  double cell_size = 0.05;                                // m
  struct Cell {
    float x, y;      // m, in the anchor's frame
    float height;    // m
    float variance;  // m^2 (inflated to the time of the cut)
  };
  std::vector<Cell> cells;
};

// The given cells of the local map (indices, e.g. ElevationMap::takeTouched()) as a patch in the anchor's frame.
ElevationPatch cutPatch(const ElevationMap& map, const std::vector<uint32_t>& cells, const std::string& anchor,
                        const Eigen::Vector3d& anchor_pose);

struct GlobalElevationStats {
  size_t patches = 0, placed = 0, missing_anchor = 0, cells = 0;
};

// Places every patch at its anchor's pose in `anchors` (corrected by the RFID graph; a patch whose anchor is not
// there is left out and counted) and merges them into a map covering them all with `options` (cells is ignored:
// the map is sized to the patches, at most max_cells per side).
ElevationMap mergePatches(const std::vector<ElevationPatch>& patches,
                          const std::map<std::string, Eigen::Vector3d>& anchors, const ElevationMapOptions& options,
                          GlobalElevationStats* stats = nullptr, int max_cells = 2000);

}  // namespace rescue_mapping
