// A belief after `looks` noisy looks at random cells of a grid with one target at `target`.
#pragma once

#include <cstdint>

#include "core/rng.h"
#include "sim/belief.h"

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

}  // namespace cdas::test_util
