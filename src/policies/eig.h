// Greedy expected information gain, the behaviour policy of the training data.
//   gaussian:  EIG(x) = sum_{i in FOV(x)} 1/2 log(1 + var_i / sigma^2)   (independent of y)
//   bernoulli: EIG(x) = sum_{i in FOV(x)} H(p_i) - E_y[H(p_i | y)], y_i ~ N(beta_i, sigma^2)
// Per-cell gains are cached and recomputed only for cells whose belief changed.
// With a travel weight w > 0 (policy eig_travel) the score is EIG(x) - w * travel_s(position, x):
// a greedy searcher that pays for the time it spends moving, as CAST and CD-AS do.
#pragma once

#include <vector>

#include "policies/policy_config.h"
#include "sim/policy.h"

namespace cdas {

class EigPolicy final : public Policy {
 public:
  explicit EigPolicy(EigForm form, double travel_weight = 0.0) : form_(form), travel_weight_(travel_weight) {}
  int decide(const AgentView& view, Rng& rng) override;
  // The score the policy maximises, for tests and for labelling.
  double score(const AgentView& view, int action);
  // Per-cell gain of one more look (exposed for tests).
  static double bernoulli_cell_gain(double log_odds, double sigma);

 private:
  void refresh(const KalmanBelief& belief);
  double score_refreshed(const AgentView& view, int action) const;  // score() after refresh()
  EigForm form_;
  double travel_weight_;
  std::vector<double> gain_;
  // Per cell, what its cached gain was computed from: the variance (gaussian) or the log odds
  // (bernoulli, whose gain depends on the observations, not only on how many there were).
  std::vector<double> cached_key_;
  double cached_sigma_ = 0.0;
};

}  // namespace cdas
