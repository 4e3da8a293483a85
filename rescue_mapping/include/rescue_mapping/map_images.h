// Images of the maps for reports and operators (thesis Fig. 5.6): elevation heights and standard deviations as
// colour PNGs, occupancy grids as grey PNGs. OpenCV, kept out of the Eigen-only core.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "rescue_mapping/elevation_map.h"
#include "rescue_mapping/occupancy_grid.h"

namespace rescue_mapping {

// Height (raw or smoothed layer) in [h_min, h_max] m as a colour map; unknown cells black. Row 0 is the map's +y
// edge (north up, as map_server and rviz show it).
cv::Mat heightImage(const ElevationMap& map, bool smoothed, double h_min, double h_max);
// Standard deviation (inflated) in [0, sigma_max] m, dark = certain; unknown cells black.
cv::Mat sigmaImage(const ElevationMap& map, double sigma_max);
// 255 free, 0 occupied, 128 unexplored, row 0 at +y.
cv::Mat occupancyImage(const OccupancyGrid& grid);
bool writePng(const std::string& path, const cv::Mat& image, std::string* error);

}  // namespace rescue_mapping
