#include "policies/gain_maps.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>
#include <vector>

namespace cdas {

namespace {
// Below this (nats) the normalised maps would only show the table's rounding.
constexpr double kNothingToGain = 1e-9;
}  // namespace

GainMaps::GainMaps(double sigma, const Grid& grid, int fov_depth) : table_(BernoulliGainTable::shared(sigma)), actions_(grid, fov_depth) {}

std::shared_ptr<const GainMaps> GainMaps::shared(double sigma, const Grid& grid, int fov_depth) {
  static std::mutex mutex;
  static std::map<std::tuple<double, int, int, int>, std::shared_ptr<const GainMaps>> built;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = built[{sigma, grid.rows, grid.cols, fov_depth}];
  if (!slot) slot = std::make_shared<const GainMaps>(sigma, grid, fov_depth);
  return slot;
}

namespace {
// A cell's Kalman statistics from its float mean and variance: k looks with observations summing to S.
struct CellLooks {
  double looks;  // a whole number
  double sum_y;
};
CellLooks cell_looks(float mean, float var, double s2, double prior) {
  const double looks = std::max(0.0, std::round(s2 / static_cast<double>(var) - 1.0));
  return {looks, static_cast<double>(mean) * (1.0 + looks) - prior};
}
}  // namespace

void GainMaps::log_odds(const float* mean, const float* var, double* out) const {
  const int n = actions_.grid().cells();
  const double s2 = table_->sigma() * table_->sigma();
  const double prior = 1.0 / n;
  const double logit_prior = std::log(prior / (1.0 - prior));
  for (int i = 0; i < n; ++i) {
    const CellLooks c = cell_looks(mean[i], var[i], s2, prior);
    out[i] = logit_prior + (c.sum_y - 0.5 * c.looks) / s2;
  }
}

void GainMaps::action_gains(const float* mean, const float* var, std::vector<double>& gain) const {
  const int n = actions_.grid().cells();
  std::vector<double> cell_gain(static_cast<size_t>(n));
  log_odds(mean, var, cell_gain.data());
  for (double& g : cell_gain) g = (*table_)(g);
  gain.assign(static_cast<size_t>(actions_.size()), 0.0);
  for (int a = 0; a < actions_.size(); ++a)
    for (int c : actions_.cells(a)) gain[static_cast<size_t>(a)] += cell_gain[static_cast<size_t>(c)];
}

KalmanBelief GainMaps::belief(const float* mean, const float* var) const {
  const int n = actions_.grid().cells();
  const double sigma = table_->sigma(), s2 = sigma * sigma, prior = 1.0 / n;
  KalmanBelief b(n, sigma);
  for (int i = 0; i < n; ++i) {
    const CellLooks c = cell_looks(mean[i], var[i], s2, prior);
    for (int k = 0; k < c.looks; ++k) b.observe(i, c.sum_y / c.looks);
  }
  return b;
}

void GainMaps::compute(const float* mean, const float* var, float* out) const {
  const int n = actions_.grid().cells();
  std::vector<double> gain;
  action_gains(mean, var, gain);
  const double best = gain.empty() ? 0.0 : *std::max_element(gain.begin(), gain.end());
  std::fill(out, out + kChannels * n, 0.0f);
  if (!(best > kNothingToGain)) return;
  for (int a = 0; a < actions_.size(); ++a) {
    const SensingAction& act = actions_.action(a);
    out[act.dir * n + act.cell] = static_cast<float>(gain[static_cast<size_t>(a)] / best);
  }
}

}  // namespace cdas
