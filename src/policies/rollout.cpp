#include "policies/rollout.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "core/config_fields.h"
#include "core/stats.h"
#include "policies/builtin.h"
#include "policies/eig.h"
#include "policies/policy_config.h"

namespace cdas {

BernoulliGainTable::BernoulliGainTable(double sigma) : sigma_(sigma) {
  if (!(sigma > 0)) throw std::invalid_argument("BernoulliGainTable: sigma must be positive");
  const int points = static_cast<int>(std::lround(2.0 * kRange / kStep)) + 1;
  gain_.resize(static_cast<size_t>(points));
  for (int i = 0; i < points; ++i)
    gain_[static_cast<size_t>(i)] = EigPolicy::bernoulli_cell_gain(-kRange + i * kStep, sigma);
}

std::shared_ptr<const BernoulliGainTable> BernoulliGainTable::shared(double sigma) {
  static std::mutex mutex;
  static std::map<double, std::shared_ptr<const BernoulliGainTable>> tables;
  std::lock_guard<std::mutex> lock(mutex);
  auto& t = tables[sigma];
  if (!t) t = std::make_shared<const BernoulliGainTable>(sigma);
  return t;
}

RecoveryRollout::RecoveryRollout(const ActionTable& actions, double sigma, RolloutOptions options)
    : actions_(actions),
      sigma_(sigma),
      options_(options),
      table_(BernoulliGainTable::shared(sigma)),
      n_(actions.grid().cells()) {
  if (options.samples < 1) throw std::invalid_argument("RecoveryRollout: samples must be at least 1");
  if (options.horizon < 1) throw std::invalid_argument("RecoveryRollout: horizon must be at least 1");
}

void RecoveryRollout::draw_truths(const KalmanBelief& belief, Rng& rng) {
  if (belief.cells() != n_) throw std::invalid_argument("RecoveryRollout: belief and action table differ in cells");
  const size_t n = static_cast<size_t>(n_), M = static_cast<size_t>(options_.samples);
  log_odds0_.resize(n);
  gain0_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    log_odds0_[i] = belief.log_odds(static_cast<int>(i));
    gain0_[i] = (*table_)(log_odds0_[i]);
  }
  truth_.resize(M * n);
  mismatch0_.assign(M, 0);
  if (options_.targets > 0) {
    const double top = *std::max_element(log_odds0_.begin(), log_odds0_.end());
    odds_.resize(n);
    for (size_t i = 0; i < n; ++i) odds_[i] = std::exp(log_odds0_[i] - top);
  }
  const int k = std::min(options_.targets, n_);
  for (size_t m = 0; m < M; ++m) {
    std::uint8_t* truth = truth_.data() + m * n;
    if (k == 0) {
      for (size_t i = 0; i < n; ++i) truth[i] = rng.bernoulli(belief.probability(static_cast<int>(i)));
    } else {
      std::fill(truth, truth + n, std::uint8_t{0});
      for (int j = 0; j < k; ++j) {
        double total = 0;
        for (size_t i = 0; i < n; ++i) total += truth[i] ? 0.0 : odds_[i];
        double u = rng.uniform() * total;
        size_t pick = n;
        for (size_t i = 0; i < n; ++i) {
          if (truth[i]) continue;
          pick = i;
          if ((u -= odds_[i]) < 0.0) break;
        }
        truth[pick] = 1;
      }
    }
    for (size_t i = 0; i < n; ++i) mismatch0_[m] += (log_odds0_[i] > 0.0) != (truth[i] != 0);
  }
}

void RecoveryRollout::draw_noise(Rng& rng) {
  noise_.resize(static_cast<size_t>(options_.samples) * static_cast<size_t>(n_) * static_cast<size_t>(options_.horizon));
  for (double& z : noise_) z = rng.normal();
}

int RecoveryRollout::rollout(int first, int draw, RolloutScratch& s) const {
  const size_t n = static_cast<size_t>(n_), H = static_cast<size_t>(options_.horizon);
  int mismatch = mismatch0_[static_cast<size_t>(draw)];
  if (mismatch == 0) return 0;
  const std::uint8_t* truth = truth_.data() + static_cast<size_t>(draw) * n;
  const double* noise = noise_.data() + static_cast<size_t>(draw) * n * H;
  std::vector<double>& log_odds = s.log_odds;
  std::vector<double>& gain = s.gain;
  std::vector<int>& looks = s.looks;
  log_odds = log_odds0_;
  gain = gain0_;
  looks.assign(n, 0);
  const double inv_s2 = 1.0 / (sigma_ * sigma_);
  int action = first;
  for (int t = 1; t <= options_.horizon; ++t) {
    for (int c : actions_.cells(action)) {
      const size_t u = static_cast<size_t>(c);
      const double y = truth[u] + sigma_ * noise[u * H + static_cast<size_t>(looks[u]++)];
      const bool target = truth[u] != 0;
      const bool was_wrong = (log_odds[u] > 0.0) != target;
      log_odds[u] += (y - 0.5) * inv_s2;
      mismatch += static_cast<int>((log_odds[u] > 0.0) != target) - static_cast<int>(was_wrong);
      gain[u] = (*table_)(log_odds[u]);
    }
    if (mismatch == 0) return t;
    if (t == options_.horizon) break;
    double best = -1.0;
    for (int a = 0; a < actions_.size(); ++a) {
      double sum = 0;
      for (int c : actions_.cells(a)) sum += gain[static_cast<size_t>(c)];
      if (sum > best) {
        best = sum;
        action = a;
      }
    }
  }
  return options_.horizon + 1;
}

void RecoveryRollout::check_first(int first) const {
  if (truth_.empty() || noise_.empty()) throw std::logic_error("RecoveryRollout: reset() before expected_measurements()");
  if (first < 0 || first >= actions_.size()) throw std::out_of_range("RecoveryRollout: no action " + std::to_string(first));
}

double RecoveryRollout::expected_measurements(int first) { return expected_measurements(first, scratch_); }

double RecoveryRollout::expected_measurements(int first, std::vector<int>& per_draw) {
  const double mean = expected_measurements(first, scratch_);
  per_draw = scratch_.per_draw;
  return mean;
}

double RecoveryRollout::expected_measurements(int first, RolloutScratch& scratch) const {
  check_first(first);
  scratch.per_draw.resize(static_cast<size_t>(options_.samples));
  long total = 0;
  for (int m = 0; m < options_.samples; ++m) total += scratch.per_draw[static_cast<size_t>(m)] = rollout(first, m, scratch);
  return static_cast<double>(total) / options_.samples;
}

EigRolloutPolicy::EigRolloutPolicy(const ActionTable& actions, double sigma, RolloutOptions options, int candidates,
                                   double margin)
    : rollout_(actions, sigma, options), candidates_(candidates), margin_(margin) {
  if (candidates < 1) throw std::invalid_argument("EigRolloutPolicy: candidates must be at least 1");
  if (!(margin >= 0.0)) throw std::invalid_argument("EigRolloutPolicy: margin must be non-negative");
}

void highest_eig_actions(const ActionTable& actions, const std::vector<double>& gain, int count, Rng& rng,
                         std::vector<int>& out, EigOrderScratch& scratch) {
  const int A = actions.size();
  auto& score = scratch.score;
  score.resize(static_cast<size_t>(A));
  for (int a = 0; a < A; ++a) {
    double s = 0;
    for (int c : actions.cells(a)) s += gain[static_cast<size_t>(c)];
    score[static_cast<size_t>(a)] = s;
  }
  auto& tie_key = scratch.tie_key;
  tie_key.resize(static_cast<size_t>(A));
  for (auto& k : tie_key) k = rng.next_u64();
  auto& order = scratch.order;
  order.resize(static_cast<size_t>(A));
  std::iota(order.begin(), order.end(), 0);
  const size_t C = std::min(static_cast<size_t>(std::max(count, 0)), order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(C), order.end(), [&](int a, int b) {
    const double sa = score[static_cast<size_t>(a)], sb = score[static_cast<size_t>(b)];
    if (sa != sb) return sa > sb;
    const auto ka = tie_key[static_cast<size_t>(a)], kb = tie_key[static_cast<size_t>(b)];
    return ka != kb ? ka < kb : a < b;
  });
  out.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(C));
}

int EigRolloutPolicy::decide(const AgentView& view, Rng& rng) {
  rollout_.reset(view.belief, rng);
  // Equal EIG is broken at random, as eig_bernoulli does: teammates with one belief (the prior,
  // a lossless channel) would otherwise all take the lowest-id action and look at the same cells.
  highest_eig_actions(view.actions, rollout_.gains(), candidates_, rng, last_.candidates, scratch_);
  const size_t C = last_.candidates.size();
  last_.expected.resize(C);
  last_.paired_se.assign(C, 0.0);
  last_.best = 0;
  last_.expected[0] = rollout_.expected_measurements(last_.candidates[0], greedy_draws_);
  for (size_t i = 1; i < C; ++i) {
    last_.expected[i] = rollout_.expected_measurements(last_.candidates[i], draws_);
    paired_.resize(draws_.size());
    for (size_t m = 0; m < draws_.size(); ++m) paired_[m] = static_cast<double>(draws_[m] - greedy_draws_[m]);
    const SampleStats d = summarize(paired_);
    last_.paired_se[i] = d.se();
    if (d.mean < -margin_ * last_.paired_se[i] && last_.expected[i] < last_.expected[static_cast<size_t>(last_.best)])
      last_.best = static_cast<int>(i);
  }
  return last_.candidates[static_cast<size_t>(last_.best)];
}

RolloutOptions rollout_options(const PolicyLayerConfig& c) {
  if (c.recovery.rule != "probability")
    throw ConfigError(c.source + ": key 'recovery.rule': the rollouts simulate the probability rule, got '" +
                      c.recovery.rule + "'");
  RolloutOptions o;
  o.samples = c.rollout.samples;
  o.horizon = c.rollout.horizon;
  o.targets = c.rollout.draws == "targets" ? c.targets.k : 0;
  return o;
}

void register_rollout_policy(PolicyRegistry& registry) {
  registry.add("eig_rollout",
               "greedy EIG (bernoulli) improved by rollouts: its top rollout.candidates actions, each scored by the "
               "expected measurements to recovery over rollout.samples belief draws, EIG after it",
               [](const PolicyContext& ctx) {
                 const auto& c = ctx.config_as<PolicyLayerConfig>();
                 return std::make_unique<EigRolloutPolicy>(ctx.actions, c.sensing.sigma, rollout_options(c),
                                                           c.rollout.candidates, c.rollout.margin);
               });
}

}  // namespace cdas
