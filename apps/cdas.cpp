// The cdas command-line app: parses arguments, loads the config and calls the library.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/files.h"
#include "core/logging.h"
#include "eval/evaluate.h"
#include "policies/policy.h"

#ifndef CDAS_SOURCE_DIR
#define CDAS_SOURCE_DIR "."
#endif

namespace {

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
  return registry;
}

int run_evaluate(const CommonOptions& o, const std::string& trace, bool print_config) {
  const cdas::Config config = cdas::load_config(o.config_path, o.overrides);
  if (print_config) std::cout << config.to_string();
  spdlog::info("evaluate: {} on {}x{} grid, sigma {}, k {}, J {}, {} trials x {} measurements, {} threads",
               [&] {
                 std::string s;
                 for (const auto& p : config.eval.policies) s += (s.empty() ? "" : ",") + p;
                 return s;
               }(),
               config.grid.rows, config.grid.cols, config.sensing.sigma, config.targets.k, config.team.agents,
               config.eval.trials, config.eval.max_measurements, config.resolved_threads());
  const auto registry = make_registry();
  cdas::EvaluateOptions options;
  options.trace_path = trace;
  const auto summaries = cdas::evaluate_policies(config, registry, options);
  cdas::write_evaluation(config, summaries);
  std::cout << cdas::summary_table(config, summaries);
  spdlog::info("results in {}/ (results.json, curves.csv, config.yaml)", config.eval.out_dir);
  if (config.eval.plots && cdas::draw_plots(config.eval.out_dir, scripts_dir()))
    spdlog::info("plots: {0}/recovery.png, {0}/cost.png", config.eval.out_dir);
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

  auto* policies = app.add_subcommand("policies", "list the registered policies");

  CommonOptions show_opts;
  auto* show = app.add_subcommand("config", "print the resolved config as YAML");
  add_common(show, show_opts);

  // -v/-q are accepted before or after the subcommand.
  for (auto* sub : {evaluate, show, policies}) {
    sub->add_flag("-v,--verbose", verbose, "more log output");
    sub->add_flag("-q,--quiet", quiet, "only warnings and errors");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  cdas::init_logging(quiet ? -1 : verbose);
  try {
    if (*evaluate) return run_evaluate(eval_opts, trace, print_config);
    if (*show) {
      std::cout << cdas::load_config(show_opts.config_path, show_opts.overrides).to_yaml();
      return 0;
    }
    if (*policies) {
      const auto registry = make_registry();
      for (const auto& n : registry.names()) std::cout << n << "\t" << registry.summary(n) << "\n";
      return 0;
    }
  } catch (const cdas::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
