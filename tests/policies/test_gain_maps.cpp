#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "policies/eig.h"
#include "policies/gain_maps.h"
#include "sim/cost.h"
#include "beliefs.h"

using namespace cdas;

namespace {
std::vector<float> as_floats(const Eigen::ArrayXd& a) {
  std::vector<float> out(static_cast<size_t>(a.size()));
  for (Eigen::Index i = 0; i < a.size(); ++i) out[static_cast<size_t>(i)] = static_cast<float>(a[i]);
  return out;
}
}  // namespace

TEST(GainMaps, TheFloatBeliefGivesTheKalmanLogOddsAndTheGreedyScores) {
  const Grid grid{8, 8};
  const ActionTable t(grid, 3);
  const CostModel cost;
  for (double sigma : {0.0625, 0.35}) {
    for (int looks : {0, 12, 60}) {
      const KalmanBelief b = test_util::observed_belief(64, sigma, 5 + looks, looks, /*target=*/9);
      const auto mean = as_floats(b.mean()), var = as_floats(b.var());
      const GainMaps maps(sigma, grid, 3);
      std::vector<double> lo(64);
      maps.log_odds(mean.data(), var.data(), lo.data());
      for (int i = 0; i < 64; ++i) EXPECT_NEAR(lo[size_t(i)], b.log_odds(i), 1e-3 * (1 + std::abs(b.log_odds(i)))) << i;

      std::vector<float> out(GainMaps::kChannels * 64);
      maps.compute(mean.data(), var.data(), out.data());
      EigPolicy eig(EigForm::kBernoulli);
      const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
      double best = 0;
      for (int a = 0; a < t.size(); ++a) best = std::max(best, eig.score(v, a));
      ASSERT_GT(best, 0);
      int at_one = 0;
      for (int cell = 0; cell < 64; ++cell)
        for (int dir = 0; dir < 4; ++dir) {
          const float g = out[size_t(dir * 64 + cell)];
          const int id = t.id_of(cell, dir);
          if (id < 0) {
            EXPECT_EQ(g, 0.0f) << "cell " << cell << " dir " << dir << " has no action";
            continue;
          }
          EXPECT_NEAR(g, eig.score(v, id) / best, 1e-3) << t.describe(id);
          EXPECT_LE(g, 1.0f);
          at_one += g == 1.0f;
        }
      EXPECT_GE(at_one, 1) << "the greedy action reads 1";
      // The greedy choice on the maps is greedy EIG's.
      const auto top = std::max_element(out.begin(), out.end()) - out.begin();
      const int id = t.id_of(static_cast<int>(top % 64), static_cast<int>(top / 64));
      EXPECT_NEAR(eig.score(v, id), best, 1e-3 * best);
    }
  }
}

TEST(GainMaps, AWorldIsBuiltOnceAndACertainBeliefGivesZeros) {
  const Grid grid{8, 8};
  EXPECT_EQ(GainMaps::shared(0.35, grid, 3), GainMaps::shared(0.35, grid, 3));
  EXPECT_NE(GainMaps::shared(0.35, grid, 3), GainMaps::shared(0.5, grid, 3));
  // Thousands of looks at nothing drive every log-odds far below the table: nothing left to gain.
  std::vector<float> mean(64, 0.0f), var(64, static_cast<float>(0.35 * 0.35 / 5001.0)), out(256, -1.0f);
  GainMaps::shared(0.35, grid, 3)->compute(mean.data(), var.data(), out.data());
  for (float g : out) EXPECT_EQ(g, 0.0f);
}

TEST(GainMaps, TheBeliefRebuiltFromTheFloatsHasTheKalmanStatistics) {
  const Grid grid{8, 8};
  for (double sigma : {0.0625, 0.35, 0.5}) {
    for (int looks : {0, 12, 60}) {
      const KalmanBelief b = test_util::observed_belief(64, sigma, 17 + looks, looks, /*target=*/40);
      const auto mean = as_floats(b.mean()), var = as_floats(b.var());
      const KalmanBelief rebuilt = GainMaps(sigma, grid, 3).belief(mean.data(), var.data());
      ASSERT_EQ(rebuilt.cells(), 64);
      EXPECT_EQ(rebuilt.sigma(), sigma);
      for (int i = 0; i < 64; ++i) {
        EXPECT_EQ(rebuilt.looks(i), b.looks(i)) << i;
        EXPECT_NEAR(rebuilt.var()[i], b.var()[i], 1e-6 * b.var()[i]) << i;
        EXPECT_NEAR(rebuilt.mean()[i], b.mean()[i], 1e-5) << i;
        EXPECT_NEAR(rebuilt.log_odds(i), b.log_odds(i), 1e-3 * (1 + std::abs(b.log_odds(i)))) << i;
      }
    }
  }
}
