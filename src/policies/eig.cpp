#include "policies/eig.h"

#include <cmath>
#include <limits>
#include <string>

#include "policies/policy_config.h"
#include "policies/builtin.h"

namespace cdas {

namespace {
double binary_entropy_from_log_odds(double z) {
  // H(sigmoid(z)) in nats, stable for large |z|.
  const double a = std::abs(z);
  const double e = std::exp(-a);
  const double log1pe = std::log1p(e);
  const double p_small = e / (1.0 + e);  // the smaller of p, 1-p
  return log1pe + p_small * a;
}
}  // namespace

double EigPolicy::bernoulli_cell_gain(double log_odds, double sigma) {
  // E over z ~ N(0,1) of H(sigmoid(lo + (beta - 1/2)/sigma^2 + z/sigma)) for beta in {0,1}, by
  // the trapezoid rule on [-8, 8] (the integrand is smooth; the step resolves its width sigma).
  const double p = 1.0 / (1.0 + std::exp(-log_odds));
  const double shift = 0.5 / (sigma * sigma);
  const double h = std::min(0.05, sigma / 2.0);
  const int steps = static_cast<int>(std::ceil(16.0 / h));
  const double dz = 16.0 / steps;
  double e1 = 0, e0 = 0, wsum = 0;
  for (int k = 0; k <= steps; ++k) {
    const double z = -8.0 + k * dz;
    const double w = std::exp(-0.5 * z * z) * ((k == 0 || k == steps) ? 0.5 : 1.0);
    e1 += w * binary_entropy_from_log_odds(log_odds + shift + z / sigma);
    e0 += w * binary_entropy_from_log_odds(log_odds - shift + z / sigma);
    wsum += w;
  }
  const double expected_after = (p * e1 + (1.0 - p) * e0) / wsum;
  return binary_entropy_from_log_odds(log_odds) - expected_after;
}

void EigPolicy::refresh(const KalmanBelief& belief) {
  const int n = belief.cells();
  if (static_cast<int>(gain_.size()) != n || belief.sigma() != cached_sigma_) {
    cached_sigma_ = belief.sigma();
    gain_.assign(static_cast<size_t>(n), 0.0);
    cached_key_.assign(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
  }
  const double inv_s2 = 1.0 / (belief.sigma() * belief.sigma());
  const auto& var = belief.var();
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    const double key = form_ == EigForm::kGaussian ? var[i] : belief.log_odds(i);
    if (key == cached_key_[u]) continue;  // NaN never compares equal, so the first call fills all
    cached_key_[u] = key;
    gain_[u] = form_ == EigForm::kGaussian ? 0.5 * std::log1p(var[i] * inv_s2)
                                           : bernoulli_cell_gain(belief.log_odds(i), belief.sigma());
  }
}

double EigPolicy::score(const AgentView& view, int action) {
  refresh(view.belief);
  return score_refreshed(view, action);
}

double EigPolicy::score_refreshed(const AgentView& view, int action) const {
  double s = 0;
  for (int c : view.actions.cells(action)) s += gain_[static_cast<size_t>(c)];
  if (travel_weight_ > 0.0) {
    s -= travel_weight_ * view.cost.travel_s(view.actions.grid(), view.position, view.actions.action(action).cell);
  }
  return s;
}

int EigPolicy::decide(const AgentView& view, Rng& rng) {
  refresh(view.belief);
  if (travel_weight_ == 0.0) return argmax_cell_sum(view.actions, gain_.data(), rng);
  ArgmaxTies best(rng);
  for (int a = 0; a < view.actions.size(); ++a) best.offer(a, score_refreshed(view, a));
  return best.best();
}

void register_eig_policy(PolicyRegistry& registry) {
  registry.add("eig", "greedy expected information gain (eig.form: gaussian | bernoulli)",
               [](const PolicyContext& ctx) {
                 return std::make_unique<EigPolicy>(parse_eig_form(ctx.config_as<PolicyLayerConfig>().eig.form, "eig.form"));
               });
  // The observation-aware form under its own name, so one table can show both forms.
  registry.add("eig_bernoulli", "greedy expected entropy drop of the per-cell target probabilities (eig.form: bernoulli)",
               [](const PolicyContext&) { return std::make_unique<EigPolicy>(EigForm::kBernoulli); });
  registry.add("eig_travel", "greedy expected information gain less eig.travel_weight per second of travel (eig.travel_form, else eig.form)",
               [](const PolicyContext& ctx) {
                 const auto& eig = ctx.config_as<PolicyLayerConfig>().eig;
                 return std::make_unique<EigPolicy>(eig.travel_form.empty() ? parse_eig_form(eig.form, "eig.form")
                                                                       : parse_eig_form(eig.travel_form, "eig.travel_form"),
                                                    eig.travel_weight);
               });
}

}  // namespace cdas
