#include "eval/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/build_info.h"
#include "core/errors.h"
#include "core/files.h"
#include "core/stats.h"
#include "eval/eval_config.h"

namespace cdas {

Stat mean_and_se(const std::vector<double>& values) {
  const SampleStats s = summarize(values);
  return {s.mean, s.se(), s.count};
}

namespace {
// "mean ± SE" in `fmt`, "-" for a statistic over no trials.
std::string pm(const Stat& s, const char* fmt = "%.2f ± %.2f") {
  if (s.count == 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, s.mean, s.se);
  return buf;
}
int max_measurements_of(const TrialRecord& r) { return static_cast<int>(r.recovered.size()) - 1; }
}  // namespace

double censored_measurements(const TrialRecord& r) {
  return r.first_recovery >= 0 ? r.first_recovery : max_measurements_of(r) + 1;
}

double censored_cost_s(const TrialRecord& r) {
  return r.first_recovery >= 0 ? r.cost_to_recovery_s : r.cost_at_end_s;
}

double budgeted_cost_s(const TrialRecord& r, double budget_s) {
  return r.first_recovery >= 0 ? std::min(r.cost_to_recovery_s, budget_s) : budget_s;
}

double recovery_auc(const TrialRecord& r) {
  const int M = max_measurements_of(r);
  if (M < 1) return 0.0;
  int sum = 0;
  for (int T = 1; T <= M; ++T) sum += r.recovered[static_cast<size_t>(T)];
  return static_cast<double>(sum) / M;
}

PolicySummary summarize_policy(const std::string& policy, std::vector<TrialRecord> trials, double cost_budget_s) {
  PolicySummary s;
  s.policy = policy;
  s.cost_budget_s = cost_budget_s;
  s.trials = std::move(trials);
  const size_t N = s.trials.size();
  const size_t curve = N ? s.trials.front().recovered.size() : 0;
  for (size_t T = 0; T < curve; ++T) {
    std::vector<double> ind;
    for (const auto& r : s.trials) ind.push_back(r.recovered.at(T));
    const Stat st = mean_and_se(ind);
    s.recovery_mean.push_back(st.mean);
    s.recovery_se.push_back(st.se);
  }
  std::vector<double> firsts, costs, censored, censored_cost, auc, budgeted, decisions;
  for (const auto& r : s.trials) {
    s.first_recovery.push_back(r.first_recovery);
    s.cost_to_recovery_s.push_back(r.cost_to_recovery_s);
    if (r.first_recovery >= 0) {
      firsts.push_back(r.first_recovery);
      costs.push_back(r.cost_to_recovery_s);
    }
    censored.push_back(censored_measurements(r));
    censored_cost.push_back(censored_cost_s(r));
    auc.push_back(recovery_auc(r));
    if (cost_budget_s > 0) budgeted.push_back(budgeted_cost_s(r, cost_budget_s));
    decisions.insert(decisions.end(), r.decision_s.begin(), r.decision_s.end());
  }
  s.recovered_trials = static_cast<int>(firsts.size());
  s.measurements_to_recovery = mean_and_se(firsts);
  s.cost_to_recovery = mean_and_se(costs);
  s.censored_measurements = mean_and_se(censored);
  s.censored_cost = mean_and_se(censored_cost);
  s.auc = mean_and_se(auc);
  if (cost_budget_s > 0) s.budgeted_cost = mean_and_se(budgeted);
  s.decisions = static_cast<long long>(decisions.size());
  if (!decisions.empty()) {
    s.decision_mean_s = mean_and_se(decisions).mean;
    std::sort(decisions.begin(), decisions.end());
    const size_t k = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(decisions.size()))) - 1;
    s.decision_p95_s = decisions[std::min(k, decisions.size() - 1)];
  }
  return s;
}

namespace {

// s minus ref over the same trials (the callers check that they are; a mismatch is a bug here).
PairedDelta paired_delta(const PolicySummary& s, const PolicySummary& ref) {
  const std::vector<TrialRecord>& base = ref.trials;
  if (s.trials.size() != base.size())
    throw std::logic_error("paired differences: '" + s.policy + "' and '" + ref.policy + "' ran different trials");
  std::vector<double> dm, dc, da, db;
  const double budget = s.cost_budget_s > 0 && s.cost_budget_s == ref.cost_budget_s ? s.cost_budget_s : 0.0;
  for (size_t i = 0; i < base.size(); ++i) {
    if (s.trials[i].trial != base[i].trial)
      throw std::logic_error("paired differences: trial " + std::to_string(s.trials[i].trial) + " of '" + s.policy +
                             "' against trial " + std::to_string(base[i].trial) + " of '" + ref.policy + "'");
    dm.push_back(censored_measurements(s.trials[i]) - censored_measurements(base[i]));
    dc.push_back(censored_cost_s(s.trials[i]) - censored_cost_s(base[i]));
    da.push_back(recovery_auc(s.trials[i]) - recovery_auc(base[i]));
    if (budget > 0) db.push_back(budgeted_cost_s(s.trials[i], budget) - budgeted_cost_s(base[i], budget));
  }
  PairedDelta d;
  d.reference = ref.policy;
  d.measurements = mean_and_se(dm);
  d.cost_s = mean_and_se(dc);
  d.auc = mean_and_se(da);
  if (budget > 0) d.budgeted_cost_s = mean_and_se(db);
  return d;
}

}  // namespace

void pair_against(std::vector<PolicySummary>& summaries, const std::string& reference) {
  const auto ref = std::find_if(summaries.begin(), summaries.end(),
                                [&](const PolicySummary& s) { return s.policy == reference; });
  if (reference.empty() || ref == summaries.end()) return;
  for (auto& s : summaries)
    if (s.policy != reference) s.paired = paired_delta(s, *ref);
}

namespace {

// 1.4 us, 101 us, 296 ms, 3.66 s: three significant digits in the unit that fits.
std::string format_seconds(double s) {
  char buf[32];
  if (s < 1e-3)
    std::snprintf(buf, sizeof buf, "%.3g us", s * 1e6);
  else if (s < 1)
    std::snprintf(buf, sizeof buf, "%.3g ms", s * 1e3);
  else
    std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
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

// Per trial, all a merge needs to recompute every statistic.
nlohmann::ordered_json trials_json(const std::vector<TrialRecord>& trials) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& r : trials) {
    std::string curve;
    for (auto x : r.recovered) curve.push_back(x ? '1' : '0');
    nlohmann::ordered_json t;
    t["trial"] = r.trial;
    t["first_recovery"] = r.first_recovery >= 0 ? nlohmann::json(r.first_recovery) : nlohmann::json(nullptr);
    t["cost_to_recovery_s"] = r.first_recovery >= 0 ? nlohmann::json(r.cost_to_recovery_s) : nlohmann::json(nullptr);
    t["cost_at_end_s"] = r.cost_at_end_s;
    t["recovered"] = curve;
    t["decision_s"] = r.decision_s;
    j.push_back(t);
  }
  return j;
}

// Every record is checked against what an evaluation writes, so that a damaged or hand-edited
// results file is refused by name instead of summarised: a curve of max_measurements + 1 entries,
// a first recovery in 0..max_measurements at which the curve is 1 (or null), finite costs >= 0.
std::vector<TrialRecord> trials_from_json(const nlohmann::json& j, const std::string& where, int max_measurements) {
  std::vector<TrialRecord> out;
  for (const auto& t : j) {
    TrialRecord r;
    r.trial = t.at("trial").get<int>();
    const std::string trial = "trial " + std::to_string(r.trial);
    r.first_recovery = t.at("first_recovery").is_null() ? -1 : t.at("first_recovery").get<int>();
    r.cost_to_recovery_s = t.at("cost_to_recovery_s").is_null() ? -1.0 : t.at("cost_to_recovery_s").get<double>();
    r.cost_at_end_s = t.at("cost_at_end_s").get<double>();
    for (char c : t.at("recovered").get<std::string>()) {
      if (c != '0' && c != '1') throw InputError(where + ": 'recovered' of " + trial + " is not a 0/1 string");
      r.recovered.push_back(c == '1');
    }
    if (static_cast<int>(r.recovered.size()) != max_measurements + 1)
      throw InputError(where + ": 'recovered' of " + trial + " has " + std::to_string(r.recovered.size()) +
                       " entries; expected max_measurements + 1 = " + std::to_string(max_measurements + 1));
    if (r.first_recovery < -1 || r.first_recovery > max_measurements ||
        (r.first_recovery >= 0 && !r.recovered[static_cast<size_t>(r.first_recovery)]))
      throw InputError(where + ": 'first_recovery' of " + trial + " is " + std::to_string(r.first_recovery) +
                       "; expected null or a measurement in 0.." + std::to_string(max_measurements) +
                       " at which 'recovered' is 1");
    if (!std::isfinite(r.cost_at_end_s) || r.cost_at_end_s < 0 ||
        (r.first_recovery >= 0 && (!std::isfinite(r.cost_to_recovery_s) || r.cost_to_recovery_s < 0)))
      throw InputError(where + ": the costs of " + trial + " are not finite numbers >= 0");
    r.decision_s = t.at("decision_s").get<std::vector<double>>();
    out.push_back(std::move(r));
  }
  return out;
}

nlohmann::ordered_json policy_json(const PolicySummary& s) {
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
  p["censored_measurements"] = stat_json(s.censored_measurements);
  p["censored_cost_s"] = stat_json(s.censored_cost);
  p["recovery_auc"] = stat_json(s.auc);
  if (s.cost_budget_s > 0) {
    nlohmann::json b = stat_json(s.budgeted_cost);
    b["budget_s"] = s.cost_budget_s;
    p["budgeted_cost_s"] = b;
  }
  if (!s.paired.reference.empty()) {
    p["paired"] = {{"reference", s.paired.reference},
                   {"censored_measurements", stat_json(s.paired.measurements)},
                   {"censored_cost_s", stat_json(s.paired.cost_s)},
                   {"recovery_auc", stat_json(s.paired.auc)}};
    if (s.cost_budget_s > 0) p["paired"]["budgeted_cost_s"] = stat_json(s.paired.budgeted_cost_s);
  }
  p["decision_time_s"] = {{"mean", s.decision_mean_s}, {"p95", s.decision_p95_s}, {"count", s.decisions}};
  p["trials"] = trials_json(s.trials);
  return p;
}

}  // namespace

void check_results_output(const std::string& command, const std::string& dir, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (ec || !fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw InputError(command + ": the results folder '" + dir + "' exists and is not a folder; choose a new one");
  for (const auto& in : inputs)
    if (fs::equivalent(in, dir, ec))
      throw InputError(command + ": the results folder '" + dir + "' is one of its shard folders ('" + in +
                       "'); choose a new one");
  if (fs::is_empty(dir, ec)) return;
  const fs::path results = fs::path(dir) / "results.json";
  if (fs::is_regular_file(results, ec)) {
    const auto j = nlohmann::json::parse(read_file(results.string()), nullptr, false);
    if (j.is_object() && j.contains("schema") && j["schema"].is_string() &&
        j["schema"].get<std::string>().rfind("cdas.evaluate/", 0) == 0)
      return;
  }
  throw InputError(command + ": the results folder '" + dir + "' holds files and no cdas results.json (someone "
                   "else's folder?); choose a new one");
}

std::string results_json(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries, const ShardInfo& shard) {
  nlohmann::ordered_json j;
  j["schema"] = "cdas.evaluate/2";
  j["provenance"] = nlohmann::json::parse(build_info_json());
  j["config"] = nlohmann::json::parse(config.to_json());
  j["trials"] = summaries.empty() ? 0 : static_cast<int>(summaries.front().trials.size());
  j["max_measurements"] = config.eval.max_measurements;
  j["reference"] = config.eval.reference;
  j["shard"] = {{"index", shard.index}, {"count", shard.count}, {"first_trial", shard.first_trial},
                {"trials", shard.trials}};
  j["policy_order"] = config.eval.policies;
  nlohmann::ordered_json pols = nlohmann::ordered_json::object();
  for (const auto& s : summaries) pols[s.policy] = policy_json(s);
  j["policies"] = pols;
  return j.dump(2) + "\n";
}

void write_evaluation(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries, const std::string& dir,
                      const ShardInfo& shard) {
  make_dirs(dir);
  std::ostringstream csv;
  csv << "policy,T,recovery_mean,recovery_se\n";
  for (const auto& s : summaries)
    for (size_t T = 0; T < s.recovery_mean.size(); ++T)
      csv << s.policy << "," << T << "," << s.recovery_mean[T] << "," << s.recovery_se[T] << "\n";
  write_file_atomic(dir + "/results.json", results_json(config, summaries, shard));
  write_file_atomic(dir + "/curves.csv", csv.str());
  write_file_atomic(dir + "/config.yaml", config.to_yaml());
}

void write_evaluation(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries) {
  ShardInfo whole;
  whole.trials = config.eval.trials;
  write_evaluation(config, summaries, config.eval.out_dir, whole);
}

std::string summary_table(const EvalLayerConfig& config, const std::vector<PolicySummary>& summaries) {
  std::ostringstream out;
  const std::string& ref = summaries.empty() || std::none_of(summaries.begin(), summaries.end(), [](const PolicySummary& s) {
                             return !s.paired.reference.empty();
                           })
                               ? std::string()
                               : config.eval.reference;
  const int M = config.eval.max_measurements;
  const bool budgeted = !summaries.empty() && summaries.front().cost_budget_s > 0;
  char budget[64];
  std::snprintf(budget, sizeof budget, "%.0f", budgeted ? summaries.front().cost_budget_s : 0.0);
  out << "| policy | recovered | censored measurements (≤ " << M + 1 << ")"
      << (ref.empty() ? "" : " | Δ vs " + ref) << " | censored cost (s)" << (ref.empty() ? "" : " | Δ cost vs " + ref)
      << (budgeted ? std::string(" | cost, a failure charged ") + budget + " s" : std::string())
      << (budgeted && !ref.empty() ? " | Δ vs " + ref : std::string())
      << " | recovery AUC | recovery at T=" << M << " | measurements to recovery (recovered only) | decision mean / p95 |\n";
  out << "|---|---|---|" << (ref.empty() ? "" : "---|") << "---|" << (ref.empty() ? "" : "---|")
      << (budgeted ? "---|" : "") << (budgeted && !ref.empty() ? "---|" : "") << "---|---|---|---|\n";
  for (const auto& s : summaries) {
    const std::string timing = format_seconds(s.decision_mean_s) + " / " + format_seconds(s.decision_p95_s);
    const bool paired = !s.paired.reference.empty();
    out << "| " << s.policy << " | " << s.recovered_trials << "/" << s.trials.size() << " | " << pm(s.censored_measurements);
    if (!ref.empty()) out << " | " << (paired ? pm(s.paired.measurements, "%+.2f ± %.2f") : "(reference)");
    out << " | " << pm(s.censored_cost, "%.1f ± %.1f");
    if (!ref.empty()) out << " | " << (paired ? pm(s.paired.cost_s, "%+.1f ± %.1f") : "(reference)");
    if (budgeted) {
      out << " | " << pm(s.budgeted_cost, "%.1f ± %.1f");
      if (!ref.empty()) out << " | " << (paired ? pm(s.paired.budgeted_cost_s, "%+.1f ± %.1f") : "(reference)");
    }
    out << " | " << pm(s.auc, "%.3f ± %.3f") << " | "
        << pm(Stat{s.recovery_mean.empty() ? 0 : s.recovery_mean.back(), s.recovery_se.empty() ? 0 : s.recovery_se.back(),
                   static_cast<int>(s.trials.size())})
        << " | " << pm(s.measurements_to_recovery) << " | " << timing << " |\n";
  }
  return out.str();
}

namespace {

// The config of a shard with what may differ between shards of one evaluation blanked.
std::string shard_identity(EvalLayerConfig& c) {
  const std::string out_dir = c.eval.out_dir;
  const int threads = c.threads;
  c.eval.out_dir = "-";
  c.threads = 0;
  std::string id = c.to_yaml();
  c.eval.out_dir = out_dir;
  c.threads = threads;
  return id;
}

std::shared_ptr<EvalLayerConfig> read_shard_config(const std::string& path, const ConfigParser& parse) {
  std::shared_ptr<CoreLayerConfig> c = parse(read_config_file(path), path);
  auto eval = std::dynamic_pointer_cast<EvalLayerConfig>(c);
  if (!eval) throw std::logic_error("merge-eval: the config parser did not give an evaluation config");
  return eval;
}

// results.json of `cdas evaluate`, parsed, its schema checked.
nlohmann::json read_results(const std::string& path, const std::string& expected) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": no such file (expected " + expected + ")");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  const auto schema = j.is_object() ? j.find("schema") : j.end();
  if (schema == j.end() || !schema->is_string() || schema->get<std::string>() != "cdas.evaluate/2")
    throw InputError(path + ": key 'schema': expected 'cdas.evaluate/2', got " +
                     (schema == j.end() ? std::string("none") : schema->dump()));
  return j;
}

}  // namespace

MergedEvaluation merge_evaluations(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                                   const ConfigParser& parse) {
  if (shard_dirs.empty()) throw InputError("merge-eval: no shard folders given");
  check_results_output("merge-eval", out_dir, shard_dirs);
  MergedEvaluation merged;
  std::string identity;
  std::map<int, std::pair<std::string, ShardInfo>> by_first;
  std::map<int, std::map<std::string, std::vector<TrialRecord>>> records_by_first;  // shard -> policy -> trials
  int count = -1;
  for (const auto& dir : shard_dirs) {
    const std::string path = dir + "/results.json";
    const nlohmann::json j = read_results(path, "a shard's results");
    const std::shared_ptr<EvalLayerConfig> shard_config = read_shard_config(dir + "/config.yaml", parse);
    const EvalLayerConfig& c = *shard_config;
    const std::string id = shard_identity(*shard_config);
    if (identity.empty()) {
      identity = id;
      merged.config = shard_config;
    } else if (id != identity) {
      throw InputError(dir + "/config.yaml: differs from " + shard_dirs.front() +
                               "/config.yaml (shards of one evaluation share every key but eval.out_dir and threads)");
    }
    ShardInfo s;
    try {
      const auto& sj = j.at("shard");
      s.index = sj.at("index").get<int>();
      s.count = sj.at("count").get<int>();
      s.first_trial = sj.at("first_trial").get<int>();
      s.trials = sj.at("trials").get<int>();
      if (count >= 0 && s.count != count)
        throw InputError(path + ": key 'shard.count' is " + std::to_string(s.count) + ", other shards have " +
                                 std::to_string(count));
      count = s.count;
      if (!by_first.emplace(s.first_trial, std::make_pair(dir, s)).second)
        throw InputError(path + ": shard " + std::to_string(s.index) + " of " + std::to_string(s.count) +
                                 " given twice (also " + by_first[s.first_trial].first + ")");
      for (const auto& name : c.eval.policies) {
        auto records = trials_from_json(j.at("policies").at(name).at("trials"), path, c.eval.max_measurements);
        if (static_cast<int>(records.size()) != s.trials)
          throw InputError(path + ": policy '" + name + "' holds " + std::to_string(records.size()) +
                                   " trials, the shard " + std::to_string(s.trials));
        records_by_first[s.first_trial][name] = std::move(records);
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path + ": missing or malformed field (" + std::string(e.what()) + ")");
    }
  }
  int expect = 0;
  for (const auto& [first, entry] : by_first) {
    if (first != expect)
      throw InputError("merge-eval: trials " + std::to_string(expect) + ".." + std::to_string(first - 1) +
                               " are in no shard given");
    expect = first + entry.second.trials;
  }
  if (expect != merged.config->eval.trials)
    throw InputError("merge-eval: the shards hold trials 0.." + std::to_string(expect - 1) + " of " +
                             std::to_string(merged.config->eval.trials) + " (eval.trials)");
  for (const auto& name : merged.config->eval.policies) {
    std::vector<TrialRecord> all;
    for (auto& [first, shard] : records_by_first)  // in trial order
      all.insert(all.end(), std::make_move_iterator(shard[name].begin()), std::make_move_iterator(shard[name].end()));
    merged.summaries.push_back(summarize_policy(name, std::move(all), merged.config->cost_horizon_s()));
  }
  pair_against(merged.summaries, merged.config->eval.reference);
  merged.config->eval.out_dir = out_dir;
  write_evaluation(*merged.config, merged.summaries);
  return merged;
}

RunPolicy parse_run_policy(const std::string& arg) {
  const auto colon = arg.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == arg.size())
    throw InputError("compare: '" + arg + "': expected RESULTS:POLICY (a results.json or its folder, and a policy it ran)");
  RunPolicy r{arg.substr(0, colon), arg.substr(colon + 1)};
  if (std::filesystem::is_directory(r.path)) r.path += "/results.json";
  return r;
}

std::vector<ComparedRun> compare_runs(const std::vector<RunPolicy>& runs) {
  if (runs.size() < 2) throw InputError("compare: give a base RESULTS:POLICY and at least one other");
  // The keys that make the trials: the same seed, setting and trial count give the same trials.
  static const char* const kTrialKeys[] = {"seed", "grid", "sensing", "targets", "team", "cost", "recovery"};
  std::vector<ComparedRun> out;
  nlohmann::json base;  // the first run's trial keys, trials and max_measurements (not its records)
  std::string base_reference;
  std::vector<TrialRecord> base_reference_trials;
  for (const auto& run : runs) {
    const nlohmann::json j = read_results(run.path, "the results.json of cdas evaluate");
    ComparedRun c;
    c.source = run;
    try {
      const auto& policies = j.at("policies");
      if (!policies.contains(run.policy)) {
        std::string ran;
        for (const auto& [name, _] : policies.items()) ran += (ran.empty() ? "" : ", ") + name;
        throw InputError(run.path + ": no policy '" + run.policy + "' (it ran " + ran + ")");
      }
      const int max_measurements = j.at("max_measurements").get<int>();
      const auto& policy = policies.at(run.policy);
      const double budget = policy.contains("budgeted_cost_s") ? policy.at("budgeted_cost_s").value("budget_s", 0.0) : 0.0;
      c.summary = summarize_policy(run.policy, trials_from_json(policy.at("trials"), run.path, max_measurements), budget);
      const std::string reference = j.value("reference", std::string());
      std::vector<TrialRecord> reference_trials;
      if (!reference.empty() && policies.contains(reference))
        reference_trials = trials_from_json(policies.at(reference).at("trials"), run.path, max_measurements);
      if (out.empty()) {
        for (const char* key : kTrialKeys) base["config"][key] = j.at("config").value(key, nlohmann::json());
        for (const char* key : {"trials", "max_measurements"}) base[key] = j.at(key);
        base_reference = reference;
        base_reference_trials = std::move(reference_trials);
      } else {
        const std::string& first = out.front().source.path;
        for (const char* key : kTrialKeys)
          if (j.at("config").value(key, nlohmann::json()) != base.at("config").at(key))
            throw InputError(run.path + ": key '" + key + "' differs from " + first + ": not the same trials");
        for (const char* key : {"trials", "max_measurements"})
          if (j.at(key) != base.at(key))
            throw InputError(run.path + ": '" + key + "' is " + j.at(key).dump() + ", " + first + " has " +
                             base.at(key).dump());
        // The reference (EIG by default) depends on the trial alone: the same records, the same trials.
        if (reference == base_reference && !reference_trials.empty() && !base_reference_trials.empty())
          for (size_t i = 0; i < reference_trials.size() && i < base_reference_trials.size(); ++i)
            if (censored_measurements(reference_trials[i]) != censored_measurements(base_reference_trials[i]) ||
                censored_cost_s(reference_trials[i]) != censored_cost_s(base_reference_trials[i]))
              throw InputError(run.path + ": its reference '" + reference + "' differs from " + first + "'s in trial " +
                               std::to_string(reference_trials[i].trial) + ": not the same trials");
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(run.path + ": missing or malformed field (" + std::string(e.what()) + ")");
    }
    if (!out.empty()) {
      const auto& b = out.front().summary.trials;
      const auto& t = c.summary.trials;
      if (t.size() != b.size()) throw InputError(run.path + ": holds other trials than " + out.front().source.path);
      for (size_t i = 0; i < t.size(); ++i)
        if (t[i].trial != b[i].trial) throw InputError(run.path + ": holds other trials than " + out.front().source.path);
      const PairedDelta d = paired_delta(c.summary, out.front().summary);
      c.delta_measurements = d.measurements;
      c.delta_cost_s = d.cost_s;
      c.delta_budgeted_cost_s = d.budgeted_cost_s;
    }
    out.push_back(std::move(c));
  }
  return out;
}

namespace {
// The budget every run of a comparison shares, or 0 when one has none or another.
double shared_budget(const std::vector<ComparedRun>& runs) {
  for (const auto& r : runs)
    if (!(r.summary.cost_budget_s > 0) || r.summary.cost_budget_s != runs.front().summary.cost_budget_s) return 0.0;
  return runs.empty() ? 0.0 : runs.front().summary.cost_budget_s;
}
}  // namespace

std::string comparison_table(const std::vector<ComparedRun>& runs) {
  std::ostringstream os;
  const double budget = shared_budget(runs);
  char charged[64];
  std::snprintf(charged, sizeof charged, " | cost, a failure charged %.0f s | Δ vs base, paired", budget);
  os << "| run | policy | trials | censored measurements | Δ measurements vs base, paired | censored cost (s) | Δ cost vs base, paired"
     << (budget > 0 ? charged : "") << " |\n"
     << "|---|---|---|---|---|---|---|" << (budget > 0 ? "---|---|" : "") << "\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    std::string dm = "-", dc = "-";
    if (i > 0) {
      const Stat& d = r.delta_measurements;
      dm = pm(d, "%+.2f ± %.2f") + (d.mean < -2 * d.se ? " (fewer, > 2 SE)" : d.mean > 2 * d.se ? " (more, > 2 SE)" : "");
      dc = pm(r.delta_cost_s, "%+.1f ± %.1f");
    }
    os << "| " << r.source.path << (i == 0 ? " (base)" : "") << " | " << r.source.policy << " | "
       << r.summary.trials.size() << " | " << pm(r.summary.censored_measurements, "%.2f ± %.2f") << " | " << dm << " | "
       << pm(r.summary.censored_cost, "%.1f ± %.1f") << " | " << dc;
    if (budget > 0)
      os << " | " << pm(r.summary.budgeted_cost, "%.1f ± %.1f") << " | "
         << (i > 0 ? pm(r.delta_budgeted_cost_s, "%+.1f ± %.1f") : std::string("-"));
    os << " |\n";
  }
  return os.str();
}

std::string comparison_json(const std::vector<ComparedRun>& runs) {
  nlohmann::json out = {{"runs", nlohmann::json::array()}};
  const double budget = shared_budget(runs);
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    nlohmann::json& row = out["runs"].emplace_back();
    row = {{"path", r.source.path},
           {"policy", r.source.policy},
           {"base", i == 0},
           {"trials", r.summary.trials.size()},
           {"censored_measurements", stat_json(r.summary.censored_measurements)},
           {"censored_cost_s", stat_json(r.summary.censored_cost)},
           {"delta_measurements", i == 0 ? nlohmann::json(nullptr) : stat_json(r.delta_measurements)},
           {"delta_cost_s", i == 0 ? nlohmann::json(nullptr) : stat_json(r.delta_cost_s)}};
    if (budget > 0) {
      row["budgeted_cost_s"] = stat_json(r.summary.budgeted_cost);
      row["budgeted_cost_s"]["budget_s"] = budget;
      row["delta_budgeted_cost_s"] = i == 0 ? nlohmann::json(nullptr) : stat_json(r.delta_budgeted_cost_s);
    }
  }
  return out.dump(2) + "\n";
}

}  // namespace cdas
