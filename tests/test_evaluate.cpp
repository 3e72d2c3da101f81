#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "core/config.h"
#include "core/files.h"
#include "eval/evaluate.h"

using namespace cdas;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("cdas_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
}  // namespace

TEST(Evaluate, SameResultsForAnyThreadCount) {
  PolicyRegistry r;
  register_search_policies(r);
  Config c = parse_config("grid: {rows: 8, cols: 8}\neval: {trials: 6, max_measurements: 20, policies: [eig, ts]}\n"
                          "team: {agents: 2, p_drop: 0.2, delay_s: 0.5}\ntargets: {k: 2}\n",
                          "t");
  EvaluateOptions o;
  o.progress = false;
  c.threads = 1;
  const auto a = evaluate_policies(c, r, o);
  c.threads = 3;
  const auto b = evaluate_policies(c, r, o);
  ASSERT_EQ(a.size(), 2u);
  for (size_t p = 0; p < a.size(); ++p) {
    EXPECT_EQ(a[p].recovery_mean, b[p].recovery_mean);
    EXPECT_EQ(a[p].first_recovery, b[p].first_recovery);
    EXPECT_EQ(a[p].cost_to_recovery_s, b[p].cost_to_recovery_s);
  }
}

TEST(Evaluate, StandardError) {
  const Stat s = mean_and_se({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.se, std::sqrt(5.0 / 3.0) / 2.0, 1e-15);
  EXPECT_EQ(mean_and_se({3}).se, 0.0);
}

TEST(Evaluate, LowNoiseOneDimensionRecoversOnceTheTargetIsSeen) {
  PolicyRegistry r;
  register_search_policies(r);
  const Config c = parse_config("eval: {trials: 10, max_measurements: 30, policies: [eig]}\n", "t");
  EvaluateOptions o;
  o.progress = false;
  const auto s = evaluate_policies(c, r, o);
  for (int f : s[0].first_recovery) {
    if (f >= 0) {
      EXPECT_GE(f, 1);
    }
  }
  EXPECT_EQ(s[0].recovery_mean[0], 0.0);
  EXPECT_GE(s[0].recovered_trials, 8);  // sigma = 1/16: a look at the target is nearly decisive
}

#ifdef CDAS_BIN
using test_util::run_cli;

TEST(Cli, ConfigErrorsExitWithTwoAndNameTheKey) {
  const fs::path dir = temp_dir("cli_err");
  const fs::path cfg = dir / "bad.yaml";
  std::ofstream(cfg) << "grid: {rows: 8, colls: 8}\n";
  EXPECT_EQ(run_cli("evaluate --config " + cfg.string(), dir / "log1"), 2);
  EXPECT_NE(read_file((dir / "log1").string()).find("unknown key 'grid.colls'"), std::string::npos);
  EXPECT_EQ(run_cli("evaluate --config " + (dir / "missing.yaml").string(), dir / "log2"), 2);
  EXPECT_NE(read_file((dir / "log2").string()).find("missing.yaml"), std::string::npos);
  EXPECT_EQ(run_cli("evaluate --set sensing.sigma=-1", dir / "log3"), 2);
  EXPECT_NE(read_file((dir / "log3").string()).find("sensing.sigma"), std::string::npos);
  EXPECT_EQ(run_cli("evaluate --set eval.policies=[eig,nope]", dir / "log4"), 2);
  EXPECT_NE(read_file((dir / "log4").string()).find("unknown policy 'nope'"), std::string::npos);
  EXPECT_NE(run_cli("evaluate --no-such-flag", dir / "log5"), 0);
  fs::remove_all(dir);
}

TEST(Cli, EvaluateWritesResultsConfigAndTrace) {
  const fs::path dir = temp_dir("cli_eval");
  const std::string args = "evaluate -q --set grid.rows=4 --set grid.cols=4 --set eval.trials=3 "
                           "--set eval.max_measurements=5 --set eval.policies=[eig] --set eval.plots=false "
                           "--set eval.out_dir=" + (dir / "out").string() + " --trace " + (dir / "trace.jsonl").string();
  ASSERT_EQ(run_cli(args, dir / "log"), 0) << read_file((dir / "log").string());
  const auto results = nlohmann::json::parse(read_file((dir / "out/results.json").string()));
  EXPECT_EQ(results["policies"]["eig"]["recovery"]["mean"].size(), 6u);
  EXPECT_EQ(results["config"]["grid"]["rows"], 4);
  const Config back = load_config((dir / "out/config.yaml").string());
  EXPECT_EQ(back.grid.rows, 4);
  EXPECT_EQ(back.eval.trials, 3);
  EXPECT_TRUE(fs::exists(dir / "out/curves.csv"));
  std::ifstream trace(dir / "trace.jsonl");
  int lines = 0;
  for (std::string line; std::getline(trace, line); ++lines) {
    const auto j = nlohmann::json::parse(line);
    std::vector<std::string> keys;
    for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
    std::sort(keys.begin(), keys.end());
    EXPECT_EQ(keys, (std::vector<std::string>{"action", "agent", "cells", "cost_s", "mean", "recovered", "t",
                                              "time_s", "trial", "var", "y"}));
    EXPECT_EQ(j["cells"].size(), j["y"].size());
    EXPECT_EQ(j["mean"].size(), 16u);
    EXPECT_EQ(j["t"], lines % 5);
  }
  EXPECT_EQ(lines, 15);
  fs::remove_all(dir);
}
#endif
