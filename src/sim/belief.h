// An agent's belief about the targets: a Kalman filter with prior N(1/n, sigma^2 I) under
// one-hot measurements, which keeps the covariance diagonal, so the belief is a per-cell mean
// and variance. The per-cell target probability uses the same sufficient statistics.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/actions.h"

namespace cdas {

class KalmanBelief {
 public:
  KalmanBelief() = default;
  KalmanBelief(int cells, double sigma);

  int cells() const { return static_cast<int>(mean_.size()); }
  double sigma() const { return sigma_; }

  // One noisy look at `cell` with observation y.
  void observe(int cell, double y) {
    const size_t i = static_cast<size_t>(cell);
    const double v = var_[cell];
    const double g = v / (v + sigma2_);
    mean_[cell] += g * (y - mean_[cell]);
    var_[cell] = (1.0 - g) * v;
    log_odds_[i] += (y - 0.5) * inv_sigma2_;
    ++looks_[i];
  }

  // One action's measurement: y[k] observes cells[k].
  void update(CellSpan cells, const double* y) {
    for (int k = 0; k < cells.size; ++k) observe(cells[k], y[k]);
    ++measurements_;
  }

  const Eigen::ArrayXd& mean() const { return mean_; }
  const Eigen::ArrayXd& var() const { return var_; }
  int looks(int cell) const { return looks_[static_cast<size_t>(cell)]; }
  int measurements() const { return measurements_; }

  // log p_i / (1 - p_i) = logit(1/n) + sum_k (y_ik - 1/2) / sigma^2.
  double log_odds(int cell) const { return log_odds_[static_cast<size_t>(cell)]; }
  double probability(int cell) const;
  Eigen::ArrayXd probabilities() const;

 private:
  double sigma_ = 1.0;
  double sigma2_ = 1.0;
  double inv_sigma2_ = 1.0;
  Eigen::ArrayXd mean_;
  Eigen::ArrayXd var_;
  std::vector<double> log_odds_;
  std::vector<int> looks_;
  int measurements_ = 0;
};

enum class RecoveryRule { kProbability, kRelative };
RecoveryRule parse_recovery_rule(const std::string& name);

// Estimated support as a {0,1} vector: p_i > 1/2 (kProbability) or mean_i > max(mean)/2 (kRelative).
std::vector<std::uint8_t> estimated_support(const KalmanBelief& belief, RecoveryRule rule);

// A Thompson draw of the truth, beta~ in {0,1}^n: per-cell Bernoulli(p_i) (kBernoulli), or a
// Gaussian posterior draw binarised at 1/2 (kGaussian, the paper-literal draw).
enum class TsSampler { kBernoulli, kGaussian };
TsSampler parse_ts_sampler(const std::string& name);
class Rng;
void thompson_sample(const KalmanBelief& belief, TsSampler sampler, Rng& rng, std::vector<double>& out);

// Where Thompson sampling cuts its draw: kRelative, the NATS authors' rule, draws the Gaussian
// posterior, clips it at 0 and keeps the cells above half its largest value (all zeros when every
// cell clips); kAbsolute cuts at 1/2 (thompson_sample above, by its sampler). With the N(1/n, .)
// prior an absolute cut leaves the draw all zeros in a third to a half of early decisions.
enum class TsCut { kRelative, kAbsolute };
TsCut parse_ts_cut(const std::string& name);
void thompson_sample_relative(const KalmanBelief& belief, Rng& rng, std::vector<double>& out);

// Full recovery: the estimated support equals the true support exactly.
bool full_recovery(const KalmanBelief& belief, const std::vector<std::uint8_t>& truth, RecoveryRule rule);

}  // namespace cdas
