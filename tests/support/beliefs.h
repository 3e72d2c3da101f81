// A belief after `looks` noisy looks at random cells of a grid with one target at `target`, and an
// 8x8 agent view built on one.
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "sim/actions.h"
#include "sim/belief.h"
#include "sim/cost.h"
#include "sim/policy.h"

namespace cdas::test_util {

inline KalmanBelief observed_belief(int n, double sigma, std::uint64_t seed, int looks, int target) {
  KalmanBelief b(n, sigma);
  Rng rng(seed);
  for (int k = 0; k < looks; ++k) {
    const int c = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
    b.observe(c, (c == target ? 1.0 : 0.0) + sigma * rng.normal());
  }
  return b;
}

// An 8x8 view after ten noisy looks (sigma 0.35), one target at cell 50.
struct ObservedView {
  const ActionTable t{Grid{8, 8}, 3};
  const CostModel cost;
  const KalmanBelief b = observed_belief(64, 0.35, 6, 10, /*target=*/50);
  const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
};

}  // namespace cdas::test_util
