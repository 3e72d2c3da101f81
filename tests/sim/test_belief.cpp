#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "sim/belief.h"

using cdas::KalmanBelief;
using cdas::RecoveryRule;

TEST(KalmanBelief, MatchesClosedFormAfterRandomLooks) {
  const int n = 16;
  const double sigma = 0.2;
  KalmanBelief b(n, sigma);
  cdas::Rng rng(42);
  std::vector<int> looks(n, 0);
  std::vector<double> sum(n, 0.0);
  for (int k = 0; k < 500; ++k) {
    const int cell = static_cast<int>(rng.below(n));
    const double y = (cell == 3 ? 1.0 : 0.0) + sigma * rng.normal();
    b.observe(cell, y);
    ++looks[cell];
    sum[cell] += y;
  }
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(b.var()[i], sigma * sigma / (looks[i] + 1), 1e-15);
    EXPECT_NEAR(b.mean()[i], (1.0 / n + sum[i]) / (looks[i] + 1), 1e-12);
    EXPECT_EQ(b.looks(i), looks[i]);
    const double z = std::log((1.0 / n) / (1.0 - 1.0 / n)) + (sum[i] - 0.5 * looks[i]) / (sigma * sigma);
    EXPECT_NEAR(b.log_odds(i), z, 1e-9 * (1 + std::abs(z)));
    EXPECT_NEAR(b.probability(i), 1.0 / (1.0 + std::exp(-z)), 1e-12);
  }
}

TEST(KalmanBelief, PriorAndUnsensedCells) {
  KalmanBelief b(64, 0.0625);
  EXPECT_DOUBLE_EQ(b.mean()[10], 1.0 / 64);
  EXPECT_DOUBLE_EQ(b.var()[10], 0.0625 * 0.0625);
  EXPECT_NEAR(b.probability(10), 1.0 / 64, 1e-15);
  b.observe(5, 1.0);
  EXPECT_DOUBLE_EQ(b.mean()[10], 1.0 / 64);
  EXPECT_NEAR(b.mean()[5], (1.0 / 64 + 1.0) / 2.0, 1e-15);
}

TEST(Recovery, ProbabilityRule) {
  KalmanBelief b(4, 0.2);
  std::vector<std::uint8_t> truth = {0, 1, 0, 0};
  EXPECT_FALSE(cdas::full_recovery(b, truth, RecoveryRule::kProbability));  // unsensed target never claimed
  b.observe(1, 1.0);
  EXPECT_TRUE(cdas::full_recovery(b, truth, RecoveryRule::kProbability));
  EXPECT_EQ(cdas::estimated_support(b, RecoveryRule::kProbability), truth);
  b.observe(2, 0.9);  // a false positive
  EXPECT_FALSE(cdas::full_recovery(b, truth, RecoveryRule::kProbability));
  b.observe(2, 0.0);
  b.observe(2, 0.0);  // evidence against cell 2 wins: log-odds back below 0
  EXPECT_TRUE(cdas::full_recovery(b, truth, RecoveryRule::kProbability));
  // Exactly p = 1/2 is not claimed.
  KalmanBelief c(2, 1.0);  // logit(1/2) = 0
  c.observe(0, 0.5);
  EXPECT_EQ(cdas::estimated_support(c, RecoveryRule::kProbability), (std::vector<std::uint8_t>{0, 0}));
}

TEST(Recovery, RelativeRule) {
  KalmanBelief b(4, 0.2);
  // At the prior every mean equals the maximum, so every cell is claimed.
  EXPECT_EQ(cdas::estimated_support(b, RecoveryRule::kRelative), (std::vector<std::uint8_t>{1, 1, 1, 1}));
  b.observe(1, 1.0);
  b.observe(0, 0.0);
  b.observe(2, 0.0);
  b.observe(3, 0.0);
  EXPECT_TRUE(cdas::full_recovery(b, {0, 1, 0, 0}, RecoveryRule::kRelative));
  b.observe(3, 1.2);  // mean_3 = (0.25 + 1.2) / 3 > max/2
  EXPECT_EQ(cdas::estimated_support(b, RecoveryRule::kRelative), (std::vector<std::uint8_t>{0, 1, 0, 1}));
}
