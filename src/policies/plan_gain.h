// The expected information gain of a fixed plan of H actions under one belief, in closed form.
// The belief's cells are independent, and k looks at a cell with noise sigma carry what one look
// with noise sigma / sqrt(k) carries (the log-odds and the Kalman variance depend on the looks only
// through their count and sum), so with k_i the plan's looks at cell i:
//   gaussian:  sum_i 1/2 log(1 + k_i var_i / sigma^2)
//   bernoulli: sum_i EigPolicy::bernoulli_cell_gain(log_odds_i, sigma / sqrt(k_i))
// For one action this is EigPolicy's score; for H actions it is the non-myopic score of the plan
// (what the plan is expected to learn before the next H measurements), used to rank plans. With a
// discount gamma < 1 the h-th action's marginal gain (what it adds to the first h) counts gamma^h:
// gamma = 0 scores the first action alone, gamma = 1 the whole plan.
#pragma once

#include <vector>

#include "policies/eig.h"
#include "sim/actions.h"
#include "sim/belief.h"

namespace cdas {

class PlanGain {
 public:
  explicit PlanGain(EigForm form) : form_(form) {}
  // The gain of actions[0..H) under `belief`, its marginal gains discounted by `discount`.
  // Per-cell gains are cached for one belief: call reset() before scoring against a new one.
  double operator()(const KalmanBelief& belief, const ActionTable& table, const int* actions, int H,
                    double discount = 1.0);
  void reset() { cached_.clear(); }

 private:
  double cell_gain(const KalmanBelief& belief, int cell, int looks);
  EigForm form_;
  int max_looks_ = 0;
  std::vector<double> cached_;  // [cell * (max_looks_ + 1) + looks], NaN = not yet computed
  std::vector<int> looks_;      // per cell, for the plan being scored
  std::vector<int> touched_;
};

}  // namespace cdas
