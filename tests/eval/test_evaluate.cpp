#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "config/config.h"
#include "core/files.h"
#include "core/process.h"
#include "eval/evaluate.h"
#include "eval/summary.h"
#include "policies/builtin.h"
#include "temp_dir.h"

using namespace cdas;
namespace fs = std::filesystem;

using test_util::temp_dir;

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

// cdas runs no model itself: an evaluation with a learned policy is handed to cdas-torch (execv,
// same arguments), and gives the trials that cdas-torch gives when started directly.
TEST(Cli, LearnedPoliciesRunThroughTheTorchPartWithTheSameTrials) {
  const fs::path dir = temp_dir("cli_torch_part");
  const std::string bin = CDAS_BIN;
  const std::string torch_bin = bin.substr(0, bin.rfind('/') + 1) + "cdas-torch";
  ASSERT_TRUE(fs::exists(torch_bin)) << torch_bin;
  const std::string args = " evaluate -q --set eval.trials=2 --set eval.max_measurements=4 --set eval.plots=false "
                           "--set 'eval.policies=[eig,das]' --set planner.samples=16 --set threads=1 --set eval.out_dir=";
  const std::string src = CDAS_SOURCE_DIR;  // the default config's checkpoints are relative to it
  ASSERT_EQ(run_cli(args + (dir / "light").string(), dir / "log1", src), 0) << read_file((dir / "log1").string());
  const std::string cmd = "cd '" + src + "' && " + torch_bin + args + (dir / "torch").string() + " > '" +
                          (dir / "log2").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file((dir / "log2").string());
  const auto light = nlohmann::json::parse(read_file((dir / "light" / "results.json").string()));
  const auto torch = nlohmann::json::parse(read_file((dir / "torch" / "results.json").string()));
  for (const char* policy : {"eig", "das"}) {
    auto light_trials = light["policies"][policy]["trials"], torch_trials = torch["policies"][policy]["trials"];
    for (auto* trials : {&light_trials, &torch_trials})
      for (auto& t : *trials) t.erase("decision_s");  // timings
    EXPECT_EQ(light_trials, torch_trials) << policy;
    EXPECT_EQ(light["policies"][policy]["recovery"], torch["policies"][policy]["recovery"]) << policy;
  }
  EXPECT_EQ(light["provenance"], torch["provenance"]);
}

// No command replaces a file or folder that cdas did not write (without --overwrite where there is
// one), writes over its own input, or writes into a device: exit 2, the path named, nothing changed.
TEST(Cli, NoOutputReplacesWhatCdasDidNotWrite) {
  const fs::path dir = temp_dir("cli_outputs");
  const std::string d = dir.string() + "/";
  auto expect_refused = [&](const std::string& args, const std::string& said) {
    const fs::path log = dir / "log";
    EXPECT_EQ(run_cli(args, log, dir), 2) << args << "\n" << read_file(log.string());
    EXPECT_NE(read_file(log.string()).find(said), std::string::npos) << args << "\n" << read_file(log.string());
  };
  std::ofstream(dir / "notes.txt") << "the user's notes\n";
  fs::create_directories(dir / "user");
  std::ofstream(dir / "user" / "mine.txt") << "the user's file\n";
  const std::string gen = "generate -q --set data.episodes=4 --set data.steps=4 ";
  expect_refused(gen + "-o notes.txt", "generate -o 'notes.txt': exists and is not a cdas episode file");
  expect_refused(gen + "-o /dev/null", "generate -o '/dev/null': is not a regular file");
  expect_refused(gen + "-o user", "generate -o 'user': is a folder");
  ASSERT_EQ(run_cli(gen + "--shard 0/2 -o a.h5", dir / "log", dir), 0);
  ASSERT_EQ(run_cli(gen + "--shard 1/2 -o b.h5", dir / "log", dir), 0);
  ASSERT_EQ(run_cli(gen + "--shard 1/2 -o b.h5", dir / "log", dir), 0) << "an episode file of cdas is replaced";
  expect_refused("merge a.h5 b.h5 -o a.h5", "merge -o 'a.h5': is one of its inputs");
  expect_refused("merge a.h5 b.h5 -o notes.txt", "exists and is not a cdas episode file");
  const std::string ev = "evaluate -q --set eval.trials=2 --set eval.max_measurements=3 --set eval.policies=[eig] "
                         "--set eval.plots=false ";
  expect_refused(ev + "--set eval.out_dir=user", "the results folder 'user' holds files and no cdas results.json");
  expect_refused(ev + "--set eval.out_dir=notes.txt", "the results folder 'notes.txt' exists and is not a folder");
  expect_refused(ev + "--set eval.out_dir=ev --trace notes.txt", "--trace 'notes.txt': exists and is not a cdas trace");
  ASSERT_EQ(run_cli(ev + "--set eval.out_dir=ev --shard 0/2 --trace t.jsonl", dir / "log", dir), 0);
  ASSERT_EQ(run_cli(ev + "--set eval.out_dir=ev --shard 1/2 --trace t.jsonl", dir / "log", dir), 0)
      << "a trace and results of cdas are replaced";
  expect_refused("merge-eval ev/shard0of2 ev/shard1of2 -o ev/shard1of2", "is one of its shard folders");
  expect_refused("merge-eval ev/shard0of2 ev/shard1of2 -o user", "holds files and no cdas results.json");
  fs::create_directories(dir / "run");
  std::ofstream(dir / "run" / "metrics.jsonl") << "{\"step\": 1}\n";
  expect_refused("train -q --set train.data=a.h5 --set train.out=run --set train.steps=2",
                 "'run' holds files and no cdas run");
#ifdef CDAS_SOURCE_DIR
  const std::string ckpt = std::string(CDAS_SOURCE_DIR) + "/checkpoints/1x16_sigma0.0625_return";
  ASSERT_EQ(run_cli("export -q --checkpoint " + ckpt + " -o bundle", dir / "log", dir), 0) << read_file((dir / "log").string());
  std::ofstream(dir / "bundle" / "README.txt") << "the user's notes on this bundle\n";
  expect_refused("export -q --checkpoint " + ckpt + " -o bundle", "also holds 'README.txt'");
  EXPECT_TRUE(fs::exists(dir / "bundle" / "README.txt"));
#endif
  EXPECT_EQ(read_file((dir / "notes.txt").string()), "the user's notes\n");
  EXPECT_EQ(read_file((dir / "user" / "mine.txt").string()), "the user's file\n");
  EXPECT_EQ(read_file((dir / "run" / "metrics.jsonl").string()), "{\"step\": 1}\n");
  fs::remove_all(dir);
}

// merge-eval and compare check every trial record of a results file they read: a curve of another
// length, a first recovery outside the curve or a negative cost is refused by name (exit 2).
TEST(Cli, DamagedTrialRecordsAreRefusedByMergeEvalAndCompare) {
  const fs::path dir = temp_dir("cli_records");
  const std::string ev = "evaluate -q --set eval.trials=4 --set eval.max_measurements=5 --set 'eval.policies=[eig,random]' "
                         "--set eval.plots=false --set eval.out_dir=ev ";
  ASSERT_EQ(run_cli(ev + "--shard 0/2", dir / "log", dir), 0) << read_file((dir / "log").string());
  ASSERT_EQ(run_cli(ev + "--shard 1/2", dir / "log", dir), 0) << read_file((dir / "log").string());
  const fs::path results = dir / "ev" / "shard1of2" / "results.json";
  const std::string good = read_file(results.string());
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> damages = {
      {[](nlohmann::json& t) { t["recovered"] = ""; }, "has 0 entries; expected max_measurements + 1 = 6"},
      {[](nlohmann::json& t) { t["first_recovery"] = 2147483647; }, "'first_recovery' of trial 2 is 2147483647"},
      {[](nlohmann::json& t) { t["first_recovery"] = 0; }, "at which 'recovered' is 1"},
      {[](nlohmann::json& t) { t["cost_at_end_s"] = -3.0; }, "not finite numbers >= 0"},
  };
  for (const auto& [damage, said] : damages) {
    auto j = nlohmann::json::parse(good);
    damage(j["policies"]["eig"]["trials"][0]);
    write_file_atomic(results.string(), j.dump());
    fs::remove_all(dir / "merged");
    EXPECT_EQ(run_cli("merge-eval ev/shard0of2 ev/shard1of2 -o merged", dir / "log", dir), 2) << said;
    EXPECT_NE(read_file((dir / "log").string()).find(said), std::string::npos) << read_file((dir / "log").string());
    EXPECT_EQ(run_cli("compare ev/shard1of2:eig ev/shard1of2:random", dir / "log", dir), 2) << said;
    EXPECT_NE(read_file((dir / "log").string()).find(said), std::string::npos) << read_file((dir / "log").string());
  }
  write_file_atomic(results.string(), good);
  EXPECT_EQ(run_cli("merge-eval ev/shard0of2 ev/shard1of2 -o merged", dir / "log", dir), 0) << read_file((dir / "log").string());
  fs::remove_all(dir);
}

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
  EXPECT_EQ(run_cli("evaluate --set eval.reference=nope", dir / "log4r"), 2);
  const std::string log4r = read_file((dir / "log4r").string());
  EXPECT_NE(log4r.find("key 'eval.reference': unknown policy 'nope'; known: "), std::string::npos) << log4r;
  EXPECT_NE(log4r.find("eig_bernoulli"), std::string::npos) << log4r;
  // The rollouts simulate the probability rule: eig_rollout under the relative rule is refused.
  EXPECT_EQ(run_cli("evaluate --set recovery.rule=relative --set eval.policies=[eig_rollout] --set eval.out_dir=" +
                        (dir / "rollout").string(), dir / "log4x"), 2);
  EXPECT_NE(read_file((dir / "log4x").string()).find("key 'recovery.rule': the rollouts simulate the probability rule"),
            std::string::npos) << read_file((dir / "log4x").string());
  EXPECT_FALSE(fs::exists(dir / "rollout" / "results.json"));
  // Every kind of bad input exits 2: an unknown flag, a damaged file, shards that do not belong.
  EXPECT_EQ(run_cli("evaluate --no-such-flag", dir / "log5"), 2);
  EXPECT_EQ(run_cli("bench --reps 0", dir / "log6"), 2);
  std::ofstream(dir / "not.h5") << "not hdf5";
  EXPECT_EQ(run_cli("train --set train.data=" + (dir / "not.h5").string() + " --set train.out=" + (dir / "run").string(),
                    dir / "log7"), 2);
  EXPECT_NE(read_file((dir / "log7").string()).find((dir / "not.h5").string()), std::string::npos);
  EXPECT_EQ(run_cli("merge-eval " + (dir / "nothing").string() + " -o " + (dir / "merged").string(), dir / "log8"), 2);
  EXPECT_EQ(run_cli("evaluate --set limits.max_memory_mb=1", dir / "log9"), 2);
  EXPECT_NE(read_file((dir / "log9").string()).find("limits.max_memory_mb"), std::string::npos);
#ifdef CDAS_SOURCE_DIR
  // A planner whose decision would not fit is refused before its first decision, naming the setting.
  const std::string src = CDAS_SOURCE_DIR;
  EXPECT_EQ(run_cli("evaluate -q --config " + src + "/configs/eval/8x8_sigma0.2.yaml --set eval.policies=[das] "
                    "--set eval.trials=1 --set planner.samples=10000000 --set eval.out_dir=" + (dir / "das").string() +
                    " --set planner.trajectory=" + src + "/checkpoints/8x8_sigma0.2_trajectory --set planner.return=" +
                    src + "/checkpoints/8x8_sigma0.2_return --set planner.distance=" + src +
                    "/checkpoints/8x8_sigma0.2_distance",
                    dir / "log10"), 2);
  EXPECT_NE(read_file((dir / "log10").string())
                .find("one das decision with planner.samples = 10000000 on a 8x8 grid (one plan per model call) needs about"),
            std::string::npos) << read_file((dir / "log10").string());
  // Within a tight budget that one plan at a time fits, the plans go through the models in chunks.
  EXPECT_EQ(run_cli("evaluate --config " + src + "/configs/eval/8x8_sigma0.2.yaml --set eval.policies=[das,eig] "
                    "--set eval.trials=1 --set eval.max_measurements=1 --set limits.max_memory_mb=32 --set eval.plots=false "
                    "--set planner.samples=1000 --set planner.steps=4 "
                    "--set eval.out_dir=" + (dir / "das_chunked").string() +
                    " --set planner.trajectory=" + src + "/checkpoints/8x8_sigma0.2_trajectory --set planner.return=" +
                    src + "/checkpoints/8x8_sigma0.2_return --set planner.distance=" + src +
                    "/checkpoints/8x8_sigma0.2_distance",
                    dir / "log11"), 0) << read_file((dir / "log11").string());
  EXPECT_NE(read_file((dir / "log11").string()).find("over limits.max_memory_mb = 32; the models take"), std::string::npos)
      << read_file((dir / "log11").string());
#endif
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
  // What made it: the commit (a hash, or "unknown" outside git), the build and LibTorch.
  ASSERT_TRUE(results.contains("provenance"));
  EXPECT_FALSE(results["provenance"]["commit"].get<std::string>().empty());
  EXPECT_FALSE(results["provenance"]["build_type"].get<std::string>().empty());
  EXPECT_FALSE(results["provenance"]["libtorch"].get<std::string>().empty());
  const Config back = load_config((dir / "out/config.yaml").string());
  EXPECT_EQ(back.grid.rows, 4);
  EXPECT_EQ(back.eval.trials, 3);
  EXPECT_TRUE(fs::exists(dir / "out/curves.csv"));
  std::ifstream trace(dir / "trace.jsonl");
  int lines = 0, headers = 0;
  for (std::string line; std::getline(trace, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "trial") {
      // Each trial starts with its setting and hidden truth.
      EXPECT_EQ(j["schema"], kTraceSchema);
      EXPECT_EQ(j["trial"], headers);
      EXPECT_EQ(j["policy"], "eig");
      EXPECT_EQ(j["grid"]["rows"], 4);
      EXPECT_EQ(j["targets"].size(), 1u);
      EXPECT_EQ(j["starts"].size(), 1u);
      EXPECT_EQ(j["max_measurements"], 5);
      EXPECT_EQ(lines, 5 * headers);
      ++headers;
      continue;
    }
    std::vector<std::string> keys;
    for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
    std::sort(keys.begin(), keys.end());
    EXPECT_EQ(keys, (std::vector<std::string>{"action", "agent", "cells", "cost_s", "mean", "recovered", "t",
                                              "time_s", "trial", "type", "var", "y"}));
    EXPECT_EQ(j["type"], "measurement");
    EXPECT_EQ(j["cells"].size(), j["y"].size());
    EXPECT_EQ(j["mean"].size(), 16u);
    EXPECT_EQ(j["t"], lines % 5);
    ++lines;
  }
  EXPECT_EQ(lines, 15);
  EXPECT_EQ(headers, 3);
  fs::remove_all(dir);
}

// eval.out_dir reaches the plot script as one argument: a config value is never read by a shell, and
// an apostrophe in the folder's name still gets its plots.
TEST(Cli, OutDirIsNeverInterpretedByAShell) {
  const fs::path dir = temp_dir("cli_eval_shell");
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "keep";
  const fs::path out = dir / ("bob's runs q'$(rm -f " + victim.string() + ")'");
  const std::string args = "evaluate -q --set grid.rows=4 --set grid.cols=4 --set eval.trials=2 "
                           "--set eval.max_measurements=4 --set eval.policies=[eig] --set eval.plots=true --set " +
                           quoted_command_line({"eval.out_dir=" + out.string()});
  ASSERT_EQ(run_cli(args, dir / "log"), 0) << read_file((dir / "log").string());
  EXPECT_TRUE(fs::exists(victim));
  EXPECT_TRUE(fs::exists(out / "results.json"));
  if (run_process({"/usr/bin/python3", "-c", "import matplotlib"}).ok()) {
    EXPECT_TRUE(fs::exists(out / "recovery.png")) << read_file((dir / "log").string());
  }
  fs::remove_all(dir);
}

// Flags that used to be read loosely are refused with exit 2: an empty or signed --shard, a
// --stop-after that is not a positive step; and lost output is a failure, not a success.
TEST(Cli, LooseFlagsAreRefusedAndLostOutputFails) {
  const fs::path dir = temp_dir("cli_flags");
  const std::string eval = "evaluate -q --set grid.rows=4 --set grid.cols=4 --set eval.trials=2 --set eval.max_measurements=3 "
                           "--set eval.policies=[eig] --set eval.plots=false --set eval.out_dir=" + (dir / "out").string();
  EXPECT_EQ(run_cli(eval + " --shard ''", dir / "log1"), 2) << read_file((dir / "log1").string());
  EXPECT_NE(read_file((dir / "log1").string()).find("empty value"), std::string::npos) << read_file((dir / "log1").string());
  EXPECT_EQ(run_cli(eval + " --shard +1/2", dir / "log2"), 2) << read_file((dir / "log2").string());
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(run_cli("train --stop-after -5", dir / "log3"), 2) << read_file((dir / "log3").string());
  EXPECT_EQ(run_cli("train --stop-after 0", dir / "log4"), 2) << read_file((dir / "log4").string());
#ifdef CDAS_BIN
  if (fs::exists("/dev/full")) {
    const std::string full = std::string(CDAS_BIN) + " config > /dev/full 2> '" + (dir / "log5").string() + "'";
    const int rc = std::system(full.c_str());
    EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 1) << read_file((dir / "log5").string());
    EXPECT_NE(read_file((dir / "log5").string()).find("cannot write the output"), std::string::npos);
  }
#endif
  fs::remove_all(dir);
}

TEST(Cli, ThreeShardsMergeIntoTheOneGoResults) {
  const fs::path dir = temp_dir("cli_shards");
  const std::string common = "evaluate -q --set grid.rows=5 --set grid.cols=5 --set eval.trials=8 "
                             "--set eval.max_measurements=10 --set eval.policies=[eig,random] --set eval.plots=false "
                             "--set targets.k=2 --set eval.out_dir=";
  ASSERT_EQ(run_cli(common + (dir / "one").string(), dir / "log"), 0) << read_file((dir / "log").string());
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(run_cli(common + (dir / "sh").string() + " --set threads=" + std::to_string(i + 1) + " --shard " +
                          std::to_string(i) + "/3",
                      dir / "log"),
              0)
        << read_file((dir / "log").string());
    shards += " " + (dir / ("sh/shard" + std::to_string(i) + "of3")).string();
  }
  ASSERT_EQ(run_cli("merge-eval -q" + shards + " -o " + (dir / "merged").string(), dir / "log"), 0)
      << read_file((dir / "log").string());
  auto strip = [](nlohmann::json j) {
    j.erase("config");
    j.erase("shard");
    for (auto& [name, p] : j["policies"].items()) {
      p.erase("decision_time_s");  // wall time
      for (auto& t : p["trials"]) t.erase("decision_s");
    }
    return j;
  };
  const auto one = nlohmann::json::parse(read_file((dir / "one/results.json").string()));
  const auto merged = nlohmann::json::parse(read_file((dir / "merged/results.json").string()));
  EXPECT_EQ(strip(one), strip(merged));
  EXPECT_EQ(merged["policies"]["random"]["paired"]["reference"], "eig");
  EXPECT_TRUE(merged["policies"]["random"]["paired"].contains("budgeted_cost_s"));
  EXPECT_GT(merged["policies"]["random"]["budgeted_cost_s"]["budget_s"].get<double>(), 0.0);
  // A missing shard and a shard from another config are refused.
  EXPECT_EQ(run_cli("merge-eval -q " + (dir / "sh/shard0of3").string() + " " + (dir / "sh/shard2of3").string() +
                        " -o " + (dir / "bad").string(),
                    dir / "log"),
            2);  // bad input
  EXPECT_NE(read_file((dir / "log").string()).find("in no shard"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, ConfigKeyPrintsOneResolvedValue) {
  const fs::path dir = temp_dir("cli_config_key");
  ASSERT_EQ(run_cli("config --set data.out=some/where.h5 --set grid.rows=5 --key data.out", dir / "out"), 0);
  EXPECT_EQ(read_file((dir / "out").string()), "some/where.h5\n");
  ASSERT_EQ(run_cli("config --set grid.rows=5 --key grid.rows", dir / "out"), 0);
  EXPECT_EQ(read_file((dir / "out").string()), "5\n");
  EXPECT_EQ(run_cli("config --key grid.depth", dir / "out"), 2);
  EXPECT_NE(read_file((dir / "out").string()).find("no key 'grid.depth' in the config; the keys of 'grid' are rows, cols"),
            std::string::npos) << read_file((dir / "out").string());
  // A section prints its keys, one per line.
  ASSERT_EQ(run_cli("config --set planner.cdas.steps=8 --key planner.cdas", dir / "out"), 0);
  EXPECT_EQ(read_file((dir / "out").string()),
            "planner.cdas.steps = 8\nplanner.cdas.sampler = \nplanner.cdas.eta = -1.0\nplanner.cdas.alpha = -1.0\n"
            "planner.cdas.return_weight = -1.0\n"
            "planner.cdas.gain_weight = -1.0\nplanner.cdas.gain_discount = -1.0\nplanner.cdas.rollout_weight = -1.0\n");
  fs::remove_all(dir);
}

#ifdef CDAS_SOURCE_DIR
// `cdas evaluate` on configs/eval/8x8_sigma0.2.yaml with its shipped models found from the source tree.
static std::string evaluate_8x8_sigma02(const std::string& src) {
  const std::string ckpt = src + "/checkpoints/8x8_sigma0.2_";
  return "evaluate -q --config " + src + "/configs/eval/8x8_sigma0.2.yaml --set planner.trajectory=" + ckpt +
         "trajectory --set planner.return=" + ckpt + "return --set planner.distance=" + ckpt + "distance ";
}

TEST(Cli, EachPlannerTakesItsOwnStepsWhereTheConfigGivesThem) {
  const fs::path dir = temp_dir("cli_planner_overrides");
  const std::string src = CDAS_SOURCE_DIR;
  // The shared planner.steps (65) is more than the model's 64 training steps: D-AS takes its own
  // 4 and runs, CD-AS takes the shared value (its own reset to 0, whatever the shipped config
  // gives it), and the error names the key it came from.
  const std::string common = evaluate_8x8_sigma02(src) + "--set eval.trials=1 "
                             "--set eval.max_measurements=1 --set eval.plots=false --set planner.samples=8 "
                             "--set planner.steps=65 --set planner.das.steps=4 --set planner.cdas.steps=0";
  EXPECT_EQ(run_cli(common + " --set eval.policies=[das] --set eval.out_dir=" + (dir / "das").string(), dir / "log"), 0)
      << read_file((dir / "log").string());
  EXPECT_EQ(run_cli(common + " --set eval.policies=[cdas] --set eval.out_dir=" + (dir / "cdas").string(), dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("key 'planner.steps': 65 sampling steps, but the trajectory model was "
                                                   "trained with 64"), std::string::npos) << read_file((dir / "log").string());
  EXPECT_EQ(run_cli(common + " --set planner.cdas.steps=100 --set eval.policies=[cdas] --set eval.out_dir=" +
                        (dir / "cdas").string(), dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("key 'planner.cdas.steps': 100 sampling steps"), std::string::npos)
      << read_file((dir / "log").string());
  // -1 keeps planner.alpha; any other negative value is refused.
  EXPECT_EQ(run_cli("config --set planner.das.alpha=-2", dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("-1 (planner.alpha) or a number in [0, 1e9]"), std::string::npos)
      << read_file((dir / "log").string());
  EXPECT_EQ(run_cli("config --set planner.das.gain_discount=2", dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("-1 (planner.gain_discount) or a number in [0, 1]"), std::string::npos)
      << read_file((dir / "log").string());
  // A planner's own sampler and eta, or the shared keys' where it gives none.
  PlannerConfig p;
  p.sampler = "ancestral";
  p.eta = 0.0;
  p.das.sampler = "ddim";
  p.das.eta = 0.5;
  EXPECT_EQ(p.sampler_for(false), "ddim");
  EXPECT_EQ(p.sampler_for(true), "ancestral");
  EXPECT_EQ(p.eta_for(false), 0.5);
  EXPECT_EQ(p.eta_for(true), 0.0);
  EXPECT_EQ(run_cli("config --set planner.das.sampler=dpm", dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("empty (planner.sampler), ancestral or ddim"), std::string::npos)
      << read_file((dir / "log").string());
  EXPECT_EQ(run_cli("config --set planner.cdas.eta=1.5", dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("-1 (planner.eta) or a number in [0, 1]"), std::string::npos)
      << read_file((dir / "log").string());
  fs::remove_all(dir);
}

TEST(Cli, PlannerDasSamplerSamplesAsTheSharedKeyWouldForDasAlone) {
  const fs::path dir = temp_dir("cli_planner_sampler");
  const std::string src = CDAS_SOURCE_DIR;
  const std::string common = evaluate_8x8_sigma02(src) + "--set eval.trials=1 "
                             "--set eval.max_measurements=4 --set eval.stop_at_recovery=false --set eval.plots=false "
                             "--set planner.samples=8 --set planner.steps=4 --set eval.policies=[das,cdas] --set threads=1 "
                             "--set planner.das.steps=0 --set planner.cdas.steps=0";
  const auto run = [&](const std::string& keys, const std::string& name) {
    EXPECT_EQ(run_cli(common + keys + " --set eval.out_dir=" + (dir / name).string(), dir / "log"), 0)
        << read_file((dir / "log").string());
    return nlohmann::json::parse(read_file((dir / name / "results.json").string()))["policies"];
  };
  // A trial's path (first recovery, cost) with its decision times left out: those are wall times.
  const auto path = [](const nlohmann::json& policy) {
    auto t = policy["trials"][0];
    t.erase("decision_s");
    return t.dump();
  };
  const auto ancestral = run("", "ancestral");
  const auto shared = run(" --set planner.sampler=ddim", "shared");
  const auto own = run(" --set planner.das.sampler=ddim", "own");
  EXPECT_EQ(path(own["das"]), path(shared["das"]));    // D-AS samples with its own DDIM
  EXPECT_EQ(path(own["cdas"]), path(ancestral["cdas"]));  // and CD-AS keeps the shared ancestral sampler
  EXPECT_NE(path(shared["das"]), path(ancestral["das"]));  // the samplers lead to different searches here
  fs::remove_all(dir);
}
#endif

TEST(Cli, CompareGivesPairedDifferencesAcrossRunsOfTheSameTrials) {
  const fs::path dir = temp_dir("cli_compare");
  const std::string common = "evaluate -q --set grid.rows=4 --set grid.cols=4 --set eval.trials=6 "
                             "--set eval.max_measurements=8 --set eval.plots=false --set targets.k=2 ";
  for (const auto& [name, extra] : {std::pair{"a", "--set eval.policies=[eig,random]"},
                                    std::pair{"b", "--set eval.policies=[eig,ts]"},
                                    std::pair{"other_seed", "--set eval.policies=[eig,ts] --set seed=3"}})
    ASSERT_EQ(run_cli(common + extra + " --set eval.out_dir=" + (dir / name).string(), dir / "log"), 0)
        << read_file((dir / "log").string());
  const auto runs = compare_runs({parse_run_policy((dir / "a").string() + ":random"),
                                  parse_run_policy((dir / "b/results.json").string() + ":ts")});
  ASSERT_EQ(runs.size(), 2u);
  const auto a = nlohmann::json::parse(read_file((dir / "a/results.json").string()));
  const auto b = nlohmann::json::parse(read_file((dir / "b/results.json").string()));
  // A paired mean difference is the difference of the means; its SE is that of the per-trial differences.
  const double ma = a["policies"]["random"]["censored_measurements"]["mean"].get<double>();
  const double mb = b["policies"]["ts"]["censored_measurements"]["mean"].get<double>();
  EXPECT_NEAR(runs[1].delta_measurements.mean, mb - ma, 1e-9);
  std::vector<double> d;
  for (size_t i = 0; i < runs[0].summary.trials.size(); ++i)
    d.push_back(censored_measurements(runs[1].summary.trials[i]) - censored_measurements(runs[0].summary.trials[i]));
  EXPECT_NEAR(runs[1].delta_measurements.se, mean_and_se(d).se, 1e-12);
  EXPECT_EQ(runs[1].delta_measurements.count, 6);
  const std::string table = comparison_table(runs);
  EXPECT_NE(table.find("(base) | random | 6 |"), std::string::npos) << table;
  const auto json = nlohmann::json::parse(comparison_json(runs));
  ASSERT_EQ(json.at("runs").size(), 2u);
  EXPECT_TRUE(json["runs"][0]["base"].get<bool>());
  EXPECT_TRUE(json["runs"][0]["delta_measurements"].is_null());
  EXPECT_EQ(json["runs"][1]["policy"], "ts");
  EXPECT_NEAR(json["runs"][1]["delta_measurements"]["mean"].get<double>(), runs[1].delta_measurements.mean, 1e-12);
  EXPECT_NEAR(json["runs"][1]["delta_cost_s"]["se"].get<double>(), runs[1].delta_cost_s.se, 1e-12);
  EXPECT_NEAR(json["runs"][1]["censored_measurements"]["mean"].get<double>(), mb, 1e-9);
  // The budgeted cost (a failure charged the cost horizon) compares the same way.
  const auto& ba = a["policies"]["random"]["budgeted_cost_s"];
  const auto& bb = b["policies"]["ts"]["budgeted_cost_s"];
  ASSERT_GT(ba["budget_s"].get<double>(), 0);
  EXPECT_EQ(json["runs"][0]["budgeted_cost_s"]["budget_s"], ba["budget_s"]);
  EXPECT_TRUE(json["runs"][0]["delta_budgeted_cost_s"].is_null());
  EXPECT_NEAR(json["runs"][1]["delta_budgeted_cost_s"]["mean"].get<double>(),
              bb["mean"].get<double>() - ba["mean"].get<double>(), 1e-9);
  EXPECT_NE(table.find("cost, a failure charged"), std::string::npos) << table;
  ASSERT_EQ(run_cli("compare -f json " + (dir / "a").string() + ":random " + (dir / "b").string() + ":ts", dir / "log"), 0);
  EXPECT_EQ(nlohmann::json::parse(read_file((dir / "log").string())), json);

  ASSERT_EQ(run_cli("compare " + (dir / "a").string() + ":random " + (dir / "other_seed").string() + ":ts", dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("key 'seed' differs"), std::string::npos) << read_file((dir / "log").string());
  ASSERT_EQ(run_cli("compare " + (dir / "a").string() + ":random " + (dir / "b").string() + ":das", dir / "log"), 2);
  EXPECT_NE(read_file((dir / "log").string()).find("no policy 'das' (it ran eig, ts)"), std::string::npos)
      << read_file((dir / "log").string());
  fs::remove_all(dir);
}
#endif

namespace {
TrialRecord trial_record(int trial, std::vector<std::uint8_t> curve, double cost_at_end, double cost_at_first) {
  TrialRecord r;
  r.trial = trial;
  r.recovered = std::move(curve);
  for (size_t T = 0; T < r.recovered.size(); ++T)
    if (r.recovered[T]) {
      r.first_recovery = static_cast<int>(T);
      r.cost_to_recovery_s = cost_at_first;
      break;
    }
  r.cost_at_end_s = cost_at_end;
  return r;
}
}  // namespace

TEST(Protocol, CensoredMetricsCountEveryTrial) {
  // max_measurements = 4: recovered at T = 2 and kept; recovered at 3 then lost at 4; never.
  const TrialRecord a = trial_record(0, {0, 0, 1, 1, 1}, 9.0, 5.0);
  const TrialRecord b = trial_record(1, {0, 0, 0, 1, 0}, 8.0, 6.0);
  const TrialRecord c = trial_record(2, {0, 0, 0, 0, 0}, 7.0, 0.0);
  EXPECT_EQ(censored_measurements(a), 2.0);
  EXPECT_EQ(censored_measurements(b), 3.0);
  EXPECT_EQ(censored_measurements(c), 5.0);  // max_measurements + 1
  EXPECT_EQ(censored_cost_s(a), 5.0);
  EXPECT_EQ(censored_cost_s(c), 7.0);        // the cost spent by the last measurement
  EXPECT_DOUBLE_EQ(recovery_auc(a), 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(recovery_auc(b), 1.0 / 4.0);
  EXPECT_EQ(recovery_auc(c), 0.0);
  const PolicySummary s = summarize_policy("p", {a, b, c});
  EXPECT_EQ(s.recovered_trials, 2);
  EXPECT_DOUBLE_EQ(s.measurements_to_recovery.mean, 2.5);  // recovered trials only: the old column
  EXPECT_DOUBLE_EQ(s.censored_measurements.mean, 10.0 / 3.0);
  EXPECT_EQ(s.censored_measurements.count, 3);
  EXPECT_DOUBLE_EQ(s.censored_cost.mean, 6.0);
  EXPECT_DOUBLE_EQ(s.recovery_mean[3], 2.0 / 3.0);
}

// A trial that never recovers is charged the budget, not what it spent; so is one that recovers only
// above it. The mean is the area above the recovery-within-budget curve on [0, B].
TEST(Protocol, BudgetedCostChargesAFailureTheBudget) {
  const TrialRecord a = trial_record(0, {0, 0, 1, 1, 1}, 9.0, 5.0);  // recovered at a cost of 5 s
  const TrialRecord b = trial_record(1, {0, 0, 0, 1, 0}, 8.0, 6.0);  // at 6 s
  const TrialRecord c = trial_record(2, {0, 0, 0, 0, 0}, 7.0, 0.0);  // never, after spending 7 s
  EXPECT_EQ(budgeted_cost_s(a, 20.0), 5.0);
  EXPECT_EQ(budgeted_cost_s(c, 20.0), 20.0);
  EXPECT_EQ(budgeted_cost_s(b, 5.5), 5.5);
  const double B = 20.0;
  const PolicySummary s = summarize_policy("p", {a, b, c}, B);
  EXPECT_DOUBLE_EQ(s.budgeted_cost.mean, (5.0 + 6.0 + 20.0) / 3.0);
  EXPECT_DOUBLE_EQ(s.censored_cost.mean, (5.0 + 6.0 + 7.0) / 3.0);  // the failure looks cheap here
  double area = 0;
  const int K = 200000;
  for (int k = 0; k < K; ++k) {
    const double x = (k + 0.5) * B / K;
    int within = 0;
    for (const auto& r : s.trials) within += r.first_recovery >= 0 && r.cost_to_recovery_s <= x;
    area += (1.0 - within / 3.0) * B / K;
  }
  EXPECT_NEAR(area, s.budgeted_cost.mean, 1e-3);
  EXPECT_EQ(summarize_policy("p", {a, b, c}).cost_budget_s, 0.0);  // no budget, no budgeted cost

  // Paired: x - ref = (min(5, 20) - 20, 20 - 6) for a policy that recovers where the other fails.
  std::vector<PolicySummary> two;
  two.push_back(summarize_policy("ref", {trial_record(0, {0, 0, 0, 0, 0}, 3.0, 0.0), b}, B));
  two.push_back(summarize_policy("x", {trial_record(0, {0, 0, 1, 1, 1}, 9.0, 5.0), trial_record(1, {0, 0, 0, 0, 0}, 2.0, 0.0)}, B));
  pair_against(two, "ref");
  EXPECT_DOUBLE_EQ(two[1].paired.budgeted_cost_s.mean, ((5.0 - 20.0) + (20.0 - 6.0)) / 2.0);
  EXPECT_DOUBLE_EQ(two[1].paired.cost_s.mean, ((5.0 - 3.0) + (2.0 - 6.0)) / 2.0);
}

// The default budget: max_measurements looks that each cross the grid's diameter, sensing included.
TEST(Protocol, TheCostHorizonIsTheMostATeamCanSpend) {
  EvalLayerConfig c;
  c.grid.rows = 8;
  c.grid.cols = 8;
  c.eval.max_measurements = 40;
  c.cost.sensing_s = 0;
  EXPECT_DOUBLE_EQ(c.cost_horizon_s(), 40 * 14.0);
  c.cost.sensing_s = 50;
  c.cost.speed_mps = 2;
  EXPECT_DOUBLE_EQ(c.cost_horizon_s(), 40 * (7.0 + 50.0));
  c.eval.cost_budget_s = 100;
  EXPECT_DOUBLE_EQ(c.cost_horizon_s(), 100.0);
}

TEST(Protocol, PairedDifferencesAreOverTheSameTrials) {
  std::vector<PolicySummary> s;
  s.push_back(summarize_policy("eig", {trial_record(0, {0, 1, 1}, 2, 1), trial_record(1, {0, 0, 0}, 4, 0)}));
  s.push_back(summarize_policy("x", {trial_record(0, {0, 0, 1}, 2, 2), trial_record(1, {0, 1, 1}, 4, 1)}));
  pair_against(s, "eig");
  EXPECT_TRUE(s[0].paired.reference.empty());
  EXPECT_EQ(s[1].paired.reference, "eig");
  // Differences x - eig: measurements (2 - 1, 1 - 3) = (1, -2); cost (2 - 1, 1 - 4) = (1, -3).
  EXPECT_DOUBLE_EQ(s[1].paired.measurements.mean, -0.5);
  EXPECT_NEAR(s[1].paired.measurements.se, std::sqrt(4.5) / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(s[1].paired.cost_s.mean, -1.0);
  EXPECT_DOUBLE_EQ(s[1].paired.auc.mean, 0.25);  // (0.5 - 1) and (1 - 0)
  std::vector<PolicySummary> other = s;
  other[1].trials[1].trial = 7;
  EXPECT_THROW(pair_against(other, "eig"), std::logic_error);
  pair_against(s, "");  // no reference: unchanged
  EXPECT_EQ(s[1].paired.reference, "eig");
}

TEST(Protocol, ShardsCoverTheTrialsOnceInOrder) {
  int next = 0;
  for (int i = 0; i < 3; ++i) {
    const ShardInfo s = shard_trials(10, i, 3);
    EXPECT_EQ(s.first_trial, next);
    next += s.trials;
  }
  EXPECT_EQ(next, 10);
  EXPECT_THROW(shard_trials(10, 3, 3), ConfigError);
  EXPECT_THROW(shard_trials(2, 0, 3), ConfigError);
}

TEST(Protocol, ShardedEvaluationHasTheSameTrials) {
  PolicyRegistry r;
  register_search_policies(r);
  const Config c = parse_config("grid: {rows: 6, cols: 6}\neval: {trials: 7, max_measurements: 12, policies: [eig, ts]}\n"
                                "team: {agents: 2}\ntargets: {k: 2}\nthreads: 2\n", "t");
  EvaluateOptions o;
  o.progress = false;
  const auto whole = evaluate_policies(c, r, o);
  std::vector<std::vector<TrialRecord>> parts(2);
  for (int i = 0; i < 3; ++i) {
    o.shard_index = i;
    o.shard_count = 3;
    const auto part = evaluate_policies(c, r, o);
    for (size_t p = 0; p < part.size(); ++p)
      parts[p].insert(parts[p].end(), part[p].trials.begin(), part[p].trials.end());
  }
  for (size_t p = 0; p < whole.size(); ++p) {
    ASSERT_EQ(parts[p].size(), whole[p].trials.size());
    for (size_t i = 0; i < parts[p].size(); ++i) {
      EXPECT_EQ(parts[p][i].trial, whole[p].trials[i].trial);
      EXPECT_EQ(parts[p][i].recovered, whole[p].trials[i].recovered);
      EXPECT_EQ(parts[p][i].cost_at_end_s, whole[p].trials[i].cost_at_end_s);
    }
  }
}

TEST(Evaluate, EigBernoulliIsTheObservationAwareForm) {
  PolicyRegistry r;
  register_search_policies(r);
  Config c = parse_config("grid: {rows: 6, cols: 6}\nsensing: {sigma: 0.35}\neval: {trials: 6, max_measurements: 15, "
                          "policies: [eig_bernoulli]}\n", "t");
  EvaluateOptions o;
  o.progress = false;
  const auto named = evaluate_policies(c, r, o);
  c.eval.policies = {"eig"};
  c.eig.form = "bernoulli";
  const auto keyed = evaluate_policies(c, r, o);
  EXPECT_EQ(named[0].first_recovery, keyed[0].first_recovery);
  EXPECT_EQ(named[0].recovery_mean, keyed[0].recovery_mean);
}

TEST(Evaluate, StoppingAtRecoveryKeepsTheCensoredMetrics) {
  PolicyRegistry r;
  register_search_policies(r);
  Config c = parse_config("grid: {rows: 6, cols: 6}\nsensing: {sigma: 0.2}\ntargets: {k: 2}\n"
                          "eval: {trials: 12, max_measurements: 25, policies: [eig, ts]}\n", "t");
  EvaluateOptions o;
  o.progress = false;
  const auto full = evaluate_policies(c, r, o);
  c.eval.stop_at_recovery = true;
  const auto stopped = evaluate_policies(c, r, o);
  for (size_t p = 0; p < full.size(); ++p) {
    EXPECT_EQ(full[p].first_recovery, stopped[p].first_recovery);
    EXPECT_EQ(full[p].censored_measurements.mean, stopped[p].censored_measurements.mean);
    EXPECT_EQ(full[p].censored_cost.mean, stopped[p].censored_cost.mean);
    for (size_t i = 0; i < full[p].trials.size(); ++i) {
      const auto& t = stopped[p].trials[i];
      if (t.first_recovery < 0) continue;
      EXPECT_LE(t.decision_s.size(), static_cast<size_t>(t.first_recovery));
      for (size_t T = static_cast<size_t>(t.first_recovery); T < t.recovered.size(); ++T) EXPECT_EQ(t.recovered[T], 1);
    }
  }
}
