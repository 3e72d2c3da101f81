#include "eval/evaluate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/files.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/stats.h"
#include "sim/team.h"

namespace cdas {

Stat mean_and_se(const std::vector<double>& values) {
  const SampleStats s = summarize(values);
  return {s.mean, s.se(), s.count};
}

namespace {

// Collects the JSON lines of one trial's trace.
class TraceObserver final : public TeamObserver {
 public:
  TraceObserver(const ActionTable& actions, int trial) : actions_(actions), trial_(trial) {}
  void on_measurement(const StepRecord& r) override {
    const Grid& g = actions_.grid();
    const auto& act = actions_.action(r.action);
    nlohmann::ordered_json j;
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

nlohmann::json stat_json(const Stat& s) {
  nlohmann::json j;
  j["count"] = s.count;
  if (s.count == 0) {
    j["mean"] = nullptr;
    j["se"] = nullptr;
  } else {
    j["mean"] = s.mean;
    j["se"] = s.count >= 2 ? nlohmann::json(s.se) : nlohmann::json(nullptr);
  }
  return j;
}

}  // namespace

std::vector<PolicySummary> evaluate_policies(const Config& config, const PolicyRegistry& registry,
                                             const EvaluateOptions& options) {
  for (const auto& name : config.eval.policies)
    if (!registry.contains(name)) {
      std::string known;
      for (const auto& n : registry.names()) known += (known.empty() ? "" : ", ") + n;
      throw ConfigError(config.source + ": key 'eval.policies': unknown policy '" + name + "'; known: " + known);
    }

  const Grid grid{config.grid.rows, config.grid.cols};
  const ActionTable actions(grid, config.sensing.fov_depth);
  const TeamSettings settings = TeamSettings::from_config(config);
  const TeamSimulator sim(actions, settings);
  const int P = static_cast<int>(config.eval.policies.size());
  const int N = config.eval.trials;
  const int M = config.eval.max_measurements;
  const auto seed = static_cast<std::uint64_t>(config.seed);

  std::vector<EpisodeResult> episodes(static_cast<size_t>(P) * static_cast<size_t>(N));
  std::vector<std::string> traces(options.trace_path.empty() ? 0 : episodes.size());
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  Progress progress("evaluate", static_cast<std::int64_t>(episodes.size()), "trials");
  if (!options.progress) progress.finish();

  // Policies that use every core themselves (LibTorch) run their trials one at a time, after the
  // others have run in parallel.
  std::vector<int> parallel_jobs, serial_jobs;
  for (int job = 0; job < P * N; ++job)
    (registry.parallel_trials(config.eval.policies[static_cast<size_t>(job / N)]) ? parallel_jobs : serial_jobs)
        .push_back(job);
  const std::vector<int>* jobs = &parallel_jobs;
  auto worker = [&]() {
    for (int k = next++; k < static_cast<int>(jobs->size()); k = next++) {
      const int job = (*jobs)[static_cast<size_t>(k)];
      {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (failure) return;
      }
      const int p = job / N, trial = job % N;
      try {
        const auto ut = static_cast<std::uint64_t>(trial);
        Rng scenario_rng(derive_seed(seed, {ut, static_cast<std::uint64_t>(Stream::kScenario)}));
        const Scenario scenario = sample_scenario(grid, config.targets.k, settings.agents, scenario_rng);
        const PolicyContext ctx{config, actions};
        std::vector<std::unique_ptr<Policy>> owned;
        std::vector<Policy*> team;
        for (int j = 0; j < settings.agents; ++j) {
          owned.push_back(registry.create(config.eval.policies[static_cast<size_t>(p)], ctx));
          team.push_back(owned.back().get());
        }
        std::unique_ptr<TraceObserver> trace;
        if (!traces.empty()) trace = std::make_unique<TraceObserver>(actions, trial);
        episodes[static_cast<size_t>(job)] = sim.run(scenario, team, M, derive_seed(seed, {ut}), trace.get());
        if (trace) traces[static_cast<size_t>(job)] = std::move(trace->lines);
        if (options.progress) progress.advance();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  const int threads = std::min(config.resolved_threads(), static_cast<int>(parallel_jobs.size()));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  jobs = &serial_jobs;
  next = 0;
  worker();
  if (failure) std::rethrow_exception(failure);
  progress.finish();

  std::vector<PolicySummary> out;
  for (int p = 0; p < P; ++p) {
    PolicySummary s;
    s.policy = config.eval.policies[static_cast<size_t>(p)];
    std::vector<double> firsts, costs, decisions;
    for (int T = 0; T <= M; ++T) {
      std::vector<double> ind;
      for (int i = 0; i < N; ++i) ind.push_back(episodes[static_cast<size_t>(p * N + i)].recovered[static_cast<size_t>(T)]);
      const Stat st = mean_and_se(ind);
      s.recovery_mean.push_back(st.mean);
      s.recovery_se.push_back(st.se);
    }
    for (int i = 0; i < N; ++i) {
      const auto& e = episodes[static_cast<size_t>(p * N + i)];
      s.first_recovery.push_back(e.first_recovery);
      s.cost_to_recovery_s.push_back(e.cost_to_recovery_s);
      if (e.first_recovery >= 0) {
        firsts.push_back(e.first_recovery);
        costs.push_back(e.cost_to_recovery_s);
      }
      decisions.insert(decisions.end(), e.decision_s.begin(), e.decision_s.end());
    }
    s.recovered_trials = static_cast<int>(firsts.size());
    s.measurements_to_recovery = mean_and_se(firsts);
    s.cost_to_recovery = mean_and_se(costs);
    s.decisions = static_cast<long long>(decisions.size());
    if (!decisions.empty()) {
      s.decision_mean_s = mean_and_se(decisions).mean;
      std::sort(decisions.begin(), decisions.end());
      const size_t k = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(decisions.size()))) - 1;
      s.decision_p95_s = decisions[std::min(k, decisions.size() - 1)];
    }
    out.push_back(std::move(s));
  }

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

void write_evaluation(const Config& config, const std::vector<PolicySummary>& summaries) {
  const std::string dir = config.eval.out_dir;
  make_dirs(dir);
  nlohmann::ordered_json j;
  j["schema"] = "cdas.evaluate/1";
  j["config"] = nlohmann::json::parse(config.to_json());
  j["trials"] = config.eval.trials;
  j["max_measurements"] = config.eval.max_measurements;
  j["policy_order"] = config.eval.policies;
  nlohmann::ordered_json pols = nlohmann::ordered_json::object();
  std::ostringstream csv;
  csv << "policy,T,recovery_mean,recovery_se\n";
  for (const auto& s : summaries) {
    nlohmann::ordered_json p;
    p["recovery"] = {{"mean", s.recovery_mean}, {"se", s.recovery_se}};
    nlohmann::json firsts = nlohmann::json::array(), costs = nlohmann::json::array();
    for (size_t i = 0; i < s.first_recovery.size(); ++i) {
      firsts.push_back(s.first_recovery[i] >= 0 ? nlohmann::json(s.first_recovery[i]) : nlohmann::json(nullptr));
      costs.push_back(s.first_recovery[i] >= 0 ? nlohmann::json(s.cost_to_recovery_s[i]) : nlohmann::json(nullptr));
    }
    nlohmann::json m = stat_json(s.measurements_to_recovery);
    m["recovered_trials"] = s.recovered_trials;
    m["per_trial"] = firsts;
    nlohmann::json c = stat_json(s.cost_to_recovery);
    c["recovered_trials"] = s.recovered_trials;
    c["per_trial"] = costs;
    p["measurements_to_recovery"] = m;
    p["cost_to_recovery_s"] = c;
    p["decision_time_s"] = {{"mean", s.decision_mean_s}, {"p95", s.decision_p95_s}, {"count", s.decisions}};
    pols[s.policy] = p;
    for (size_t T = 0; T < s.recovery_mean.size(); ++T)
      csv << s.policy << "," << T << "," << s.recovery_mean[T] << "," << s.recovery_se[T] << "\n";
  }
  j["policies"] = pols;
  write_file_atomic(dir + "/results.json", j.dump(2) + "\n");
  write_file_atomic(dir + "/curves.csv", csv.str());
  write_file_atomic(dir + "/config.yaml", config.to_yaml());
}

std::string summary_table(const Config& config, const std::vector<PolicySummary>& summaries) {
  std::ostringstream out;
  out << "| policy | recovered | measurements to recovery | cost to recovery (s) | recovery at T=" << config.eval.max_measurements
      << " | decision mean / p95 (us) |\n";
  out << "|---|---|---|---|---|---|\n";
  auto pm = [](double mean, double se) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f ± %.2f", mean, se);
    return std::string(buf);
  };
  for (const auto& s : summaries) {
    const auto& m = s.measurements_to_recovery;
    const auto& c = s.cost_to_recovery;
    char timing[64];
    std::snprintf(timing, sizeof timing, "%.1f / %.1f", s.decision_mean_s * 1e6, s.decision_p95_s * 1e6);
    out << "| " << s.policy << " | " << s.recovered_trials << "/" << s.first_recovery.size() << " | "
        << (m.count ? pm(m.mean, m.se) : "-") << " | " << (c.count ? pm(c.mean, c.se) : "-") << " | "
        << pm(s.recovery_mean.back(), s.recovery_se.back()) << " | " << timing << " |\n";
  }
  return out.str();
}

bool draw_plots(const std::string& out_dir, const std::string& scripts_dir) {
  const std::string python = "/usr/bin/python3";
  const std::string script = scripts_dir + "/plot_eval.py";
  if (!std::filesystem::exists(python) || !std::filesystem::exists(script)) {
    spdlog::warn("plots skipped: need {} and {}", python, script);
    return false;
  }
  const std::string cmd = python + " '" + script + "' '" + out_dir + "/results.json' '" + out_dir + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    spdlog::warn("plots skipped: '{}' exited with status {} (is python3-matplotlib installed?)", cmd, rc);
    return false;
  }
  return true;
}

}  // namespace cdas
