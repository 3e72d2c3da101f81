#include "policies/plan_gain.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdas {

double PlanGain::cell_gain(const KalmanBelief& belief, int cell, int looks) {
  const double sigma = belief.sigma();
  auto gain = [&] {
    return form_ == EigForm::kGaussian
               ? 0.5 * std::log1p(looks * belief.var()[cell] / (sigma * sigma))
               : EigPolicy::bernoulli_cell_gain(belief.log_odds(cell), sigma / std::sqrt(static_cast<double>(looks)));
  };
  if (looks > max_looks_) return gain();
  const size_t at = static_cast<size_t>(cell) * static_cast<size_t>(max_looks_ + 1) + static_cast<size_t>(looks);
  double& g = cached_[at];
  if (std::isnan(g)) g = gain();
  return g;
}

double PlanGain::operator()(const KalmanBelief& belief, const ActionTable& table, const int* actions, int H,
                            double discount) {
  const int n = belief.cells();
  // An action senses each of its cells once, so a plan looks at a cell at most H times.
  const int most = H;
  if (cached_.empty() || most > max_looks_ || static_cast<int>(looks_.size()) != n) {
    max_looks_ = std::max(max_looks_, most);
    cached_.assign(static_cast<size_t>(n) * static_cast<size_t>(max_looks_ + 1), std::numeric_limits<double>::quiet_NaN());
    looks_.assign(static_cast<size_t>(n), 0);
  }
  touched_.clear();
  double gain = 0;
  if (discount == 1.0) {  // the whole plan's gain, one term per cell
    for (int h = 0; h < H; ++h)
      for (int c : table.cells(actions[h]))
        if (looks_[static_cast<size_t>(c)]++ == 0) touched_.push_back(c);
    for (int c : touched_) gain += cell_gain(belief, c, looks_[static_cast<size_t>(c)]);
  } else {
    double weight = 1.0;
    for (int h = 0; h < H && weight > 0.0; ++h, weight *= discount) {
      double marginal = 0;
      for (int c : table.cells(actions[h])) {
        int& k = looks_[static_cast<size_t>(c)];
        if (k == 0) touched_.push_back(c);
        marginal += cell_gain(belief, c, k + 1) - (k > 0 ? cell_gain(belief, c, k) : 0.0);
        ++k;
      }
      gain += weight * marginal;
    }
  }
  for (int c : touched_) looks_[static_cast<size_t>(c)] = 0;
  return gain;
}

}  // namespace cdas
