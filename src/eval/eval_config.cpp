#include "eval/eval_config.h"

#include <set>

namespace cdas {

void EvalLayerConfig::validate_eval() const {
  std::set<std::string> seen;
  for (const auto& p : eval.policies)
    if (!seen.insert(p).second)
      throw ConfigError(source + ": key 'eval.policies': policy '" + p + "' is listed twice");
}

}  // namespace cdas
