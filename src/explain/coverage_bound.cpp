#include "explain/coverage_bound.h"

#include <algorithm>
#include <cstdint>

#include "sim/actions.h"

namespace cdas {

CoverageBound coverage_bound(const Grid& grid, int fov_depth, int exact_max_cells) {
  const ActionTable table(grid, fov_depth);
  CoverageBound b;
  b.cells = grid.cells();
  b.actions = table.size();
  b.max_cells = table.max_cells();
  const int n = b.cells, m = b.max_cells;
  for (int j = 0; static_cast<int64_t>(j) * m < n; ++j) b.lower_bound += 1.0 - static_cast<double>(j) * m / n;

  std::vector<char> seen(static_cast<size_t>(n), 0);
  int covered = 0;
  while (covered < n) {
    b.greedy += 1.0 - static_cast<double>(covered) / n;
    int best = -1, best_new = 0;
    for (int a = 0; a < table.size(); ++a) {
      int fresh = 0;
      for (int c : table.cells(a)) fresh += seen[static_cast<size_t>(c)] ? 0 : 1;
      if (fresh > best_new) best_new = fresh, best = a;
    }
    if (best < 0) break;  // cells no action sees (none on the grids the simulator builds)
    for (int c : table.cells(best))
      if (!seen[static_cast<size_t>(c)]) seen[static_cast<size_t>(c)] = 1, ++covered;
    b.greedy_recovered.push_back(static_cast<double>(covered) / n);
  }

  if (n <= std::min(exact_max_cells, 24)) {  // 2^24 doubles = 128 MiB at most
    // V(S) = expected further looks when the target is not in the seen set S:
    // V(S) = min_a 1 + P(target outside S u A | outside S) V(S u A), V(all) = 0.
    std::vector<uint32_t> masks;
    for (int a = 0; a < table.size(); ++a) {
      uint32_t mask = 0;
      for (int c : table.cells(a)) mask |= 1u << c;
      masks.push_back(mask);
    }
    const uint32_t full = (1u << n) - 1;
    std::vector<double> value(static_cast<size_t>(full) + 1, 0.0);
    for (int64_t s = static_cast<int64_t>(full) - 1; s >= 0; --s) {
      const auto S = static_cast<uint32_t>(s);
      const int outside = n - __builtin_popcount(S);
      double best = 1e300;
      for (uint32_t A : masks) {
        const uint32_t T = S | A;
        if (T == S) continue;
        const int still_outside = n - __builtin_popcount(T);
        best = std::min(best, 1.0 + static_cast<double>(still_outside) / outside * value[T]);
      }
      value[S] = best;
    }
    b.optimum = value[0];
  }
  return b;
}

CoverageBound coverage_bound(const Config& config) {
  if (config.targets.k != 1)
    throw ConfigError(config.source + ": key 'targets.k': the coverage bound is for one target, got " +
                      std::to_string(config.targets.k));
  if (config.recovery.rule != "probability")
    throw ConfigError(config.source + ": key 'recovery.rule': the coverage bound needs 'probability' (under '" +
                      config.recovery.rule + "' the last unseen cell can be claimed without a look), got '" +
                      config.recovery.rule + "'");
  return coverage_bound(Grid{config.grid.rows, config.grid.cols}, config.sensing.fov_depth);
}

}  // namespace cdas
