// `cdas explain coverage-bound`: the fewest measurements any policy can need, in expectation, to
// recover a single target placed uniformly on the grid. With recovery.rule: probability a cell's
// p_i moves only with its own observations, so the target is recovered no earlier than the first
// look whose wedge contains it (and, at small sigma, exactly then: one look moves its log-odds by
// about 1 / (2 sigma^2)). The expected measurements to recovery of a sequence of looks is then
// sum_j P(the target is outside the first j looks): a coverage-ordering problem, independent of
// the policy's model, its data and its travel.
#pragma once

#include <optional>
#include <vector>

#include "config/config.h"
#include "sim/grid.h"

namespace cdas {

struct CoverageBound {
  int cells = 0, actions = 0, max_cells = 0;  // grid cells, sensing actions, most cells one look sees
  // sum_j max(0, 1 - j m / n): no look sees more than m new cells (any grid).
  double lower_bound = 0;
  // The order that always takes the look with the most unseen cells (the first such action id on
  // ties); from a uniform prior the Gaussian EIG scores exactly the unseen cells of a look.
  double greedy = 0;
  std::vector<double> greedy_recovered;  // P(recovered after T looks), T = 1.. until 1
  // The exact optimum over all sequences (dynamic programming over the set of seen cells), for
  // grids of at most `exact_max_cells` cells; 1 x 16 has 65,536 sets.
  std::optional<double> optimum;
};

CoverageBound coverage_bound(const Grid& grid, int fov_depth, int exact_max_cells = 20);

// The bound for a config's grid and sensing; throws ConfigError when the config is not the case it
// covers (targets.k = 1, recovery.rule: probability).
CoverageBound coverage_bound(const Config& config);

}  // namespace cdas
