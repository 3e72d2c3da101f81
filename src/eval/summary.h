// Summaries of evaluation trials: the recovery curve, the censored metrics that count every
// trial, paired differences against a reference policy, and the results files. A summary is a
// pure function of its per-trial records, so shards of an evaluation merge into the same
// results as one run.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "eval/eval_config.h"

namespace cdas {

struct Stat {
  double mean = 0;
  double se = 0;   // standard error of the mean (sample sd / sqrt(count)); 0 when count < 2
  int count = 0;
};

Stat mean_and_se(const std::vector<double>& values);

// What one trial of one policy leaves behind.
struct TrialRecord {
  int trial = 0;                        // global trial index (seeds derive from it)
  std::vector<std::uint8_t> recovered;  // index T = 0..max_measurements
  int first_recovery = -1;              // smallest T with recovery, or -1
  double cost_to_recovery_s = -1;       // team cost at first_recovery, or -1
  double cost_at_end_s = 0;             // team cost of all max_measurements measurements
  std::vector<double> decision_s;       // wall time of every decision
};

// The censored metrics of one trial: every trial counts. A trial that never recovers is charged
// max_measurements + 1 measurements and the cost it spent by the last one.
double censored_measurements(const TrialRecord& r);
double censored_cost_s(const TrialRecord& r);
// Area under the recovery curve: the fraction of T = 1..max_measurements at which the trial's
// pooled estimate was a full recovery (1 for recovery at the first look that stays).
double recovery_auc(const TrialRecord& r);
// The cost with failure charged the budget B: min(cost at first recovery, B), and B for a trial
// that never recovers. Its mean is the area above the recovery-within-budget curve on [0, B], so a
// policy that stops moving without recovering is no longer cheap.
double budgeted_cost_s(const TrialRecord& r, double budget_s);

// Paired differences policy - reference over the same trials.
struct PairedDelta {
  std::string reference;  // empty when there is none
  Stat measurements, cost_s, auc;
  Stat budgeted_cost_s;  // when the summaries have a budget
};

struct PolicySummary {
  std::string policy;
  std::vector<TrialRecord> trials;         // in trial order
  std::vector<double> recovery_mean;       // index T = 0..max_measurements
  std::vector<double> recovery_se;
  std::vector<int> first_recovery;         // per trial; -1 when never recovered
  std::vector<double> cost_to_recovery_s;  // per trial; -1 when never recovered
  Stat measurements_to_recovery;           // over the trials that recovered
  Stat cost_to_recovery;                   // over the trials that recovered
  Stat censored_measurements;              // over every trial
  Stat censored_cost;                      // over every trial
  Stat auc;                                // over every trial
  double cost_budget_s = 0;                // the budget of budgeted_cost; 0: not computed
  Stat budgeted_cost;                      // over every trial
  PairedDelta paired;                      // against eval.reference; empty reference: none
  int recovered_trials = 0;
  double decision_mean_s = 0;
  double decision_p95_s = 0;
  long long decisions = 0;
};

// Every statistic of one policy from its trial records (in trial order); the budgeted cost when
// cost_budget_s > 0 (EvalLayerConfig::cost_horizon_s).
PolicySummary summarize_policy(const std::string& policy, std::vector<TrialRecord> trials, double cost_budget_s = 0);

// Fills `paired` of every summary against `reference` (skipped when it is empty or not among the
// summaries). Throws when the summaries do not hold the same trials.
void pair_against(std::vector<PolicySummary>& summaries, const std::string& reference);

// Where a sharded run writes, and what results.json records of it.
struct ShardInfo {
  int index = 0, count = 1;
  int first_trial = 0, trials = 0;  // this shard's trial range
};

// Refuses `dir` as the results folder `command` writes (InputError naming it): a path that is not
// a folder, one of `inputs` (shard folders), or a folder that holds files but no cdas
// results.json (someone else's). A folder with cdas results is rewritten: a rerun replaces them.
void check_results_output(const std::string& command, const std::string& dir, const std::vector<std::string>& inputs = {});

// The text of results.json.
std::string results_json(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries, const ShardInfo& shard);

// Writes results.json, curves.csv and config.yaml to `dir` (atomically).
void write_evaluation(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries, const std::string& dir,
                      const ShardInfo& shard);
void write_evaluation(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries);

// A markdown table of the summaries, for the terminal and the README.
std::string summary_table(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries);

// Reads the results.json of shards (any order), checks that they share their config and cover
// every trial once, and writes the merged results, curves and config to out_dir. Returns the
// resolved config and the merged summaries.
struct MergedEvaluation {
  std::shared_ptr<EvalLayerConfig> config;  // as read by `parse` (config/config.h: a Config)
  std::vector<PolicySummary> summaries;
};
MergedEvaluation merge_evaluations(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                                   const ConfigParser& parse);

// `cdas compare`: one policy from each of several evaluations of the same trials (for example
// D-AS with round-0 and round-1 models, or at 8 and 32 sampling steps), paired against the first.
// The runs must share the seed, the setting (grid, sensing, targets, team, cost, recovery), the
// trial count and max_measurements, and their reference policy (EIG by default, which depends on
// the trial alone) must have the same records.
struct RunPolicy {
  std::string path;    // a results.json
  std::string policy;
};
RunPolicy parse_run_policy(const std::string& arg);  // "RESULTS:POLICY"; RESULTS a file or its folder
struct ComparedRun {
  RunPolicy source;
  PolicySummary summary;
  Stat delta_measurements, delta_cost_s;  // this run minus the first, paired (zero for the first)
  Stat delta_budgeted_cost_s;             // the same for the budgeted cost, when every run has one budget
};
std::vector<ComparedRun> compare_runs(const std::vector<RunPolicy>& runs);
std::string comparison_table(const std::vector<ComparedRun>& runs);
// The same comparison for scripts: {"runs": [{path, policy, base, trials, censored_measurements,
// censored_cost_s, delta_measurements, delta_cost_s}]}, each statistic {mean, se, count}; the base's
// deltas are null. When every run carries the same cost budget, the budgeted cost and its delta too
// (budgeted_cost_s with its budget_s, delta_budgeted_cost_s), in the table as two more columns.
std::string comparison_json(const std::vector<ComparedRun>& runs);

}  // namespace cdas

