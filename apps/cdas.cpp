// The cdas command-line app: parses arguments, loads the config and calls the library. Built twice
// (apps/README.md): as cdas, without LibTorch, which runs every command that needs no model and
// hands the others to cdas-torch in the same process (execv); and, with CDAS_WITH_TORCH, as
// cdas-torch, which runs them all.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "config/config.h"
#include "core/limits.h"
#include "core/error_file.h"
#include "core/files.h"
#include "core/logging.h"
#include "datasets/episodes.h"
#include "datasets/generate.h"
#include "datasets/select.h"
#include "eval/evaluate.h"
#include "eval/summary.h"
#include "sim/policy.h"
#include "planner/catalog.h"
#include "policies/builtin.h"
#include "view/view.h"
#include "eval/eval_config.h"
#ifdef CDAS_WITH_TORCH
#include "trainers/trainer.h"
#include "bench/decision_bench.h"
#include "explain/coverage_bound.h"
#include "explain/optimism_bias.h"
#include "models/bundle.h"
#include "models/checkpoint.h"
#include "planner/learned.h"
#endif

#ifndef CDAS_SOURCE_DIR
#define CDAS_SOURCE_DIR "."
#endif

namespace {

char** command_line = nullptr;  // main's argv, handed on unchanged to cdas-torch

// Runs cdas-torch (beside this program) in this process with the same arguments; returns only
// when it cannot be started. The process keeps its id, so launchers (torchrun, mpirun) and
// signals see one program.
[[maybe_unused]] int run_in_torch_part(const std::string& what) {
  std::string path = "cdas-torch";
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    const std::string exe(self);
    path = exe.substr(0, exe.rfind('/') + 1) + "cdas-torch";
  }
  spdlog::debug("{} needs LibTorch: running {}", what, path);
  execv(path.c_str(), command_line);
  spdlog::error("cannot start {}, which runs {}: {}", path, what, std::strerror(errno));
  return 1;
}

// The same, from a command whose options this program parsed but does not use: the caller's run
// function holds them (CLI11 writes into them while parsing), as in cdas-torch.
template <class Options>
[[maybe_unused]] int run_in_torch_part(const std::string& what, const std::shared_ptr<Options>&) {
  return run_in_torch_part(what);
}

// Every command's config: read, validated, and its memory budget (limits.max_memory_mb) in force.
cdas::Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  cdas::Config c = cdas::load_config(path, overrides);
  cdas::set_max_memory_mb(c.limits.max_memory_mb);
  return c;
}

std::string scripts_dir() {
  if (const char* env = std::getenv("CDAS_SCRIPTS")) return env;
  return std::string(CDAS_SOURCE_DIR) + "/scripts";
}

struct CommonOptions {
  std::string config_path;
  std::vector<std::string> overrides;
};

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("-c,--config", o.config_path, "YAML config file (defaults when omitted)");
  cmd->add_option("-s,--set", o.overrides, "override a key, value read as YAML: --set eval.policies=[eig,ts]")
      ->take_all();
}

cdas::PolicyRegistry make_registry() {
  cdas::PolicyRegistry registry;
  cdas::register_search_policies(registry);
#ifdef CDAS_WITH_TORCH
  cdas::register_learned_policies(registry);
#else
  cdas::name_learned_policies(registry);
#endif
  return registry;
}

// The first of `names` that this program names but cannot run (a learned policy in cdas), or "".
std::string first_not_runnable(const cdas::PolicyRegistry& registry, const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (registry.contains(n) && !registry.runnable(n)) return n;
  return "";
}

void report_evaluation(const cdas::EvalLayerConfig& config, const std::vector<cdas::PolicySummary>& summaries,
                       const std::string& dir) {
  std::cout << cdas::summary_table(config, summaries);
  spdlog::info("results in {}/ (results.json, curves.csv, config.yaml)", dir);
  if (config.eval.plots && cdas::draw_plots(dir, scripts_dir()))
    spdlog::info("plots: {0}/recovery.png, {0}/cost.png, {0}/recovery_by_cost.png", dir);
}

int run_evaluate(const CommonOptions& o, const std::string& trace, bool print_config, const std::string& shard) {
  const cdas::Config config = load_config(o.config_path, o.overrides);
  const auto registry = make_registry();
  const std::string learned = first_not_runnable(registry, config.eval.policies);
  if (!learned.empty()) return run_in_torch_part("policy '" + learned + "'");
  if (print_config) std::cout << config.to_string();
  cdas::EvaluateOptions options;
  options.trace_path = trace;
  if (!shard.empty()) cdas::parse_shard(shard, options.shard_index, options.shard_count);
  const cdas::ShardInfo part = cdas::shard_trials(config.eval.trials, options.shard_index, options.shard_count);
  std::string policies;
  for (const auto& p : config.eval.policies) policies += (policies.empty() ? "" : ",") + p;
  spdlog::info("evaluate: {} on {}x{} grid, sigma {}, k {}, J {}, trials {}..{} of {} x {} measurements, {} threads",
               policies, config.grid.rows, config.grid.cols, config.sensing.sigma, config.targets.k,
               config.team.agents, part.first_trial, part.first_trial + part.trials - 1, config.eval.trials,
               config.eval.max_measurements, config.resolved_threads());
  const std::string dir = part.count == 1 ? config.eval.out_dir
                                          : config.eval.out_dir + "/shard" + std::to_string(part.index) + "of" +
                                                std::to_string(part.count);
  cdas::check_results_output("evaluate", dir);  // before the trials, not after
  const auto summaries = cdas::evaluate_policies(config, registry, options);
  cdas::write_evaluation(config, summaries, dir, part);
  report_evaluation(config, summaries, dir);
  return 0;
}

int run_merge_eval(const std::vector<std::string>& dirs, const std::string& out) {
  const auto merged = cdas::merge_evaluations(dirs, out, cdas::config_parser());
  spdlog::info("merged {} shards ({} trials)", dirs.size(), merged.config->eval.trials);
  report_evaluation(*merged.config, merged.summaries, out);
  return 0;
}

int run_compare(const std::vector<std::string>& args, const std::string& format) {
  std::vector<cdas::RunPolicy> runs;
  for (const auto& a : args) runs.push_back(cdas::parse_run_policy(a));
  const auto compared = cdas::compare_runs(runs);
  std::fputs((format == "json" ? cdas::comparison_json(compared) : cdas::comparison_table(compared)).c_str(), stdout);
  return 0;
}

#ifdef CDAS_WITH_TORCH
int run_coverage_bound(const CommonOptions& o) {
  const cdas::Config config = load_config(o.config_path, o.overrides);
  const auto b = cdas::coverage_bound(config);
  std::printf("%dx%d grid, %d actions, at most %d cells per look (fov_depth %d): measurements to recover one\n"
              "uniformly placed target, in expectation over its cell, when the first look that sees it recovers it\n",
              config.grid.rows, config.grid.cols, b.actions, b.max_cells, config.sensing.fov_depth);
  std::printf("  lower bound (no look sees more than %d new cells): %.4f\n", b.max_cells, b.lower_bound);
  std::printf("  most-unseen-cells-first order (the Gaussian EIG's scores from a uniform prior): %.4f; recovered after T = 1..%zu:",
              b.greedy, b.greedy_recovered.size());
  for (double r : b.greedy_recovered) std::printf(" %.2f", r);
  std::printf("\n");
  if (b.optimum)
    std::printf("  exact optimum over all sequences of looks: %.4f\n", *b.optimum);
  else
    std::printf("  exact optimum: not computed (more than 20 cells)\n");
  return 0;
}
#endif

int run_generate(const CommonOptions& o, const std::string& shard, const std::string& out, bool overwrite) {
  const cdas::Config config = load_config(o.config_path, o.overrides);
  const auto registry = make_registry();
  const std::string learned = first_not_runnable(registry, {config.data.policy, config.data.rollin_policy});
  if (!learned.empty()) return run_in_torch_part("data policy '" + learned + "'");
  cdas::GenerateOptions options;
  if (!shard.empty()) cdas::parse_shard(shard, options.shard_index, options.shard_count);
  options.out = out;
  options.overwrite = overwrite;
  spdlog::info("generate: {} episodes x {} steps of '{}' on {}x{}, sigma {}, {} label samples, shard {}/{}, {} threads",
               config.data.episodes, config.data.steps, config.data.policy, config.grid.rows, config.grid.cols,
               config.sensing.sigma, config.data.label_samples, options.shard_index, options.shard_count,
               config.resolved_threads());
  const auto s = cdas::generate_episodes(config, registry, options);
  spdlog::info("wrote {} (episodes {}..{}) in {:.1f} s ({:.0f} episodes/s); mean reward label {:.3f}, recovered at "
               "the end {:.1f}%",
               s.path, s.first_episode, s.first_episode + s.episodes - 1, s.seconds,
               s.seconds > 0 ? s.episodes / s.seconds : 0.0, s.mean_reward, 100.0 * s.recovered_at_end);
  cdas::write_file_atomic(s.path + ".config.yaml", config.to_yaml());
  return 0;
}

#ifdef CDAS_WITH_TORCH
int run_train(const CommonOptions& o, bool resume, bool overwrite, long long stop_after) {
  const cdas::Config config = load_config(o.config_path, o.overrides);
  spdlog::info("train {} on {} -> {}: {} steps, batch {}, lr {}, {} threads, device {}", config.train.model,
               config.train.data, config.train.out, config.train.steps, config.train.batch, config.train.lr,
               config.resolved_threads(), config.device);
  cdas::TrainOptions options;
  options.resume = resume;
  options.overwrite = overwrite;
  options.stop_after = stop_after;
  const auto s = cdas::train_model(config, options);
  spdlog::info("{} parameters, {:.2f} MFLOP forward per sample; {} train / {} validation windows", s.parameters,
               s.flops_per_sample / 1e6, s.train_windows, s.val_windows);
  spdlog::info("steps {}..{} in {:.1f} s ({:.0f} samples/s); last train loss {:.5f}, validation loss {}", s.start_step,
               s.steps, s.seconds, s.samples_per_s, s.train_loss,
               s.val_loss >= 0 ? fmt::format("{:.5f}", s.val_loss) : std::string("n/a"));
  spdlog::info("checkpoint: {}", s.checkpoint);
  return 0;
}
#endif

int run_merge(const std::vector<std::string>& inputs, const std::string& out) {
  cdas::merge_episode_files(inputs, out, cdas::config_parser());
  const auto f = cdas::EpisodeFile::open(out);
  spdlog::info("merged {} files into {} ({} episodes)", inputs.size(), out, f.episodes());
  return 0;
}

int run_select(const std::string& in, const std::string& out, const cdas::EpisodeSelection& selection) {
  const auto s = cdas::select_episodes(in, out, selection);
  const std::string rule =
      !selection.paired_with.empty()
          ? "recovered no later than the same scenario in " + selection.paired_with
          : fmt::format("recovered within {} measurements{}", s.recovered_within,
                        selection.median_of.empty() ? "" : fmt::format(" (median of {}: {})", selection.median_of, s.reference_median));
  spdlog::info("select: kept {} of {} episodes ({:.1f}%) of {} that {}{}; wrote {}", s.kept, s.episodes,
               100.0 * static_cast<double>(s.kept) / static_cast<double>(s.episodes), in, rule,
               s.appended ? fmt::format(", then the {} episodes of {}", s.appended, selection.append) : std::string(), out);
  return 0;
}

#ifdef CDAS_WITH_TORCH
int run_export(const std::string& checkpoint, const std::string& out) {
  cdas::export_bundle(checkpoint, out);
  const double err = cdas::bundle_reference_error(out);
  if (!std::isfinite(err) || err > 1e-4) {
    spdlog::error("export: the reloaded bundle {} does not reproduce its reference output (max error {}); do not use it",
                  out, err);
    return 1;
  }
  spdlog::info("exported {} to {} (model.json, model.safetensors, tables.safetensors, reference.safetensors); "
               "reloaded, reference output reproduced to {:.2g}",
               checkpoint, out, err);
  return 0;
}
#endif

struct BenchArgs {
  CommonOptions common;
  std::string tests = "gemm,decision", policies, grids, samples, steps, rollouts, threads, format = "md",
              out, checkpoints = "checkpoints";
  int reps = 5;
  int gat_radius = -1, train_batch = 128;
  double profile_min_share = 0.5;
  bool no_warmup = false, from_config = false, profile = false;
};

#ifdef CDAS_WITH_TORCH
std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s + ",") {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  return out;
}

std::vector<int> split_ints(const std::string& s, const std::string& option, int hi = 1 << 30) {
  std::vector<int> out;
  for (const auto& item : split_list(s)) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || v < 1 || v > hi)
      throw cdas::ConfigError(option + ": expected comma-separated integers in [1, " + std::to_string(hi) + "], got '" +
                              item + "'");
    out.push_back(v);
  }
  return out;
}

int run_bench(const BenchArgs& a) {
  const cdas::Config config = load_config(a.common.config_path, a.common.overrides);
  if (a.format != "md" && a.format != "csv" && a.format != "json")
    throw cdas::ConfigError("-o/--output: expected md, csv or json, got '" + a.format + "'");
  cdas::BenchOptions o;
  o.tests = split_list(a.tests);
  o.policies = split_list(a.policies);
  o.from_config = a.from_config;
  const std::string config_grid = std::to_string(config.grid.rows) + "x" + std::to_string(config.grid.cols);
  o.grids = split_list(a.grids.empty() ? (a.from_config ? config_grid : "1x16,8x8") : a.grids);
  if (o.grids.empty()) throw cdas::ConfigError("--grid '" + a.grids + "': no grid given; expected ROWSxCOLS[,ROWSxCOLS...]");
  o.samples = split_ints(a.samples, "--samples", 1000000);
  o.steps = split_ints(a.steps, "--steps");
  o.rollouts = split_ints(a.rollouts, "--rollouts");
  o.threads = split_ints(a.threads, "--threads", 256);
  o.reps = a.reps;
  o.warmup = a.no_warmup ? 0 : 1;
  o.checkpoints = a.checkpoints;
  o.gat_radius = a.gat_radius;
  o.profile = a.profile;
  o.train_batch = a.train_batch;
  o.profile_min_share = a.profile_min_share / 100.0;
  const auto registry = make_registry();
  cdas::BenchReport report;
  try {
    for (const auto& g : o.grids) {
      int r = 0, c = 0;
      cdas::parse_grid(g, r, c);
    }
    report = cdas::run_bench(config, registry, o);
  } catch (const std::invalid_argument& e) {
    throw cdas::ConfigError(e.what());
  }
  const std::string text = cdas::render_report(report, a.format);
  std::cout << text;
  if (!a.out.empty()) {
    cdas::write_file_atomic(a.out, text);
    spdlog::info("bench: wrote {}", a.out);
  }
  return 0;
}
#endif

}  // namespace

// A subcommand: its CLI11 node and what runs when it was given. Each add_* function owns its
// options (shared with the run function).
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

// --shard given with an empty value is refused here (an absent flag means every trial or episode).
CLI::Validator shard_flag() {
  return CLI::Validator([](std::string& v) { return v.empty() ? std::string("expected i/N, for example 0/4; got an empty value") : std::string(); },
                        "i/N");
}

Command add_evaluate(CLI::App& app) {
  struct Options {
    CommonOptions common;
    std::string trace, shard;
    bool print_config = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("evaluate", "evaluate search policies on seeded trials");
  add_common(cmd, o->common);
  cmd->add_option("--trace", o->trace, "write one JSON line per executed action (FILE.<policy>.jsonl when several policies)");
  cmd->add_flag("--print-config", o->print_config, "print the resolved config before running");
  cmd->add_option("--shard", o->shard,
                  "run the i-th of N contiguous parts of the trials, as i/N, into eval.out_dir/shard<i>of<N>")
      ->check(shard_flag());
  return {cmd, [o] { return run_evaluate(o->common, o->trace, o->print_config, o->shard); }};
}

Command add_merge_eval(CLI::App& app) {
  struct Options {
    std::vector<std::string> inputs;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("merge-eval", "join the shards of an evaluation into one results folder");
  cmd->add_option("shards", o->inputs, "shard folders (each with results.json and config.yaml)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--out", o->out, "output folder")->required();
  return {cmd, [o] { return run_merge_eval(o->inputs, o->out); }};
}

Command add_compare(CLI::App& app) {
  auto args = std::make_shared<std::vector<std::string>>();
  auto format = std::make_shared<std::string>("md");
  auto* cmd = app.add_subcommand(
      "compare", "paired differences of one policy across evaluations of the same trials (e.g. two model rounds)");
  cmd->add_option("runs", *args, "BASE:POLICY OTHER:POLICY ...: a results.json (or its folder) and a policy it ran")
      ->required()
      ->expected(2, 1000);
  cmd->add_option("-f,--format", *format, "md (a markdown table) or json")->check(CLI::IsMember({"md", "json"}));
  return {cmd, [args, format] { return run_compare(*args, *format); }};
}

Command add_view(CLI::App& app) {
  struct Options {
    std::vector<std::string> traces;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("view", "one self-contained HTML page that replays traces of cdas evaluate --trace");
  cmd->add_option("traces", o->traces, "trace files of the same trials, one per policy (shown side by side)")->required();
  cmd->add_option("-o,--out", o->out, "the HTML file")->required();
  return {cmd, [o] {
            const cdas::ViewSummary s = cdas::write_view(o->traces, o->out);
            std::string policies;
            for (const auto& p : s.policies) policies += (policies.empty() ? "" : ", ") + p;
            spdlog::info("view: {} trials of {} in {} ({:.0f} kB)", s.trials, policies, o->out, s.bytes / 1e3);
            return 0;
          }};
}

Command add_generate(CLI::App& app) {
  struct Options {
    CommonOptions common;
    std::string shard, out;
    bool overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("generate", "simulate behaviour-policy episodes with reward labels into HDF5");
  add_common(cmd, o->common);
  cmd->add_option("--shard", o->shard, "write the i-th of N disjoint parts, as i/N (e.g. 0/4)")->check(shard_flag());
  cmd->add_option("-o,--out", o->out, "output file (default: data.out, with .shard<i>of<N> when sharded)");
  cmd->add_flag("--overwrite", o->overwrite, "replace an existing output that is not a cdas episode file");
  return {cmd, [o] { return run_generate(o->common, o->shard, o->out, o->overwrite); }};
}

Command add_merge(CLI::App& app) {
  struct Options {
    std::vector<std::string> inputs;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("merge", "join generated shards into one episode file");
  cmd->add_option("inputs", o->inputs, "shard files")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out, "output file")->required();
  return {cmd, [o] { return run_merge(o->inputs, o->out); }};
}

Command add_select(CLI::App& app) {
  struct Options {
    std::string in, out, median_of, paired_with, append;
    int recovered_within = 0;
    bool overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("select", "keep the episodes of a file that recovered early (for training on a planner's own data)");
  cmd->add_option("input", o->in, "episode file")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out, "output episode file")->required();
  auto* within = cmd->add_option("--recovered-within", o->recovered_within, "keep episodes recovered within N measurements")
                     ->check(CLI::Range(1, 100000000));
  auto* median = cmd->add_option("--median-of", o->median_of,
                                  "the bound: the median first recovery of this episode file (e.g. EIG's)")
                     ->check(CLI::ExistingFile)
                     ->excludes(within);
  cmd->add_option("--paired-with", o->paired_with,
                  "keep an episode that recovered no later than the same scenario's episode of this file "
                  "(another policy's, generated with the same seed)")
      ->check(CLI::ExistingFile)
      ->excludes(within)
      ->excludes(median);
  cmd->add_option("--append", o->append, "write every episode of this file after the kept ones (e.g. the teacher's data)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--overwrite", o->overwrite, "replace an existing output file");
  return {cmd, [o] {
            return run_select(o->in, o->out,
                              cdas::EpisodeSelection{o->recovered_within, o->median_of, o->overwrite, o->paired_with, o->append});
          }};
}

Command add_train(CLI::App& app) {
  struct Options {
    CommonOptions common;
    bool resume = false, overwrite = false;
    long long stop_after = -1;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "train", "train a model family (train.model: trajectory | return | distance | iql | diffuser | diffuser_value)");
  add_common(cmd, o->common);
  cmd->add_flag("--resume", o->resume, "continue from train.out/checkpoint.pt");
  cmd->add_flag("--overwrite", o->overwrite, "start again over an existing checkpoint in train.out");
  cmd->add_option("--stop-after", o->stop_after, "stop at this step (with a checkpoint), keeping the schedule of train.steps")
      ->check(CLI::PositiveNumber);
#ifdef CDAS_WITH_TORCH
  return {cmd, [o] { return run_train(o->common, o->resume, o->overwrite, o->stop_after); }};
#else
  return {cmd, [o] { return run_in_torch_part("cdas train", o); }};
#endif
}

Command add_export(CLI::App& app) {
  struct Options {
    std::string checkpoint, out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("export", "write a checkpoint's model as a self-contained inference bundle (safetensors + JSON)");
  cmd->add_option("--checkpoint", o->checkpoint, "checkpoint file or run folder")->required();
  cmd->add_option("-o,--out", o->out, "bundle folder to write")->required();
#ifdef CDAS_WITH_TORCH
  return {cmd, [o] { return run_export(o->checkpoint, o->out); }};
#else
  return {cmd, [o] { return run_in_torch_part("cdas export", o); }};
#endif
}

Command add_bench(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand(
      "bench", "per-decision time of the policies, the sampler's GFLOP/s and a GEMM peak (llama-bench style)");
  add_common(cmd, a->common);
  cmd->add_option("--tests", a->tests, "comma-separated: gemm, decision, train")->capture_default_str();
  cmd->add_option("-p,--policies", a->policies, "comma-separated policies (default: all registered)");
  cmd->add_option("-g,--grid", a->grids,
                  "comma-separated grids, e.g. 1x16,8x8,16x16,32x32 (default: 1x16,8x8; with --from-config the config's)");
  cmd->add_option("-n,--samples", a->samples, "planner N_diff values (default: the paper's per grid)");
  cmd->add_option("--steps", a->steps, "planner sampling steps (default: 32)");
  cmd->add_option("--rollouts", a->rollouts, "CAST rollouts (default: the paper's per grid)");
  cmd->add_option("-t,--threads", a->threads, "thread counts (default: all cores)");
  cmd->add_option("-r,--reps", a->reps, "timed repetitions")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-warmup", a->no_warmup, "skip the untimed warm-up decision");
  cmd->add_option("-o,--output", a->format, "md, csv or json")->capture_default_str();
  cmd->add_option("--out", a->out, "also write the report to this file");
  cmd->add_flag("--from-config", a->from_config,
                "time the -c config's planner and baseline models, N, steps and CAST rollouts (not --checkpoints')");
  cmd->add_option("--checkpoints", a->checkpoints, "folder of <grid>_sigma<sigma>_<family> checkpoints")->capture_default_str();
  cmd->add_flag("--profile", a->profile,
                "also split each timed decision by operator (self CPU time per phase and operator, convolutions by shape)");
  cmd->add_option("--train-batch", a->train_batch, "batch of the train test's optimiser step")
      ->capture_default_str()
      ->check(CLI::Range(1, 65536));
  cmd->add_option("--profile-min-share", a->profile_min_share,
                  "with --profile, operators under this percentage of the operator time are summed into one row")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--gat-radius", a->gat_radius,
                  "attention radius of the untrained return/distance models of grids without checkpoints (-1: dense)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 2048));
#ifdef CDAS_WITH_TORCH
  return {cmd, [a] { return run_bench(*a); }};
#else
  return {cmd, [a] { return run_in_torch_part("cdas bench", a); }};
#endif
}

struct OptimismBiasArgs {
  int trial = 0, decisions = 4;
  std::string out_dir;
};

#ifdef CDAS_WITH_TORCH
int run_optimism_bias(const CommonOptions& o, const OptimismBiasArgs& args) {
  const cdas::Config config = load_config(o.config_path, o.overrides);
  cdas::OptimismBiasOptions bias;
  bias.trial = args.trial;
  bias.decisions = args.decisions;
  bias.out_dir = args.out_dir;
  const auto s = cdas::explain_optimism_bias(config, bias, scripts_dir());
  std::printf("optimism bias over %d frames of %d decisions: belief mean at the target generated %.3f, real %.3f; "
              "peak mean generated %.3f, real %.3f\n",
              s.frames, s.decisions, s.generated_target_mean, s.real_target_mean, s.generated_peak, s.real_peak);
  spdlog::info("wrote {}{}", s.json, s.png.empty() ? std::string() : " and " + s.png);
  return 0;
}
#endif

// explain optimism-bias and explain coverage-bound.
std::vector<Command> add_explain(CLI::App& app) {
  struct Options {
    CommonOptions bias_common, coverage_common;
    OptimismBiasArgs bias;
  };
  auto o = std::make_shared<Options>();
  auto* explain = app.add_subcommand("explain", "figures that explain a policy's behaviour");
  explain->require_subcommand(1);
  auto* bias = explain->add_subcommand(
      "optimism-bias", "replay one trial of the diffuser policy: generated beliefs against the real ones (PNG + JSON)");
  add_common(bias, o->bias_common);
  bias->add_option("--trial", o->bias.trial, "evaluation trial to replay")->capture_default_str();
  bias->add_option("--decisions", o->bias.decisions, "decisions to draw")->capture_default_str()->check(CLI::Range(1, 100000));
  bias->add_option("--out", o->bias.out_dir, "output folder (default: eval.out_dir)");
  auto* coverage = explain->add_subcommand(
      "coverage-bound", "fewest expected measurements any policy needs to recover one uniformly placed target (k = 1)");
  add_common(coverage, o->coverage_common);
#ifdef CDAS_WITH_TORCH
  return {{bias, [o] { return run_optimism_bias(o->bias_common, o->bias); }},
          {coverage, [o] { return run_coverage_bound(o->coverage_common); }}};
#else
  return {{bias, [o] { return run_in_torch_part("cdas explain optimism-bias", o); }},
          {coverage, [o] { return run_in_torch_part("cdas explain coverage-bound", o); }}};
#endif
}

Command add_policies(CLI::App& app) {
  auto* cmd = app.add_subcommand("policies", "list the registered policies");
  return {cmd, [] {
            const auto registry = make_registry();
            for (const auto& n : registry.names()) std::cout << n << "\t" << registry.summary(n) << "\n";
            return 0;
          }};
}

Command add_show_config(CLI::App& app) {
  struct Options {
    CommonOptions common;
    std::string key, describe;
    bool markdown = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("config", "print the resolved config as YAML, one key's value, or what every key means");
  add_common(cmd, o->common);
  cmd->add_option("--key", o->key, "print only this key's value (e.g. data.out), for scripts");
  auto* describe = cmd->add_option("--describe", o->describe,
                                   "describe every key (or those of one SECTION, e.g. planner): type, default, "
                                   "allowed values and meaning")
                       ->expected(0, 1);
  cmd->add_flag("--markdown", o->markdown, "with --describe: a markdown table (docs/configs.md is made of it)");
  return {cmd, [o, describe] {
            if (describe->count() > 0) {
              std::cout << cdas::describe_config(cdas::Config{}, o->describe, o->markdown);
              return 0;
            }
            const cdas::Config config = cdas::load_config(o->common.config_path, o->common.overrides);
            if (o->key.empty()) {
              std::cout << config.to_yaml();
              return 0;
            }
            std::cout << config.value_of(o->key) << "\n";
            return 0;
          }};
}

int main(int argc, char** argv) {
  command_line = argv;
  CLI::App app{"cdas: cost-aware diffusion active search"};
  app.require_subcommand(1);
  int verbose = 0;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "more log output (-vv for trace)");
  app.add_flag("-q,--quiet", quiet, "only warnings and errors");
  std::vector<Command> commands = {add_evaluate(app), add_merge_eval(app), add_compare(app), add_generate(app), add_merge(app),
                                   add_select(app),   add_train(app),    add_export(app),     add_bench(app)};
  for (auto& c : add_explain(app)) commands.push_back(std::move(c));
  commands.push_back(add_view(app));
  commands.push_back(add_policies(app));
  commands.push_back(add_show_config(app));
  // -v/-q are accepted before or after the subcommand.
  for (auto& c : commands) {
    c.app->add_flag("-v,--verbose", verbose, "more log output");
    c.app->add_flag("-q,--quiet", quiet, "only warnings and errors");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the message (or the help)
    return code == 0 ? 0 : 2;      // a bad command line is bad input, like a bad config
  }
  cdas::init_logging(quiet ? -1 : verbose);
  try {
    for (auto& c : commands)
      if (*c.app) {
        const int code = c.run();
        std::cout.flush();
        if (!std::cout) {  // a full disk or a closed pipe: the output the user asked for is lost
          spdlog::error("cannot write the output to standard output (disk full, or the reader closed it)");
          return code == 0 ? 1 : code;
        }
        return code;
      }
  } catch (const cdas::InputError& e) {  // a config key, a value or a file's content: exit 2
    spdlog::error("{}", e.what());
    cdas::write_launcher_error_file(e.what());
    return 2;
  } catch (const std::bad_alloc&) {  // past every estimate of limits.max_memory_mb
    const std::string what =
        "out of memory (std::bad_alloc): the machine could not give this run the memory it asked for; make the "
        "work smaller (fewer trials, episodes, samples or a smaller batch), or lower limits.max_memory_mb to have "
        "such work refused up front";
    spdlog::error("{}", what);
    cdas::write_launcher_error_file(what);
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    cdas::write_launcher_error_file(e.what());
    return 1;
  }
  return 0;
}
