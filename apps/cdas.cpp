// The cdas command-line app: parses arguments, loads the config and calls the library.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "config/config.h"
#include "core/limits.h"
#include "core/files.h"
#include "core/logging.h"
#include "datasets/episodes.h"
#include "datasets/generate.h"
#include "eval/evaluate.h"
#include "trainers/trainer.h"
#include "bench/decision_bench.h"
#include "explain/coverage_bound.h"
#include "explain/optimism_bias.h"
#include "models/bundle.h"
#include "models/checkpoint.h"
#include "sim/policy.h"
#include "planner/learned.h"
#include "policies/builtin.h"
#include "eval/eval_config.h"

#ifndef CDAS_SOURCE_DIR
#define CDAS_SOURCE_DIR "."
#endif

namespace {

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
  cdas::register_learned_policies(registry);
  return registry;
}

void report_evaluation(const cdas::EvalLayerConfig& config, const std::vector<cdas::PolicySummary>& summaries,
                       const std::string& dir) {
  std::cout << cdas::summary_table(config, summaries);
  spdlog::info("results in {}/ (results.json, curves.csv, config.yaml)", dir);
  if (config.eval.plots && cdas::draw_plots(dir, scripts_dir()))
    spdlog::info("plots: {0}/recovery.png, {0}/cost.png", dir);
}

int run_evaluate(const CommonOptions& o, const std::string& trace, bool print_config, const std::string& shard) {
  const cdas::Config config = load_config(o.config_path, o.overrides);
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
  const auto registry = make_registry();
  const auto summaries = cdas::evaluate_policies(config, registry, options);
  const std::string dir = part.count == 1 ? config.eval.out_dir
                                          : config.eval.out_dir + "/shard" + std::to_string(part.index) + "of" +
                                                std::to_string(part.count);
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

int run_generate(const CommonOptions& o, const std::string& shard, const std::string& out) {
  const cdas::Config config = load_config(o.config_path, o.overrides);
  cdas::GenerateOptions options;
  if (!shard.empty()) cdas::parse_shard(shard, options.shard_index, options.shard_count);
  options.out = out;
  spdlog::info("generate: {} episodes x {} steps of '{}' on {}x{}, sigma {}, {} label samples, shard {}/{}, {} threads",
               config.data.episodes, config.data.steps, config.data.policy, config.grid.rows, config.grid.cols,
               config.sensing.sigma, config.data.label_samples, options.shard_index, options.shard_count,
               config.resolved_threads());
  const auto registry = make_registry();
  const auto s = cdas::generate_episodes(config, registry, options);
  spdlog::info("wrote {} (episodes {}..{}) in {:.1f} s ({:.0f} episodes/s); mean reward label {:.3f}, recovered at "
               "the end {:.1f}%",
               s.path, s.first_episode, s.first_episode + s.episodes - 1, s.seconds,
               s.seconds > 0 ? s.episodes / s.seconds : 0.0, s.mean_reward, 100.0 * s.recovered_at_end);
  cdas::write_file_atomic(s.path + ".config.yaml", config.to_yaml());
  return 0;
}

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

int run_merge(const std::vector<std::string>& inputs, const std::string& out) {
  cdas::merge_episode_files(inputs, out, cdas::config_parser());
  const auto f = cdas::EpisodeFile::open(out);
  spdlog::info("merged {} files into {} ({} episodes)", inputs.size(), out, f.episodes());
  return 0;
}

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

struct BenchArgs {
  CommonOptions common;
  std::string tests = "gemm,decision", policies, grids = "1x16,8x8", samples, steps, rollouts, threads, format = "md",
              out, checkpoints = "checkpoints";
  int reps = 5;
  bool no_warmup = false;
};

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
  o.grids = split_list(a.grids);
  if (o.grids.empty()) throw cdas::ConfigError("--grid '" + a.grids + "': no grid given; expected ROWSxCOLS[,ROWSxCOLS...]");
  o.samples = split_ints(a.samples, "--samples", 1000000);
  o.steps = split_ints(a.steps, "--steps");
  o.rollouts = split_ints(a.rollouts, "--rollouts");
  o.threads = split_ints(a.threads, "--threads", 256);
  o.reps = a.reps;
  o.warmup = a.no_warmup ? 0 : 1;
  o.checkpoints = a.checkpoints;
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdas: cost-aware diffusion active search"};
  app.require_subcommand(1);
  int verbose = 0;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "more log output (-vv for trace)");
  app.add_flag("-q,--quiet", quiet, "only warnings and errors");

  CommonOptions eval_opts;
  std::string trace;
  bool print_config = false;
  auto* evaluate = app.add_subcommand("evaluate", "evaluate search policies on seeded trials");
  add_common(evaluate, eval_opts);
  evaluate->add_option("--trace", trace,
                       "write one JSON line per executed action (FILE.<policy>.jsonl when several policies)");
  evaluate->add_flag("--print-config", print_config, "print the resolved config before running");
  std::string eval_shard;
  evaluate->add_option("--shard", eval_shard,
                       "run the i-th of N contiguous parts of the trials, as i/N, into eval.out_dir/shard<i>of<N>");

  std::vector<std::string> merge_eval_inputs;
  std::string merge_eval_out;
  auto* merge_eval = app.add_subcommand("merge-eval", "join the shards of an evaluation into one results folder");
  merge_eval->add_option("shards", merge_eval_inputs, "shard folders (each with results.json and config.yaml)")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge_eval->add_option("-o,--out", merge_eval_out, "output folder")->required();

  CommonOptions gen_opts;
  std::string shard, gen_out;
  auto* generate = app.add_subcommand("generate", "simulate behaviour-policy episodes with reward labels into HDF5");
  add_common(generate, gen_opts);
  generate->add_option("--shard", shard, "write the i-th of N disjoint parts, as i/N (e.g. 0/4)");
  generate->add_option("-o,--out", gen_out, "output file (default: data.out, with .shard<i>of<N> when sharded)");

  std::vector<std::string> merge_inputs;
  std::string merge_out;
  auto* merge = app.add_subcommand("merge", "join generated shards into one episode file");
  merge->add_option("inputs", merge_inputs, "shard files")->required()->check(CLI::ExistingFile);
  merge->add_option("-o,--out", merge_out, "output file")->required();

  CommonOptions train_opts;
  bool resume = false;
  long long stop_after = -1;
  auto* train = app.add_subcommand("train", "train a model family (train.model: trajectory | return | distance | iql | diffuser | diffuser_value)");
  add_common(train, train_opts);
  train->add_flag("--resume", resume, "continue from train.out/checkpoint.pt");
  bool overwrite = false;
  train->add_flag("--overwrite", overwrite, "start again over an existing checkpoint in train.out");
  train->add_option("--stop-after", stop_after, "stop at this step (with a checkpoint), keeping the schedule of train.steps");

  std::string export_ckpt, export_out;
  auto* exporter = app.add_subcommand("export", "write a checkpoint's model as a self-contained inference bundle (safetensors + JSON)");
  exporter->add_option("--checkpoint", export_ckpt, "checkpoint file or run folder")->required();
  exporter->add_option("-o,--out", export_out, "bundle folder to write")->required();

  BenchArgs bench_args;
  auto* bench = app.add_subcommand("bench", "per-decision time of the policies, the sampler's GFLOP/s and a GEMM peak (llama-bench style)");
  add_common(bench, bench_args.common);
  bench->add_option("--tests", bench_args.tests, "comma-separated: gemm, decision")->capture_default_str();
  bench->add_option("-p,--policies", bench_args.policies, "comma-separated policies (default: all registered)");
  bench->add_option("-g,--grid", bench_args.grids, "comma-separated grids, e.g. 1x16,8x8,16x16,32x32")->capture_default_str();
  bench->add_option("-n,--samples", bench_args.samples, "planner N_diff values (default: the paper's per grid)");
  bench->add_option("--steps", bench_args.steps, "planner sampling steps (default: 32)");
  bench->add_option("--rollouts", bench_args.rollouts, "CAST rollouts (default: the paper's per grid)");
  bench->add_option("-t,--threads", bench_args.threads, "thread counts (default: all cores)");
  bench->add_option("-r,--reps", bench_args.reps, "timed repetitions")->capture_default_str()->check(CLI::Range(1, 100000));
  bench->add_flag("--no-warmup", bench_args.no_warmup, "skip the untimed warm-up decision");
  bench->add_option("-o,--output", bench_args.format, "md, csv or json")->capture_default_str();
  bench->add_option("--out", bench_args.out, "also write the report to this file");
  bench->add_option("--checkpoints", bench_args.checkpoints, "folder of <grid>_sigma<sigma>_<family> checkpoints")->capture_default_str();

  CommonOptions explain_opts;
  cdas::OptimismBiasOptions bias_opts;
  auto* explain = app.add_subcommand("explain", "figures that explain a policy's behaviour");
  explain->require_subcommand(1);
  auto* bias = explain->add_subcommand(
      "optimism-bias", "replay one trial of the diffuser policy: generated beliefs against the real ones (PNG + JSON)");
  add_common(bias, explain_opts);
  bias->add_option("--trial", bias_opts.trial, "evaluation trial to replay")->capture_default_str();
  bias->add_option("--decisions", bias_opts.decisions, "decisions to draw")->capture_default_str()->check(CLI::Range(1, 100000));
  bias->add_option("--out", bias_opts.out_dir, "output folder (default: eval.out_dir)");

  CommonOptions coverage_opts;
  auto* coverage = explain->add_subcommand(
      "coverage-bound",
      "fewest expected measurements any policy needs to recover one uniformly placed target (k = 1)");
  add_common(coverage, coverage_opts);

  auto* policies = app.add_subcommand("policies", "list the registered policies");

  CommonOptions show_opts;
  auto* show = app.add_subcommand("config", "print the resolved config as YAML");
  add_common(show, show_opts);

  // -v/-q are accepted before or after the subcommand.
  for (auto* sub : {evaluate, merge_eval, show, policies, generate, merge, train, exporter, bench, bias, coverage}) {
    sub->add_flag("-v,--verbose", verbose, "more log output");
    sub->add_flag("-q,--quiet", quiet, "only warnings and errors");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the message (or the help)
    return code == 0 ? 0 : 2;      // a bad command line is bad input, like a bad config
  }
  cdas::init_logging(quiet ? -1 : verbose);
  try {
    if (*evaluate) return run_evaluate(eval_opts, trace, print_config, eval_shard);
    if (*merge_eval) return run_merge_eval(merge_eval_inputs, merge_eval_out);
    if (*generate) return run_generate(gen_opts, shard, gen_out);
    if (*merge) return run_merge(merge_inputs, merge_out);
    if (*train) return run_train(train_opts, resume, overwrite, stop_after);
    if (*bench) return run_bench(bench_args);
    if (*coverage) return run_coverage_bound(coverage_opts);
    if (*bias) {
      const cdas::Config config = load_config(explain_opts.config_path, explain_opts.overrides);
      const auto s = cdas::explain_optimism_bias(config, bias_opts, scripts_dir());
      std::printf("optimism bias over %d frames of %d decisions: belief mean at the target generated %.3f, real %.3f; "
                  "peak mean generated %.3f, real %.3f\n",
                  s.frames, s.decisions, s.generated_target_mean, s.real_target_mean, s.generated_peak, s.real_peak);
      spdlog::info("wrote {}{}", s.json, s.png.empty() ? std::string() : " and " + s.png);
      return 0;
    }
    if (*exporter) return run_export(export_ckpt, export_out);
    if (*show) {
      std::cout << cdas::load_config(show_opts.config_path, show_opts.overrides).to_yaml();
      return 0;
    }
    if (*policies) {
      const auto registry = make_registry();
      for (const auto& n : registry.names()) std::cout << n << "\t" << registry.summary(n) << "\n";
      return 0;
    }
  } catch (const cdas::InputError& e) {  // a config key, a value or a file's content: exit 2
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
