#include "datasets/labels.h"

#include <algorithm>

namespace cdas {

double RewardLabeler::label(const KalmanBelief& b, const ActionTable& actions, int action, Rng& rng) {
  const int n = b.cells();
  const CellSpan cells = actions.cells(action);
  const double s2 = b.sigma() * b.sigma();
  est_.resize(static_cast<size_t>(n));
  sensed_.assign(static_cast<size_t>(n), 0);
  for (int c : cells) sensed_[static_cast<size_t>(c)] = 1;
  for (int i = 0; i < n; ++i) est_[static_cast<size_t>(i)] = b.log_odds(i) > 0.0;
  int matches = 0;
  for (int m = 0; m < samples_; ++m) {
    thompson_sample(b, sampler_, rng, sample_);
    bool match = true;
    if (rule_ == RecoveryRule::kProbability) {
      // Unsensed cells keep their estimate; sensed cells get one simulated look each.
      for (int i = 0; i < n && match; ++i)
        if (!sensed_[static_cast<size_t>(i)]) match = est_[static_cast<size_t>(i)] == (sample_[static_cast<size_t>(i)] > 0.5);
      for (int k = 0; k < cells.size; ++k) {
        const int c = cells[k];
        const double truth = sample_[static_cast<size_t>(c)];
        const double y = truth + b.sigma() * rng.normal();  // drawn even after a mismatch: fixed stream use
        const bool claimed = b.log_odds(c) + (y - 0.5) / s2 > 0.0;
        match = match && claimed == (truth > 0.5);
      }
    } else {
      mean_.assign(b.mean().data(), b.mean().data() + n);
      for (int k = 0; k < cells.size; ++k) {
        const int c = cells[k];
        const double y = sample_[static_cast<size_t>(c)] + b.sigma() * rng.normal();
        const double v = b.var()[c];
        mean_[static_cast<size_t>(c)] += v / (v + s2) * (y - mean_[static_cast<size_t>(c)]);
      }
      const double half = 0.5 * *std::max_element(mean_.begin(), mean_.end());
      for (int i = 0; i < n && match; ++i) match = (mean_[static_cast<size_t>(i)] > half) == (sample_[static_cast<size_t>(i)] > 0.5);
    }
    matches += match;
  }
  return 2.0 * matches / samples_ - 1.0;
}

}  // namespace cdas
