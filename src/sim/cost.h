// Time cost of an action: travel from the agent's cell to the action's cell at constant speed,
// plus a fixed sensing time.
#pragma once

#include "sim/grid.h"

namespace cdas {

struct CostModel {
  double cell_size_m = 1.0;
  double speed_mps = 1.0;
  double sensing_s = 0.0;

  double travel_s(const Grid& grid, int from_cell, int to_cell) const {
    return grid.distance(from_cell, to_cell) * cell_size_m / speed_mps;
  }
  double action_s(const Grid& grid, int from_cell, int to_cell) const {
    return travel_s(grid, from_cell, to_cell) + sensing_s;
  }
};

}  // namespace cdas
