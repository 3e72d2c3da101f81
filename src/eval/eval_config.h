// The evaluation's config section (eval.*).
#pragma once

#include <string>
#include <vector>

#include "policies/policy_config.h"

namespace cdas {

struct EvalConfig {
  int trials = 20;
  int max_measurements = 16;
  std::vector<std::string> policies = {"eig", "ts", "random"};
  std::string out_dir = "runs/eval";
  bool plots = true;  // draw PNGs with /usr/bin/python3 + matplotlib when available
  // Policies are compared against this one by paired differences over the same trials; empty:
  // none. Hyper-parameters are chosen on tuning seeds (seed: 1), tables report test seeds (seed: 0).
  std::string reference = "eig";
  // Stop a trial at its first full recovery. The censored measurements and cost are unchanged;
  // the recovery curve (and its area) then counts a recovered trial as recovered from there on,
  // which is exact unless a later look would have lost the estimate. Saves most of a learned
  // planner's decisions.
  bool stop_at_recovery = false;
  // The cost horizon B (s): a trial not recovered within team cost B is charged B (the budgeted
  // cost, min(cost at first recovery, B)). 0: max_measurements looks that each cross the grid's
  // diameter, the most a team can spend within the measurement horizon.
  double cost_budget_s = 0;
  template <class V>
  void visit(V& v) {
    v.field("trials", trials, int_range(1, 1000000),
            "trials per policy (the same trials for every policy)");
    v.field("max_measurements", max_measurements, int_range(1, 1000000),
            "team measurements per trial; a trial not recovered by then is censored");
    v.field("policies", policies, nonempty_list(),
            "policy names to evaluate (cdas policies lists them)");
    v.field("out_dir", out_dir, nonempty_string("a non-empty path"),
            "output folder for results.json, curves.csv, config.yaml and plots");
    v.field("plots", plots, any_bool(),
            "draw recovery, cost and recovery-by-cost plots with matplotlib");
    v.field("stop_at_recovery", stop_at_recovery, any_bool(),
            "end a trial at its first full recovery (censored metrics unchanged)");
    v.field("cost_budget_s", cost_budget_s, real_range(0, 1e12),
            "cost horizon (s): a trial not recovered within it is charged it; 0 = max_measurements looks "
            "across the grid's diameter");
    v.field("reference", reference,
            Constraint<std::string>{[](const std::string&) { return true; }, "a policy name, or empty for none"},
            "policy every paired difference is taken against; empty = none");
  }
};

struct EvalLayerConfig : virtual PolicyLayerConfig {
  EvalLayerConfig() = default;
  EvalLayerConfig(const EvalLayerConfig&) = default;  // copied, never moved (see CoreLayerConfig)
  EvalLayerConfig& operator=(const EvalLayerConfig&) = default;
  EvalConfig eval;

  // No policy listed twice; throws ConfigError naming eval.policies.
  void validate_eval() const;
  // eval.cost_budget_s, or when it is 0 max_measurements x (diameter x cell_size_m / speed_mps + sensing_s).
  double cost_horizon_s() const;
};

}  // namespace cdas
