#include "sim/belief.h"

#include "core/rng.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cdas {

KalmanBelief::KalmanBelief(int cells, double sigma)
    : sigma_(sigma), sigma2_(sigma * sigma), inv_sigma2_(1.0 / (sigma * sigma)) {
  if (cells < 1) throw std::invalid_argument("KalmanBelief: needs at least one cell");
  if (!(sigma > 0)) throw std::invalid_argument("KalmanBelief: sigma must be positive");
  mean_ = Eigen::ArrayXd::Constant(cells, 1.0 / cells);
  var_ = Eigen::ArrayXd::Constant(cells, sigma2_);
  const double prior = 1.0 / cells;
  log_odds_.assign(static_cast<size_t>(cells), std::log(prior / (1.0 - prior)));
  looks_.assign(static_cast<size_t>(cells), 0);
}

double KalmanBelief::probability(int cell) const {
  const double z = log_odds(cell);
  return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
}

Eigen::ArrayXd KalmanBelief::probabilities() const {
  Eigen::ArrayXd p(cells());
  for (int i = 0; i < cells(); ++i) p[i] = probability(i);
  return p;
}

RecoveryRule parse_recovery_rule(const std::string& name) {
  if (name == "probability") return RecoveryRule::kProbability;
  if (name == "relative") return RecoveryRule::kRelative;
  throw std::invalid_argument("recovery.rule: expected one of probability, relative, got '" + name + "'");
}

TsSampler parse_ts_sampler(const std::string& name) {
  if (name == "bernoulli") return TsSampler::kBernoulli;
  if (name == "gaussian") return TsSampler::kGaussian;
  throw std::invalid_argument("sampler: expected one of bernoulli, gaussian, got '" + name + "'");
}

void thompson_sample(const KalmanBelief& belief, TsSampler sampler, Rng& rng, std::vector<double>& out) {
  const int n = belief.cells();
  out.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (sampler == TsSampler::kBernoulli) {
      out[static_cast<size_t>(i)] = rng.bernoulli(belief.probability(i)) ? 1.0 : 0.0;
    } else {
      const double draw = belief.mean()[i] + std::sqrt(belief.var()[i]) * rng.normal();
      out[static_cast<size_t>(i)] = draw > 0.5 ? 1.0 : 0.0;
    }
  }
}

TsCut parse_ts_cut(const std::string& name) {
  if (name == "relative") return TsCut::kRelative;
  if (name == "absolute") return TsCut::kAbsolute;
  throw std::invalid_argument("cut: expected one of relative, absolute, got '" + name + "'");
}

void thompson_sample_relative(const KalmanBelief& belief, Rng& rng, std::vector<double>& out) {
  const int n = belief.cells();
  out.resize(static_cast<size_t>(n));
  double top = 0;
  for (int i = 0; i < n; ++i) {
    const double draw = std::max(0.0, belief.mean()[i] + std::sqrt(belief.var()[i]) * rng.normal());
    out[static_cast<size_t>(i)] = draw;
    top = std::max(top, draw);
  }
  for (auto& v : out) v = top > 0 && v > 0.5 * top ? 1.0 : 0.0;
}

std::vector<std::uint8_t> estimated_support(const KalmanBelief& belief, RecoveryRule rule) {
  const int n = belief.cells();
  std::vector<std::uint8_t> est(static_cast<size_t>(n), 0);
  if (rule == RecoveryRule::kProbability) {
    for (int i = 0; i < n; ++i) est[static_cast<size_t>(i)] = belief.log_odds(i) > 0.0;
  } else {
    const double half = 0.5 * belief.mean().maxCoeff();
    for (int i = 0; i < n; ++i) est[static_cast<size_t>(i)] = belief.mean()[i] > half;
  }
  return est;
}

bool full_recovery(const KalmanBelief& belief, const std::vector<std::uint8_t>& truth, RecoveryRule rule) {
  const int n = belief.cells();
  if (rule == RecoveryRule::kProbability) {
    for (int i = 0; i < n; ++i)
      if ((belief.log_odds(i) > 0.0) != (truth[static_cast<size_t>(i)] != 0)) return false;
    return true;
  }
  const double half = 0.5 * belief.mean().maxCoeff();
  for (int i = 0; i < n; ++i)
    if ((belief.mean()[i] > half) != (truth[static_cast<size_t>(i)] != 0)) return false;
  return true;
}

}  // namespace cdas
