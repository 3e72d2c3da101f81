// eig_lookahead: a two-step search that estimates how far a one-step rollout (eig_rollout) is from
// the best achievable. It is slow by design: first × outcomes × second × rollout.samples rollouts
// per decision.
//
// For each of the `first` highest-EIG actions a, `outcomes` truths are drawn from the belief, the
// observation of a is simulated under each, and from each posterior belief the `second`
// highest-EIG actions are rolled out (RecoveryRollout: rollout.samples draws from that posterior,
// greedy EIG after). The value of a is 1 plus, averaged over the outcomes, the fewest expected
// measurements of any second action (0 for a drawn truth the belief already recovers). The action
// of the fewest expected measurements is taken; ties go to the higher EIG. Every first action sees
// the same drawn truths and noise, and the posterior rollouts of outcome m share one seed.
#pragma once

#include <cstdint>
#include <vector>

#include "policies/rollout.h"
#include "sim/policy.h"

namespace cdas {

struct LookaheadOptions {
  int first = 8;
  int outcomes = 16;
  int second = 8;
};

class EigLookaheadPolicy final : public Policy {
 public:
  // `rollout` configures the rollouts after each simulated observation.
  EigLookaheadPolicy(const ActionTable& actions, double sigma, RolloutOptions rollout, LookaheadOptions options);
  int decide(const AgentView& view, Rng& rng) override;

  struct Decision {
    std::vector<int> candidates;   // first actions, by EIG, highest first
    std::vector<double> expected;  // each one's expected measurements to recovery
    int best = -1;                 // index into candidates
  };
  const Decision& last() const { return last_; }

 private:
  const ActionTable& actions_;
  double sigma_;
  LookaheadOptions options_;
  RecoveryRollout outcomes_;   // the truths and noise of the first observation
  RecoveryRollout posterior_;  // the rollouts after it
  std::vector<std::uint64_t> seeds_;
  std::vector<int> second_;
  std::vector<double> y_;
  EigOrderScratch scratch_;
  Decision last_;
};

struct PolicyLayerConfig;
LookaheadOptions lookahead_options(const PolicyLayerConfig& config);

}  // namespace cdas
