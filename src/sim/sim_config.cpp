#include "sim/sim_config.h"

namespace cdas {

void SimLayerConfig::validate_sim() const {
  const long long n = static_cast<long long>(grid.rows) * grid.cols;
  if (n < 2)
    throw ConfigError(source + ": keys 'grid.rows' x 'grid.cols': expected at least 2 cells, got " +
                      std::to_string(n));
  if (targets.k > n)
    throw ConfigError(source + ": key 'targets.k': expected at most grid.rows*grid.cols = " + std::to_string(n) +
                      " targets, got " + std::to_string(targets.k));
}

}  // namespace cdas
