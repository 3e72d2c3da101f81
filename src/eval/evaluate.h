// `cdas evaluate`: the same trials for every policy, run in parallel, summarised into
// results.json, curves.csv and plots.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "policies/policy.h"

namespace cdas {

struct Stat {
  double mean = 0;
  double se = 0;   // standard error of the mean (sample sd / sqrt(count)); 0 when count < 2
  int count = 0;
};

Stat mean_and_se(const std::vector<double>& values);

struct PolicySummary {
  std::string policy;
  std::vector<double> recovery_mean;       // index T = 0..max_measurements
  std::vector<double> recovery_se;
  std::vector<int> first_recovery;         // per trial; -1 when never recovered
  std::vector<double> cost_to_recovery_s;  // per trial; -1 when never recovered
  Stat measurements_to_recovery;           // over the trials that recovered
  Stat cost_to_recovery;                   // over the trials that recovered
  int recovered_trials = 0;
  double decision_mean_s = 0;
  double decision_p95_s = 0;
  long long decisions = 0;
};

struct EvaluateOptions {
  std::string trace_path;  // empty: no trace
  bool progress = true;
};

// Runs every policy of config.eval.policies on config.eval.trials trials. Trial i has the same
// targets, start cells and random streams for every policy, whatever the thread count.
std::vector<PolicySummary> evaluate_policies(const Config& config, const PolicyRegistry& registry,
                                             const EvaluateOptions& options = {});

// Writes results.json, curves.csv and config.yaml to config.eval.out_dir (atomically).
void write_evaluation(const Config& config, const std::vector<PolicySummary>& summaries);

// A markdown table of the summaries, for the terminal and the README.
std::string summary_table(const Config& config, const std::vector<PolicySummary>& summaries);

// Draws recovery.png and cost.png beside results.json with /usr/bin/python3 and matplotlib.
// Returns false (and logs why) when that is not possible.
bool draw_plots(const std::string& out_dir, const std::string& scripts_dir);

}  // namespace cdas
