// Thompson sampling: draw a truth beta~ from the belief, then pick the action minimising the
// expected squared error E||beta~ - mean'||^2 after the update. In closed form (diagonal Kalman):
//   argmax_x sum_{i in FOV(x)} (2 g_i - g_i^2)(beta~_i - mean_i)^2 - g_i^2 sigma^2,
//   g_i = var_i / (var_i + sigma^2).
#pragma once

#include <vector>

#include "sim/policy.h"

namespace cdas {

class TsPolicy final : public Policy {
 public:
  explicit TsPolicy(TsSampler sampler, TsCut cut = TsCut::kRelative) : sampler_(sampler), cut_(cut) {}
  int decide(const AgentView& view, Rng& rng) override;
  // Draws beta~ from the belief (the first use of `rng` in decide()).
  void sample(const KalmanBelief& belief, Rng& rng, std::vector<double>& out) const {
    if (cut_ == TsCut::kRelative)
      thompson_sample_relative(belief, rng, out);
    else
      thompson_sample(belief, sampler_, rng, out);
  }
  // The score of an action under a given sample (for tests).
  static double score(const ActionTable& actions, const KalmanBelief& belief, const std::vector<double>& sample,
                      int action);

 private:
  TsSampler sampler_;
  TsCut cut_;
  std::vector<double> sample_;
  std::vector<double> cell_score_;
};

}  // namespace cdas
