#include "eval/eval_config.h"

#include <set>

namespace cdas {

double EvalLayerConfig::cost_horizon_s() const {
  if (eval.cost_budget_s > 0) return eval.cost_budget_s;
  const double diameter = (grid.rows - 1) + (grid.cols - 1);
  return eval.max_measurements * (diameter * cost.cell_size_m / cost.speed_mps + cost.sensing_s);
}

void EvalLayerConfig::validate_eval() const {
  std::set<std::string> seen;
  for (const auto& p : eval.policies)
    if (!seen.insert(p).second)
      throw ConfigError(source + ": key 'eval.policies': policy '" + p + "' is listed twice");
}

}  // namespace cdas
