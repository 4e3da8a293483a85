// Worlds built in code for the simulator's tests.
#pragma once

#include <cmath>

#include "rescue_sim/map.h"

namespace rescue_sim_test {

// A closed room of w x h metres at 5 cm with one-cell walls on its border.
inline rescue_sim::OccupancyMap room(double w, double h) {
  using rescue_sim::OccupancyMap;
  OccupancyMap m(static_cast<int>(std::lround(w / 0.05)), static_cast<int>(std::lround(h / 0.05)), 0.05, 0.0, 0.0);
  for (int i = 0; i < m.width(); ++i) {
    m.setCell(i, 0, OccupancyMap::OCCUPIED);
    m.setCell(i, m.height() - 1, OccupancyMap::OCCUPIED);
  }
  for (int j = 0; j < m.height(); ++j) {
    m.setCell(0, j, OccupancyMap::OCCUPIED);
    m.setCell(m.width() - 1, j, OccupancyMap::OCCUPIED);
  }
  return m;
}

}  // namespace rescue_sim_test
