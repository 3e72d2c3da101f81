// The per-step reward label of the training data (DESIGN, "Learning"):
//   r_t = E[1{beta~ = est'} - 1{beta~ != est'}] = 2 P(est' = beta~) - 1,
// beta~ drawn from the belief at t, y simulated from beta~ on the action's cells, est' the
// estimated support after the update. Estimated by Monte Carlo with `samples` draws.
#pragma once

#include <vector>

#include "core/rng.h"
#include "sim/actions.h"
#include "sim/belief.h"

namespace cdas {

class RewardLabeler {
 public:
  RewardLabeler(TsSampler sampler, RecoveryRule rule, int samples) : sampler_(sampler), rule_(rule), samples_(samples) {}
  double label(const KalmanBelief& belief, const ActionTable& actions, int action, Rng& rng);

 private:
  TsSampler sampler_;
  RecoveryRule rule_;
  int samples_;
  std::vector<double> sample_, mean_;
  std::vector<std::uint8_t> est_, sensed_;
};

}  // namespace cdas
