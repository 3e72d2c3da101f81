// The benchmark report (statistics, markdown / CSV / JSON) and the `cdas bench` command line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "bench/report.h"
#include "cli.h"
#include "core/files.h"

using namespace cdas;
namespace fs = std::filesystem;

TEST(BenchReport, TimeCallsRunsWarmupAndRepetitions) {
  int calls = 0;
  const auto t = time_calls([&] { ++calls; }, 2, 3, 0.0);
  EXPECT_EQ(t.size(), 3u);
  EXPECT_EQ(calls, 2 + 3);  // warm-up, then one call per repetition
  calls = 0;
  const auto fast = time_calls([&] { ++calls; }, 0, 2, 1e-3);
  EXPECT_EQ(fast.size(), 2u);
  EXPECT_GT(calls, 3);  // one calibration call, then repetitions of several calls each
}

TEST(BenchReport, RendersMarkdownCsvAndJson) {
  BenchReport r;
  r.machine["cpu"] = "Test CPU";
  nlohmann::ordered_json row;
  row["test"] = "decision";
  row["policy"] = "eig, fast";
  row["ms_mean"] = 12.5;
  row["ms_std"] = 0.25;
  row["note"] = nullptr;
  r.rows.push_back(row);
  const std::string md = render_report(r, "md");
  EXPECT_NE(md.find("- cpu: Test CPU"), std::string::npos);
  EXPECT_NE(md.find("| test | policy | ms | note |"), std::string::npos) << md;
  EXPECT_NE(md.find("| decision | eig, fast | 12.50 ± 0.25 |  |"), std::string::npos) << md;
  const std::string csv = render_report(r, "csv");
  EXPECT_NE(csv.find("# cpu: Test CPU\ntest,policy,ms_mean,ms_std,note\ndecision,\"eig, fast\",12.50,0.25,\n"),
            std::string::npos)
      << csv;
  const auto j = nlohmann::json::parse(render_report(r, "json"));
  EXPECT_EQ(j.at("machine").at("cpu"), "Test CPU");
  EXPECT_DOUBLE_EQ(j.at("rows").at(0).at("ms_mean").get<double>(), 12.5);
  EXPECT_THROW(render_report(r, "xml"), std::invalid_argument);
}

TEST(BenchReport, ProfileRowsAreATableOfTheirOwn) {
  BenchReport r;
  nlohmann::ordered_json row, op;
  row["test"] = "decision";
  row["ms_mean"] = 2.0;
  r.rows.push_back(row);
  op["test"] = "profile";
  op["operator"] = "aten::mm";
  op["ms"] = 1.5;
  r.profile.push_back(op);
  const std::string md = render_report(r, "md");
  EXPECT_NE(md.find("| test | ms |\n|---|---|\n| decision | 2.00 |\n\n| test | operator | ms |\n|---|---|---|\n"
                    "| profile | aten::mm | 1.50 |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(render_report(r, "csv").find("test,ms_mean\ndecision,2.00\n\ntest,operator,ms\nprofile,aten::mm,1.50\n"),
            std::string::npos);
  const auto j = nlohmann::json::parse(render_report(r, "json"));
  EXPECT_EQ(j.at("profile").at(0).at("operator"), "aten::mm");
  r.profile.clear();
  EXPECT_FALSE(nlohmann::json::parse(render_report(r, "json")).contains("profile"));
}

#ifdef CDAS_BIN
namespace {
int run_bench(const std::string& args, const fs::path& out) { return test_util::run_cli("bench " + args, out); }
}  // namespace

TEST(BenchCli, BadArgumentsExitWithTwoAndSayWhich) {
  const fs::path log = fs::temp_directory_path() / ("cdas_bench_cli_" + std::to_string(::getpid()));
  EXPECT_EQ(run_bench("--grid 8by8", log), 2);
  EXPECT_NE(read_file(log.string()).find("--grid: expected ROWSxCOLS such as 8x8, got '8by8'"), std::string::npos);
  EXPECT_EQ(run_bench("--samples 10,x", log), 2);
  EXPECT_NE(read_file(log.string()).find("--samples: expected comma-separated integers in [1, 1000000], got 'x'"),
            std::string::npos);
  // Bounds: no unbounded allocation, no unbounded thread count, no empty table.
  EXPECT_EQ(run_bench("--grid 100000x100000", log), 2);
  EXPECT_NE(read_file(log.string()).find("is too large"), std::string::npos);
  EXPECT_EQ(run_bench("--threads 100000", log), 2);
  EXPECT_NE(read_file(log.string()).find("--threads: expected comma-separated integers in [1, 256]"), std::string::npos);
  EXPECT_EQ(run_bench("--grid ,", log), 2);
  EXPECT_NE(read_file(log.string()).find("no grid given"), std::string::npos);
  EXPECT_NE(run_bench("--reps 0", log), 0);
  EXPECT_NE(read_file(log.string()).find("Value 0 not in range 1 to 100000"), std::string::npos) << read_file(log.string());
  EXPECT_EQ(run_bench("--policies eig,nope --tests decision", log), 2);
  EXPECT_NE(read_file(log.string()).find("no policy 'nope'"), std::string::npos);
  EXPECT_EQ(run_bench("-o xml", log), 2);
  fs::remove(log);
}

TEST(BenchCli, FromConfigTimesTheConfigsModelsAndSettingOnItsGrid) {
  const fs::path out = fs::temp_directory_path() / ("cdas_bench_from_config_" + std::to_string(::getpid()) + ".json");
  // The config's paths are relative to the repository root, as `cdas evaluate` reads them.
  const std::string config = "configs/eval/8x8_sigma0.0625_travel_position.yaml";
  const auto bench = [&](const std::string& args) {
    return test_util::run_cli("bench -c " + config + " " + args, out, CDAS_SOURCE_DIR);
  };
  ASSERT_EQ(bench("-q --from-config --tests decision --policies cdas --threads 1 --reps 1 --no-warmup --steps 2 -o json"), 0)
      << read_file(out.string());
  const auto rows = nlohmann::json::parse(read_file(out.string())).at("rows");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.at(0).at("grid"), "8x8");  // the config's grid, not the default 1x16,8x8
  EXPECT_EQ(rows.at(0).at("weights"), "config");
  // N is the config's (200, not the paper's 100); --steps still sweeps.
  EXPECT_EQ(rows.at(0).at("setting").get<std::string>().rfind("N=200 steps=2 ", 0), 0u) << rows.at(0).at("setting");
  EXPECT_EQ(bench("--from-config --grid 1x16 --tests decision --policies eig"), 2);
  EXPECT_NE(read_file(out.string()).find("--from-config: the config is for a 8x8 grid, --grid names '1x16'"),
            std::string::npos)
      << read_file(out.string());
  fs::remove(out);
}

// --profile splits a planner decision and a training step by operator: convolutions by shape, cdas's
// fused kernels by name, the guidance and training backward as their own phase; the rows add up to
// the operator total. The header names the instruction sets, and ONEDNN_MAX_CPU_ISA caps oneDNN's.
TEST(BenchCli, ProfileSplitsADecisionAndATrainingStepByOperator) {
  const fs::path out = fs::temp_directory_path() / ("cdas_bench_profile_" + std::to_string(::getpid()) + ".json");
  ::setenv("ONEDNN_MAX_CPU_ISA", "AVX2", 1);
  const int rc = test_util::run_cli("bench -q --tests decision,train --policies das --grid 8x8 --samples 4 --steps 2 "
                                    "--threads 1 --reps 1 --no-warmup --train-batch 8 --profile --profile-min-share 0 -o json",
                                    out, CDAS_SOURCE_DIR);  // the shipped 8x8 models
  ::unsetenv("ONEDNN_MAX_CPU_ISA");
  ASSERT_EQ(rc, 0) << read_file(out.string());
  const auto j = nlohmann::json::parse(read_file(out.string()));
  const auto& m = j.at("machine");
  for (const char* k : {"cpu isa", "cdas kernels", "convolutions", "oneDNN isa", "ATen isa", "OpenBLAS core"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m.at("cdas kernels").get<std::string>().rfind("x86-64", 0), 0u) << m.at("cdas kernels");
  const std::string onednn = m.at("oneDNN isa");
  if (onednn != "unknown" && m.at("cpu isa").get<std::string>().find("AVX") != std::string::npos) {
    EXPECT_EQ(onednn, "avx2 (ONEDNN_MAX_CPU_ISA=AVX2)");
    // below AVX-512 the convolutions take cdas's direct path unless CDAS_DIRECT_CONV says otherwise
    if (!std::getenv("CDAS_DIRECT_CONV")) {
      EXPECT_EQ(m.at("convolutions"), "cdas direct (auto: oneDNN avx2)");
    }
  }
  const auto& rows = j.at("rows");
  ASSERT_EQ(rows.size(), 1u + 1u + 3u);  // the train step; the decision and its three parts
  EXPECT_EQ(rows.at(0).at("test"), "train");
  EXPECT_NEAR(rows.at(0).at("samples/s").get<double>(), 8.0 / (rows.at(0).at("ms_mean").get<double>() / 1e3), 1e-6);
  for (const std::string policy : {"train", "das"}) {
    double sum = 0, total = -1;
    bool conv = false, backward = false, fused = false;
    for (const auto& r : j.at("profile")) {
      if (r.at("policy") != policy) continue;
      const std::string op = r.at("operator");
      if (op == "all operators (CPU time, summed over threads)") total = r.at("ms");
      if (r.at("calls").is_null() || op == "the call (wall time)") continue;
      sum += r.at("ms").get<double>();
      conv |= op.rfind("aten::convolution [", 0) == 0 || op.rfind("cdas::direct_convolution [", 0) == 0;
      backward |= r.at("phase") == "backward";
      fused |= op == "cdas::group_norm_mish" && r.at("phase") == "forward (inference)";
    }
    EXPECT_NEAR(sum, total, 1e-6 * std::max(1.0, total)) << policy;
    EXPECT_TRUE(conv) << policy;
    EXPECT_TRUE(backward) << policy;        // the training step's backward, the guidance gradient's
    EXPECT_EQ(fused, policy == "das") << policy;  // the fused kernel runs in inference only
  }
  fs::remove(out);
}

TEST(BenchCli, JsonReportHasTheMachineAndOneRowPerSetting) {
  const fs::path out = fs::temp_directory_path() / ("cdas_bench_json_" + std::to_string(::getpid()) + ".json");
  ASSERT_EQ(run_bench("-q --tests gemm,decision --policies eig,random --grid 1x16,8x8 --threads 1 --reps 2 -o json", out), 0)
      << read_file(out.string());
  const auto j = nlohmann::json::parse(read_file(out.string()));
  EXPECT_TRUE(j.at("machine").contains("cpu"));
  EXPECT_TRUE(j.at("machine").contains("libtorch"));
  EXPECT_TRUE(j.at("machine").contains("blas"));
  // What made it: the commit, build and compiler, and the config the rows were built from.
  for (const char* k : {"commit", "build", "compiler", "config", "config_fnv1a"})
    EXPECT_TRUE(j.at("machine").contains(k)) << k;
  EXPECT_EQ(j.at("config").at("grid").at("rows"), 1);
  const auto& rows = j.at("rows");
  ASSERT_EQ(rows.size(), 1u + 2u * 2u);  // gemm at one thread count; 2 policies x 2 grids
  EXPECT_EQ(rows.at(0).at("test"), "gemm");
  EXPECT_GT(rows.at(0).at("GFLOP/s").get<double>(), 0.0);
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows.at(i).at("test"), "decision");
    EXPECT_EQ(rows.at(i).at("device"), "cpu");
    EXPECT_EQ(rows.at(i).at("threads"), 1);
    EXPECT_EQ(rows.at(i).at("reps"), 2);
    EXPECT_GT(rows.at(i).at("ms_mean").get<double>(), 0.0);
  }
  fs::remove(out);
}
#endif
