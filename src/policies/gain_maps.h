// Per-action gain maps: what greedy EIG sees of a belief, laid out as images a network can read.
// For direction d and cell c, channel d holds the observation-aware (bernoulli) EIG of the action
// (c, d) divided by the best action's, so the greedy choice reads 1; 0 where (c, d) does not exist
// or when no action can gain more than 1e-9 nats.
//
// The maps are computed from the float mean and variance a model is given (a dataset's stored
// belief, or the planner's state), not from a KalmanBelief, so training and deciding see the same
// numbers. The Kalman statistics fix the log-odds: with prior N(1/n, sigma^2), k looks at a cell
// and observations summing to S, var = sigma^2 / (1 + k) and mean = (1/n + S) / (1 + k), and the
// log-odds is logit(1/n) + (S - k/2) / sigma^2 (sim/belief.h).
#pragma once

#include <memory>
#include <vector>

#include "policies/rollout.h"
#include "sim/actions.h"
#include "sim/belief.h"

namespace cdas {

// The gain table (rollout.h) and action table for one world, built once per (sigma, grid, fov depth) and shared.
class GainMaps {
 public:
  GainMaps(double sigma, const Grid& grid, int fov_depth);
  static std::shared_ptr<const GainMaps> shared(double sigma, const Grid& grid, int fov_depth);
  static constexpr int kChannels = 4;
  // mean, var: rows*cols floats of one belief; out: kChannels * rows * cols floats, channel-major.
  void compute(const float* mean, const float* var, float* out) const;
  // The log-odds the Kalman statistics imply, per cell (what KalmanBelief::log_odds holds).
  void log_odds(const float* mean, const float* var, double* out) const;
  // The bernoulli EIG of every action (by action id, in nats), unnormalised.
  void action_gains(const float* mean, const float* var, std::vector<double>& out) const;
  // The KalmanBelief with these statistics: each cell's looks replayed with their mean observation,
  // so its mean, variance and log-odds are the ones the floats imply (to float precision).
  KalmanBelief belief(const float* mean, const float* var) const;
  const ActionTable& actions() const { return actions_; }

 private:
  std::shared_ptr<const BernoulliGainTable> table_;
  ActionTable actions_;
};

}  // namespace cdas
