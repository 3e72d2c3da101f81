#include "policies/lookahead.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>

#include "policies/builtin.h"
#include "policies/policy_config.h"

namespace cdas {

namespace {
RolloutOptions first_observation(RolloutOptions rollout, int outcomes) {
  rollout.samples = outcomes;
  rollout.horizon = 1;
  return rollout;
}
}  // namespace

EigLookaheadPolicy::EigLookaheadPolicy(const ActionTable& actions, double sigma, RolloutOptions rollout,
                                       LookaheadOptions options)
    : actions_(actions),
      sigma_(sigma),
      options_(options),
      outcomes_(actions, sigma, first_observation(rollout, options.outcomes)),
      posterior_(actions, sigma, rollout) {
  if (options.first < 1 || options.second < 1)
    throw std::invalid_argument("EigLookaheadPolicy: first and second must be at least 1");
}

int EigLookaheadPolicy::decide(const AgentView& view, Rng& rng) {
  const KalmanBelief& belief = view.belief;
  outcomes_.reset(belief, rng);
  highest_eig_actions(actions_, outcomes_.gains(), options_.first, rng, last_.candidates, scratch_);
  const int M = options_.outcomes;
  seeds_.resize(static_cast<size_t>(M));
  for (auto& s : seeds_) s = rng.next_u64();

  const size_t C = last_.candidates.size();
  last_.expected.assign(C, 0.0);
  for (int m = 0; m < M; ++m) {
    if (outcomes_.drawn_recovered(m)) continue;
    // Outcome m's posterior rollouts share one seed. Their truths take a fixed count of numbers
    // from it, so the noise drawn after them is the same for every first action: drawn once.
    bool have_noise = false;
    Rng after_truths, after_noise;
    for (size_t i = 0; i < C; ++i) {
      const CellSpan cells = actions_.cells(last_.candidates[i]);
      KalmanBelief after = belief;
      y_.resize(static_cast<size_t>(cells.size));
      for (int k = 0; k < cells.size; ++k)
        y_[static_cast<size_t>(k)] =
            (outcomes_.drawn_target(m, cells[k]) ? 1.0 : 0.0) + sigma_ * outcomes_.drawn_noise(m, cells[k], 0);
      after.update(cells, y_.data());
      Rng inner(seeds_[static_cast<size_t>(m)]);
      posterior_.draw_truths(after, inner);
      if (have_noise && inner == after_truths) {
        inner = after_noise;
      } else {
        after_truths = inner;
        posterior_.draw_noise(inner);
        after_noise = inner;
        have_noise = true;
      }
      highest_eig_actions(actions_, posterior_.gains(), options_.second, inner, second_, scratch_);
      double fewest = std::numeric_limits<double>::infinity();
      for (int a : second_) fewest = std::min(fewest, posterior_.expected_measurements(a));
      last_.expected[i] += 1.0 + fewest;
    }
  }
  last_.best = 0;
  for (size_t i = 0; i < C; ++i) {
    last_.expected[i] /= M;
    if (last_.expected[i] < last_.expected[static_cast<size_t>(last_.best)]) last_.best = static_cast<int>(i);
  }
  return last_.candidates[static_cast<size_t>(last_.best)];
}

LookaheadOptions lookahead_options(const PolicyLayerConfig& c) {
  LookaheadOptions o;
  o.first = c.lookahead.first;
  o.outcomes = c.lookahead.outcomes;
  o.second = c.lookahead.second;
  return o;
}

void register_lookahead_policy(PolicyRegistry& registry) {
  registry.add("eig_lookahead",
               "two-step search, slow: lookahead.first highest-EIG actions, each observation simulated under "
               "lookahead.outcomes belief draws, then the best of lookahead.second actions by rollouts, EIG after",
               [](const PolicyContext& ctx) {
                 const auto& c = ctx.config_as<PolicyLayerConfig>();
                 return std::make_unique<EigLookaheadPolicy>(ctx.actions, c.sensing.sigma, rollout_options(c),
                                                             lookahead_options(c));
               });
}

}  // namespace cdas
