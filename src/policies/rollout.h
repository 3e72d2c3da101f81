// Rollouts of the observation-aware EIG under the agent's own belief: what a first action is worth
// once the observations it leads to are taken into account. Greedy EIG scores an action by what it
// learns now; a rollout scores it by how soon the search recovers the targets when the action is
// taken now and greedy EIG (bernoulli) follows, with every later observation simulated.
//
// Per decision, `samples` truths are drawn from the belief (see RolloutOptions::targets), each with
// its own observation noise. Every
// candidate is rolled out against the same draws and the same noise (common random numbers: the
// k-th look at cell i of draw m sees the same noise whatever the candidate), so the difference
// between two candidates is not blurred by the draws. A draw is recovered when every cell's
// log-odds has the sign of its drawn truth (recovery.rule: probability); one not recovered within
// `horizon` measurements counts horizon + 1.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "sim/actions.h"
#include "sim/belief.h"
#include "sim/policy.h"

namespace cdas {

struct RolloutOptions {
  int samples = 64;  // belief draws per decision, shared by every candidate
  int horizon = 20;  // simulated measurements per rollout, the candidate's included
  // 0: each cell holds a target with probability p_i, independently (the belief's own model).
  // k > 0: exactly k targets, drawn one at a time without replacement in proportion to their odds
  // (exact for k = 1: the posterior of one target placed uniformly).
  int targets = 0;
};

// EigPolicy::bernoulli_cell_gain for one sigma, tabulated in the log-odds on [-40, 40] (step 0.02,
// linear interpolation; outside, the end values, which are below 1e-15 nats).
class BernoulliGainTable {
 public:
  explicit BernoulliGainTable(double sigma);
  // One table per sigma for the whole process (building one costs 4,001 quadratures).
  static std::shared_ptr<const BernoulliGainTable> shared(double sigma);
  double operator()(double log_odds) const {
    const double x = (log_odds + kRange) / kStep;
    if (!(x > 0.0)) return gain_.front();
    if (x >= static_cast<double>(gain_.size() - 1)) return gain_.back();
    const size_t i = static_cast<size_t>(x);
    const double f = x - static_cast<double>(i);
    return gain_[i] + f * (gain_[i + 1] - gain_[i]);
  }
  double sigma() const { return sigma_; }

 private:
  static constexpr double kRange = 40.0;
  static constexpr double kStep = 0.02;
  double sigma_;
  std::vector<double> gain_;
};

// One rollout's working copy of the belief; a caller that scores first actions on several threads
// gives each thread its own.
struct RolloutScratch {
  std::vector<double> log_odds, gain;
  std::vector<int> looks, per_draw;
};

class RecoveryRollout {
 public:
  RecoveryRollout(const ActionTable& actions, double sigma, RolloutOptions options);

  // New draws and noise for a decision under `belief` (its cells must match the action table's grid):
  // draw_truths, then draw_noise, from the same stream.
  void reset(const KalmanBelief& belief, Rng& rng) {
    draw_truths(belief, rng);
    draw_noise(rng);
  }
  // The two halves of reset(). The truths take a fixed count of numbers from `rng` whatever the
  // belief, so a caller that redraws only the truths for another belief from the same stream state
  // may keep the noise (see EigLookaheadPolicy).
  void draw_truths(const KalmanBelief& belief, Rng& rng);
  void draw_noise(Rng& rng);
  // Mean over the draws of the measurements to recovery when `first` is taken now and greedy EIG
  // (bernoulli, ties to the lowest action id) after it; 0 for a draw the belief already recovers.
  double expected_measurements(int first);
  // The same, with each draw's measurements to recovery in `per_draw` (one entry per sample).
  double expected_measurements(int first, std::vector<int>& per_draw);
  // The same on the caller's scratch (per_draw in scratch.per_draw): calls on distinct scratches may
  // run at once, and give the values of the calls above.
  double expected_measurements(int first, RolloutScratch& scratch) const;
  // Draw m's measurements to recovery alone (per_draw[m] above), on the caller's scratch: a caller
  // may spread the draws of one action over threads; the mean of the integer counts over the
  // draws, in any order, is expected_measurements.
  int measurements_of_draw(int first, int draw, RolloutScratch& scratch) const {
    check_first(first);
    return rollout(first, draw, scratch);
  }
  // The tabulated per-cell gain of one more look under the belief of the last reset.
  const std::vector<double>& gains() const { return gain0_; }
  const RolloutOptions& options() const { return options_; }
  // Draw m of the last reset: whether cell i holds a target, and the noise of its look-th look
  // (look < horizon), so a caller can simulate the same observations the rollouts see.
  bool drawn_target(int draw, int cell) const {
    return truth_[static_cast<size_t>(draw) * static_cast<size_t>(n_) + static_cast<size_t>(cell)] != 0;
  }
  // Whether the belief of the last reset already recovers draw m (its value is then 0).
  bool drawn_recovered(int draw) const { return mismatch0_[static_cast<size_t>(draw)] == 0; }
  double drawn_noise(int draw, int cell, int look) const {
    const size_t H = static_cast<size_t>(options_.horizon);
    return noise_[(static_cast<size_t>(draw) * static_cast<size_t>(n_) + static_cast<size_t>(cell)) * H +
                  static_cast<size_t>(look)];
  }

 private:
  int rollout(int first, int draw, RolloutScratch& s) const;
  void check_first(int first) const;
  const ActionTable& actions_;
  double sigma_;
  RolloutOptions options_;
  std::shared_ptr<const BernoulliGainTable> table_;
  int n_;
  std::vector<double> log_odds0_, gain0_;  // the belief of the last reset
  std::vector<std::uint8_t> truth_;        // [draw * n + cell]
  std::vector<int> mismatch0_;             // per draw: cells whose sign disagrees with the draw
  std::vector<double> odds_;               // targets > 0: each cell's odds, scaled by the largest
  std::vector<double> noise_;              // [(draw * n + cell) * horizon + look]
  RolloutScratch scratch_;  // the working copy of the calls without a scratch
};

// The `count` actions of highest summed per-cell `gain` (the tabulated bernoulli EIG), highest first;
// equal scores in the order of one fresh key per action from `rng`. `scratch` is reused between
// calls, so a decision allocates nothing.
struct EigOrderScratch {
  std::vector<double> score;
  std::vector<std::uint64_t> tie_key;
  std::vector<int> order;
};
void highest_eig_actions(const ActionTable& actions, const std::vector<double>& gain, int count, Rng& rng,
                         std::vector<int>& out, EigOrderScratch& scratch);

// eig_rollout: the rollout improvement of the observation-aware EIG. The `candidates` actions of
// highest EIG (equal EIG in random order, from the agent's stream) are each rolled out; the one
// with the fewest expected measurements is taken (ties to the higher EIG). With margin z > 0 a
// candidate displaces greedy EIG's own action only where its paired advantage over the same draws
// exceeds z standard errors: the argmin of 16 noisy estimates otherwise follows the noise where
// the candidates are truly level.
class EigRolloutPolicy final : public Policy {
 public:
  EigRolloutPolicy(const ActionTable& actions, double sigma, RolloutOptions options, int candidates,
                   double margin = 0.0);
  int decide(const AgentView& view, Rng& rng) override;

  struct Decision {
    std::vector<int> candidates;   // by EIG, highest first
    std::vector<double> expected;  // each candidate's expected measurements to recovery
    std::vector<double> paired_se; // SE of its paired difference from candidates[0] (0 for the first)
    int best = -1;                 // index into candidates
  };
  const Decision& last() const { return last_; }

 private:
  RecoveryRollout rollout_;
  int candidates_;
  double margin_;
  std::vector<int> greedy_draws_, draws_;
  std::vector<double> paired_;  // one candidate's per-draw difference from candidates[0]
  EigOrderScratch scratch_;
  Decision last_;
};


struct PolicyLayerConfig;
// rollout.samples and rollout.horizon; throws ConfigError unless recovery.rule is probability.
RolloutOptions rollout_options(const PolicyLayerConfig& config);

void register_rollout_policy(PolicyRegistry& registry);

}  // namespace cdas
