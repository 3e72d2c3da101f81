// The search area: rows x cols cells, flat index row*cols + col. A 1D search is a 1 x n grid.
#pragma once

#include <cmath>

namespace cdas {

struct Grid {
  int rows = 1;
  int cols = 16;

  int cells() const { return rows * cols; }
  int index(int row, int col) const { return row * cols + col; }
  int row(int cell) const { return cell / cols; }
  int col(int cell) const { return cell % cols; }
  bool contains(int row, int col) const { return row >= 0 && row < rows && col >= 0 && col < cols; }
  // Euclidean distance between cell centres, in cells.
  double distance(int a, int b) const {
    const double dr = row(a) - row(b);
    const double dc = col(a) - col(b);
    return std::sqrt(dr * dr + dc * dc);
  }
  // Manhattan distance between cells, in cells (for graph-attention biases).
  int manhattan(int a, int b) const { return std::abs(row(a) - row(b)) + std::abs(col(a) - col(b)); }
};

}  // namespace cdas
