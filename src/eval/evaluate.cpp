#include "eval/evaluate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "core/files.h"
#include "core/limits.h"
#include "core/parallel.h"
#include "core/process.h"
#include "core/progress.h"
#include "core/rng.h"
#include "sim/team.h"
#include "eval/eval_config.h"

namespace cdas {

namespace {

// The first line of a trial's trace: its setting and its hidden truth, for viewers (cdas view).
std::string trace_header(const EvalLayerConfig& config, const std::string& policy, int trial, const Scenario& scenario) {
  nlohmann::ordered_json j;
  j["type"] = "trial";
  j["schema"] = kTraceSchema;
  j["trial"] = trial;
  j["policy"] = policy;
  j["seed"] = config.seed;
  j["grid"] = {{"rows", config.grid.rows}, {"cols", config.grid.cols}};
  j["agents"] = config.team.agents;
  j["targets"] = scenario.targets;
  j["starts"] = scenario.starts;
  j["sensing"] = {{"sigma", config.sensing.sigma}, {"fov_depth", config.sensing.fov_depth}};
  j["team"] = {{"p_drop", config.team.p_drop}, {"delay_s", config.team.delay_s}};
  j["cost"] = {{"cell_size_m", config.cost.cell_size_m}, {"speed_mps", config.cost.speed_mps},
               {"sensing_s", config.cost.sensing_s}};
  j["recovery"] = config.recovery.rule;
  j["max_measurements"] = config.eval.max_measurements;
  return j.dump() + "\n";
}

// Collects the JSON lines of one trial's trace: its header, then one line per measurement.
class TraceObserver final : public TeamObserver {
 public:
  TraceObserver(const ActionTable& actions, int trial, std::string header)
      : lines(std::move(header)), actions_(actions), trial_(trial) {}
  void on_measurement(const StepRecord& r) override {
    const Grid& g = actions_.grid();
    const auto& act = actions_.action(r.action);
    nlohmann::ordered_json j;
    j["type"] = "measurement";
    j["trial"] = trial_;
    j["t"] = r.t;
    j["agent"] = r.agent;
    j["time_s"] = r.time_s;
    j["action"] = {{"row", g.row(act.cell)}, {"col", g.col(act.cell)}, {"dir", act.dir}};
    j["cells"] = std::vector<int>(r.cells.begin(), r.cells.end());
    j["y"] = std::vector<double>(r.y, r.y + r.cells.size);
    const auto& m = r.agent_belief->mean();
    const auto& v = r.agent_belief->var();
    j["mean"] = std::vector<double>(m.data(), m.data() + m.size());
    j["var"] = std::vector<double>(v.data(), v.data() + v.size());
    j["recovered"] = r.recovered;
    j["cost_s"] = r.agent_cost_s;
    lines += j.dump() + "\n";
  }
  std::string lines;

 private:
  const ActionTable& actions_;
  int trial_;
};

std::string trace_path_for(const std::string& path, const std::string& policy, bool several) {
  if (!several) return path;
  std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "." + policy + p.extension().string())).string();
}

// A trace replaces only a file that is empty or a cdas trace (its first line a trial's header, or a
// measurement of a trace written before the headers).
void check_trace_output(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return;
  if (!fs::is_regular_file(st))
    throw InputError("--trace '" + path + "': exists and is not a regular file; choose a new file");
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  if (first.empty()) return;
  const auto j = nlohmann::json::parse(first, nullptr, false);
  const bool header = j.is_object() && j.value("type", "") == "trial" && j.contains("schema");
  const bool earlier_format = j.is_object() && j.contains("trial") && j.contains("t") && j.contains("action");
  if (!header && !earlier_format)
    throw InputError("--trace '" + path + "': exists and is not a cdas trace; choose a new file");
}

}  // namespace

ShardInfo shard_trials(int trials, int shard_index, int shard_count) {
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    throw ConfigError("--shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count) +
                      ": expected i/N with 0 <= i < N");
  if (shard_count > trials)
    throw ConfigError("--shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count) +
                      ": more shards than eval.trials = " + std::to_string(trials));
  ShardInfo s;
  s.index = shard_index;
  s.count = shard_count;
  const auto bound = [&](int i) { return static_cast<int>(static_cast<std::int64_t>(trials) * i / shard_count); };
  s.first_trial = bound(shard_index);
  s.trials = bound(shard_index + 1) - s.first_trial;
  return s;
}

namespace {

void check_policies(const EvalLayerConfig& config, const PolicyRegistry& registry) {
  for (const auto& name : config.eval.policies) registry.require(config.source, "eval.policies", name);
  const std::string& ref = config.eval.reference;
  if (!ref.empty()) registry.require(config.source, "eval.reference", ref);
  if (!ref.empty() && std::find(config.eval.policies.begin(), config.eval.policies.end(), ref) == config.eval.policies.end())
    spdlog::warn("eval.reference '{}' is not among eval.policies: no paired differences", ref);
}

TrialRecord record_of(int trial, EpisodeResult&& e) {
  TrialRecord r;
  r.trial = trial;
  r.first_recovery = e.first_recovery;
  r.cost_to_recovery_s = e.cost_to_recovery_s;
  r.cost_at_end_s = e.team_cost_s.empty() ? 0.0 : e.team_cost_s.back();
  r.recovered = std::move(e.recovered);
  r.decision_s = std::move(e.decision_s);
  return r;
}

}  // namespace

TeamSettings trial_settings(const EvalLayerConfig& config) {
  TeamSettings settings = TeamSettings::from_config(config);
  settings.stop_at_recovery = config.eval.stop_at_recovery;
  return settings;
}

std::vector<PolicySummary> evaluate_policies(const EvalLayerConfig& config, const PolicyRegistry& registry,
                                             const EvaluateOptions& options) {
  check_policies(config, registry);
  const ShardInfo shard = shard_trials(config.eval.trials, options.shard_index, options.shard_count);
  const Grid grid{config.grid.rows, config.grid.cols};
  const ActionTable actions(grid, config.sensing.fov_depth);
  const TeamSettings settings = trial_settings(config);
  const TeamSimulator sim(actions, settings);
  const int P = static_cast<int>(config.eval.policies.size());
  const int N = shard.trials;
  const int M = config.eval.max_measurements;
  const auto seed = static_cast<std::uint64_t>(config.seed);

  std::vector<EpisodeResult> episodes(static_cast<size_t>(P) * static_cast<size_t>(N));
  if (!options.trace_path.empty()) {
    for (const auto& name : config.eval.policies)
      check_trace_output(trace_path_for(options.trace_path, name, config.eval.policies.size() > 1));
    // The trace is held until the last trial ends: a line per measurement carries the belief's mean
    // and variance, about 20 characters a number.
    const double line_bytes = 2.0 * 20.0 * config.grid.rows * config.grid.cols + 300.0;
    check_memory(line_bytes * P * N * config.eval.max_measurements,
                 "--trace of " + std::to_string(P) + " policies x " + std::to_string(N) + " trials x " +
                     std::to_string(config.eval.max_measurements) + " measurements",
                 "fewer eval.trials, or --shard i/N to trace one part at a time");
  }
  std::vector<std::string> traces(options.trace_path.empty() ? 0 : episodes.size());
  Progress progress("evaluate", static_cast<std::int64_t>(episodes.size()), "trials");
  if (!options.progress) progress.finish();

  std::mutex on_trial_lock;
  std::int64_t trials_done = 0;
  auto run_job = [&](std::int64_t job) {
    const int p = static_cast<int>(job / N), trial = shard.first_trial + static_cast<int>(job % N);
    const auto ut = static_cast<std::uint64_t>(trial);
    const Scenario scenario = indexed_scenario(grid, config.targets.k, settings.agents, seed, ut);
    const PolicyContext ctx{config, actions, trial};
    std::vector<std::unique_ptr<Policy>> owned;
    std::vector<Policy*> team;
    for (int j = 0; j < settings.agents; ++j) {
      owned.push_back(registry.create(config.eval.policies[static_cast<size_t>(p)], ctx));
      team.push_back(owned.back().get());
    }
    std::unique_ptr<TraceObserver> trace;
    if (!traces.empty())
      trace = std::make_unique<TraceObserver>(actions, trial,
                                              trace_header(config, config.eval.policies[static_cast<size_t>(p)], trial, scenario));
    episodes[static_cast<size_t>(job)] = sim.run(scenario, team, M, indexed_episode_seed(seed, ut), trace.get());
    if (trace) traces[static_cast<size_t>(job)] = std::move(trace->lines);
    if (options.progress) progress.advance();
    if (options.on_trial) {
      const std::lock_guard<std::mutex> lock(on_trial_lock);
      options.on_trial(++trials_done, static_cast<std::int64_t>(episodes.size()));
    }
  };
  parallel_for(0, static_cast<std::int64_t>(P) * N, config.resolved_threads(), run_job);
  progress.finish();

  std::vector<PolicySummary> out;
  for (int p = 0; p < P; ++p) {
    std::vector<TrialRecord> records;
    for (int i = 0; i < N; ++i)
      records.push_back(record_of(shard.first_trial + i, std::move(episodes[static_cast<size_t>(p * N + i)])));
    out.push_back(summarize_policy(config.eval.policies[static_cast<size_t>(p)], std::move(records), config.cost_horizon_s()));
  }
  pair_against(out, config.eval.reference);

  if (!options.trace_path.empty()) {
    for (int p = 0; p < P; ++p) {
      const auto& name = config.eval.policies[static_cast<size_t>(p)];
      std::string text;
      for (int i = 0; i < N; ++i) text += traces[static_cast<size_t>(p * N + i)];
      const std::string path = trace_path_for(options.trace_path, name, P > 1);
      write_file_atomic(path, text);
      spdlog::info("trace of '{}' written to {}", name, path);
    }
  }
  return out;
}

bool draw_plots(const std::string& out_dir, const std::string& scripts_dir) {
  return run_plot_script(scripts_dir + "/plot_eval.py", {out_dir + "/results.json", out_dir}, "plots");
}

}  // namespace cdas
