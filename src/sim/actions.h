// Sensing actions: an agent at a cell looks in one of four directions and senses the NATS
// 90-degree wedge in front of it (2, 4, 6, ... cells at depths 1, 2, 3, ...; offset by half a
// cell). Off-grid cells are dropped; actions that face straight off the grid do not exist.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/grid.h"

namespace cdas {

// Direction of view: 0 = +row, 1 = +col, 2 = -row, 3 = -col.
enum Direction : int { kPlusRow = 0, kPlusCol = 1, kMinusRow = 2, kMinusCol = 3 };

struct SensingAction {
  int cell = 0;  // where the agent stands while sensing
  int dir = 0;   // Direction
};

// A read-only view of one action's sensed cells.
struct CellSpan {
  const int* ptr = nullptr;
  int size = 0;
  const int* begin() const { return ptr; }
  const int* end() const { return ptr + size; }
  int operator[](int i) const { return ptr[i]; }
};

// Every valid action of a grid, with stable ids: ordered by cell, then by direction 0..3.
// Cell lists are stored once, contiguously (CSR), so scoring an action touches no allocation.
class ActionTable {
 public:
  ActionTable(const Grid& grid, int fov_depth);

  const Grid& grid() const { return grid_; }
  int fov_depth() const { return depth_; }
  int size() const { return static_cast<int>(actions_.size()); }
  const SensingAction& action(int id) const { return actions_[static_cast<size_t>(id)]; }
  CellSpan cells(int id) const {
    return {cells_.data() + offsets_[static_cast<size_t>(id)],
            offsets_[static_cast<size_t>(id) + 1] - offsets_[static_cast<size_t>(id)]};
  }
  // Action id for (cell, dir), or -1 when that action does not exist.
  int id_of(int cell, int dir) const { return lookup_[static_cast<size_t>(cell) * 4 + static_cast<size_t>(dir)]; }
  // The {0,1} mask of sensed cells, length rows*cols.
  std::vector<float> mask(int id) const;
  int max_cells() const { return max_cells_; }
  // The cell offsets (drow, dcol) of the unclipped wedge for a direction, nearest depth first.
  static std::vector<std::pair<int, int>> wedge_offsets(int dir, int depth);
  std::string describe(int id) const;  // "(row 3, col 4, dir +col)"

 private:
  Grid grid_;
  int depth_;
  std::vector<SensingAction> actions_;
  std::vector<int> offsets_;
  std::vector<int> cells_;
  std::vector<int> lookup_;
  int max_cells_ = 0;
};

const char* direction_name(int dir);

}  // namespace cdas
