#include "policies/ts.h"

#include <cmath>

#include "policies/policy_config.h"
#include "policies/builtin.h"

namespace cdas {

namespace {
inline double cell_score(double beta, double mean, double var, double sigma2) {
  const double g = var / (var + sigma2);
  const double d = beta - mean;
  return (2.0 * g - g * g) * d * d - g * g * sigma2;
}
}  // namespace

double TsPolicy::score(const ActionTable& actions, const KalmanBelief& belief, const std::vector<double>& sample,
                       int action) {
  const double s2 = belief.sigma() * belief.sigma();
  double s = 0;
  for (int c : actions.cells(action))
    s += cell_score(sample[static_cast<size_t>(c)], belief.mean()[c], belief.var()[c], s2);
  return s;
}

int TsPolicy::decide(const AgentView& view, Rng& rng) {
  const KalmanBelief& b = view.belief;
  sample(b, rng, sample_);
  const int n = b.cells();
  const double s2 = b.sigma() * b.sigma();
  cell_score_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    cell_score_[static_cast<size_t>(i)] = cell_score(sample_[static_cast<size_t>(i)], b.mean()[i], b.var()[i], s2);
  return argmax_cell_sum(view.actions, cell_score_.data(), rng);
}

void register_ts_policy(PolicyRegistry& registry) {
  registry.add("ts", "Thompson sampling with the closed-form expected squared error (ts.cut, ts.sampler)",
               [](const PolicyContext& ctx) {
                 const TsConfig& c = ctx.config_as<PolicyLayerConfig>().ts;
                 return std::make_unique<TsPolicy>(parse_ts_sampler(c.sampler), parse_ts_cut(c.cut));
               });
}

}  // namespace cdas
