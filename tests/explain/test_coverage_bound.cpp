// `cdas explain coverage-bound`: the best expected looks until a single noiseless target is seen.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "config/config.h"
#include "explain/coverage_bound.h"
#include "sim/actions.h"

using cdas::ActionTable;
using cdas::Config;
using cdas::ConfigError;
using cdas::CoverageBound;
using cdas::coverage_bound;
using cdas::Grid;

namespace {

// Brute force over every sequence of looks (no look that adds nothing): the expected looks until
// a uniformly placed target has been seen, minimised.
double brute_force_optimum(const ActionTable& t, std::vector<char>& seen, int outside) {
  if (outside == 0) return 0.0;
  double best = 1e300;
  for (int a = 0; a < t.size(); ++a) {
    std::vector<int> added;
    for (int c : t.cells(a))
      if (!seen[size_t(c)]) seen[size_t(c)] = 1, added.push_back(c);
    if (!added.empty()) {
      const int rest = outside - static_cast<int>(added.size());
      best = std::min(best, 1.0 + double(rest) / outside * brute_force_optimum(t, seen, rest));
    }
    for (int c : added) seen[size_t(c)] = 0;
  }
  return best;
}

}  // namespace

TEST(CoverageBound, OneByTheSixteenClosedForm) {
  // 3 cells per look: six looks, P(unseen before look j) = 1, 13/16, 10/16, 7/16, 4/16, 1/16
  const CoverageBound b = coverage_bound(Grid{1, 16}, 3);
  EXPECT_EQ(b.max_cells, 3);
  EXPECT_DOUBLE_EQ(b.lower_bound, 51.0 / 16.0);
  EXPECT_DOUBLE_EQ(b.greedy, 51.0 / 16.0);
  ASSERT_TRUE(b.optimum.has_value());
  EXPECT_NEAR(*b.optimum, 51.0 / 16.0, 1e-12);
  ASSERT_EQ(b.greedy_recovered.size(), 6u);
  EXPECT_DOUBLE_EQ(b.greedy_recovered.back(), 1.0);
}

TEST(CoverageBound, EightByEightBoundAndOrder) {
  const CoverageBound b = coverage_bound(Grid{8, 8}, 3);
  EXPECT_EQ(b.max_cells, 12);
  EXPECT_DOUBLE_EQ(b.lower_bound, 204.0 / 64.0);  // 1 + (52 + 40 + 28 + 16 + 4) / 64
  EXPECT_GE(b.greedy, b.lower_bound);
  EXPECT_FALSE(b.optimum.has_value());  // 2^64 seen-sets: no exact optimum
  for (size_t i = 1; i < b.greedy_recovered.size(); ++i) EXPECT_GT(b.greedy_recovered[i], b.greedy_recovered[i - 1]);
  EXPECT_DOUBLE_EQ(b.greedy_recovered.back(), 1.0);
}

TEST(CoverageBound, DynamicProgrammeEqualsBruteForce) {
  for (auto [rows, cols, depth] : {std::tuple{1, 7, 3}, std::tuple{2, 3, 1}, std::tuple{2, 4, 2}}) {
    const Grid g{rows, cols};
    const ActionTable t(g, depth);
    std::vector<char> seen(size_t(g.cells()), 0);
    const CoverageBound b = coverage_bound(g, depth);
    ASSERT_TRUE(b.optimum.has_value());
    EXPECT_NEAR(*b.optimum, brute_force_optimum(t, seen, g.cells()), 1e-12) << rows << "x" << cols;
    EXPECT_LE(b.lower_bound, *b.optimum + 1e-12);
    EXPECT_LE(*b.optimum, b.greedy + 1e-12);
  }
}

TEST(CoverageBound, ConfigsOutsideItsCaseAreRefused) {
  Config c;
  c.targets.k = 2;
  try {
    coverage_bound(c);
    FAIL() << "k = 2 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("targets.k"), std::string::npos) << e.what();
  }
  c.targets.k = 1;
  c.recovery.rule = "relative";
  EXPECT_THROW(coverage_bound(c), ConfigError);
}
