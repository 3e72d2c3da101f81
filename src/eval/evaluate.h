// `cdas evaluate`: the same trials for every policy, run in parallel, summarised into
// results.json, curves.csv and plots (summary.h).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "eval/eval_config.h"
#include "eval/summary.h"
#include "sim/policy.h"
#include "sim/team.h"

namespace cdas {

// The --trace format: per trial, a header line {"type": "trial", "schema", setting, targets, starts}
// then one {"type": "measurement", ...} line per measurement (docs/cli.md).
inline constexpr const char* kTraceSchema = "cdas.trace/2";

struct EvaluateOptions {
  std::string trace_path;  // empty: no trace
  bool progress = true;
  int shard_index = 0;     // run the shard_index-th of shard_count contiguous parts of the trials
  int shard_count = 1;
  // Called after every finished trial (from the worker that ran it, one call at a time).
  std::function<void(std::int64_t done, std::int64_t total)> on_trial;
};

// The trials of shard i of N: a contiguous range [first, first + count) of 0..trials-1.
ShardInfo shard_trials(int trials, int shard_index, int shard_count);

// The team settings of an evaluation's trials: the simulator's, with eval.stop_at_recovery.
TeamSettings trial_settings(const EvalLayerConfig& config);

// Runs every policy of config.eval.policies on config.eval.trials trials (or the shard's part of
// them). Trial i has the same targets, start cells and random streams for every policy, whatever
// the thread count or sharding. The summaries are paired against config.eval.reference.
std::vector<PolicySummary> evaluate_policies(const EvalLayerConfig& config, const PolicyRegistry& registry,
                                             const EvaluateOptions& options = {});

// Draws recovery.png, cost.png and recovery_by_cost.png beside results.json with /usr/bin/python3 and matplotlib.
// Returns false (and logs why) when that is not possible.
bool draw_plots(const std::string& out_dir, const std::string& scripts_dir);

}  // namespace cdas
