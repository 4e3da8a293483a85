// Worlds built in code for the simulator's tests.
#pragma once

#include <cmath>

#include "rescue_sim/map.h"

namespace rescue_sim_test {

// A closed room of w x h metres at 5 cm with one-cell walls on its border.
inline rescue_sim::OccupancyMap room(double w, double h) { return rescue_sim::OccupancyMap::walledRoom(w, h, 0.05); }

}  // namespace rescue_sim_test
