#include "sim/actions.h"

#include "core/limits.h"

#include <algorithm>
#include <stdexcept>

namespace cdas {

const char* direction_name(int dir) {
  static const char* names[] = {"+row", "+col", "-row", "-col"};
  return (dir >= 0 && dir < 4) ? names[dir] : "?";
}

std::vector<std::pair<int, int>> ActionTable::wedge_offsets(int dir, int depth) {
  // NATS layout for dir 0 as (dl, dh) = (column offset, row offset): at depth j, dh = j and
  // dl in {-j .. j-1}. Each further direction turns it 90 degrees: (dl, dh) -> (dh, -dl).
  std::vector<std::pair<int, int>> out;
  for (int j = 1; j <= depth; ++j) {
    for (int dl0 = -j; dl0 <= j - 1; ++dl0) {
      int dl = dl0, dh = j;
      for (int r = 0; r < dir; ++r) {
        const int ndl = dh, ndh = -dl;
        dl = ndl;
        dh = ndh;
      }
      out.emplace_back(dh, dl);  // (drow, dcol)
    }
  }
  return out;
}

ActionTable::ActionTable(const Grid& grid, int fov_depth) : grid_(grid), depth_(fov_depth) {
  if (grid.rows < 1 || grid.cols < 1) throw std::invalid_argument("ActionTable: grid must have at least one cell");
  if (fov_depth < 1) throw std::invalid_argument("ActionTable: fov_depth must be at least 1");
  // Four wedges per cell, of at most fov_depth * (fov_depth + 1) cells each, as 4-byte ids.
  check_memory(4.0 * 4.0 * static_cast<double>(grid.cells()) * fov_depth * (fov_depth + 1),
               "the action table of a " + std::to_string(grid.rows) + "x" + std::to_string(grid.cols) +
                   " grid with sensing.fov_depth " + std::to_string(fov_depth),
               "a smaller grid or sensing.fov_depth");
  std::vector<std::vector<std::pair<int, int>>> wedges(4);
  for (int d = 0; d < 4; ++d) wedges[static_cast<size_t>(d)] = wedge_offsets(d, fov_depth);
  lookup_.assign(static_cast<size_t>(grid.cells()) * 4, -1);
  offsets_.push_back(0);
  for (int cell = 0; cell < grid.cells(); ++cell) {
    const int r = grid.row(cell), c = grid.col(cell);
    for (int d = 0; d < 4; ++d) {
      // Facing straight off the grid from a border cell: the action does not exist.
      const bool off = (d == kPlusRow && r == grid.rows - 1) || (d == kMinusRow && r == 0) ||
                       (d == kPlusCol && c == grid.cols - 1) || (d == kMinusCol && c == 0);
      if (off) continue;
      std::vector<int> sensed;
      for (auto [dr, dc] : wedges[static_cast<size_t>(d)])
        if (grid.contains(r + dr, c + dc)) sensed.push_back(grid.index(r + dr, c + dc));
      if (sensed.empty()) continue;
      lookup_[static_cast<size_t>(cell) * 4 + static_cast<size_t>(d)] = static_cast<int>(actions_.size());
      actions_.push_back({cell, d});
      cells_.insert(cells_.end(), sensed.begin(), sensed.end());
      offsets_.push_back(static_cast<int>(cells_.size()));
      max_cells_ = std::max(max_cells_, static_cast<int>(sensed.size()));
    }
  }
}

std::vector<float> ActionTable::mask(int id) const {
  std::vector<float> m(static_cast<size_t>(grid_.cells()), 0.0f);
  for (int c : cells(id)) m[static_cast<size_t>(c)] = 1.0f;
  return m;
}

std::string ActionTable::describe(int id) const {
  const auto& a = action(id);
  return "(row " + std::to_string(grid_.row(a.cell)) + ", col " + std::to_string(grid_.col(a.cell)) + ", dir " +
         direction_name(a.dir) + ")";
}

}  // namespace cdas
