// Every shipped config resolves to what it resolved to when its fingerprint was recorded.
//
// A config's resolved form (every key, after its base chain: what `cdas config` prints) fixes what a
// run of it does, so a change of layout (bases, comments, key order) that keeps every fingerprint
// leaves every result as it was. A config changed on purpose is recorded again with
//   CDAS_RECORD_CONFIGS=1 build/bin/test_core --gtest_filter='ShippedConfigs.*'
// and the change shows in the diff of tests/configs/resolved.fnv1a (a "<config> = <hash>" line each). ShippedConfigs.TwoTrialsAsRecorded
// runs each eval config's search policies on two trials and checks every trial's record against
// tests/configs/two_trials.txt (recorded the same way).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "config/config.h"
#include "core/hash.h"
#include "eval/evaluate.h"
#include "policies/builtin.h"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> shipped_configs(const fs::path& root) {
  std::vector<std::string> out;
  auto add = [&](const fs::path& dir) {
    if (!fs::is_directory(dir)) return;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml") out.push_back(fs::relative(e.path(), root).string());
  };
  for (const char* d : {"configs/data", "configs/train", "configs/eval"}) add(root / d);
  if (fs::is_directory(root / "experiments"))
    for (const auto& e : fs::directory_iterator(root / "experiments")) add(e.path() / "configs");
  std::sort(out.begin(), out.end());
  return out;
}

// Compares `now` with the record at `path` (a "<key> = <value>" line each), or writes the record
// when CDAS_RECORD_CONFIGS=1 (and skips).
void check_against_record(const fs::path& path, const std::map<std::string, std::string>& now) {
  const char* write = std::getenv("CDAS_RECORD_CONFIGS");
  if (write && std::string(write) == "1") {
    std::ofstream out(path);
    for (const auto& [k, v] : now) out << k << " = " << v << "\n";
    GTEST_SKIP() << "recorded " << now.size() << " entries in " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << path << " is missing; record it with CDAS_RECORD_CONFIGS=1";
  std::map<std::string, std::string> was;
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) was[line.substr(0, eq)] = line.substr(eq + 3);
  }
  for (const auto& [k, v] : now) {
    const auto it = was.find(k);
    if (it == was.end()) ADD_FAILURE() << k << ": not recorded (new? record it with CDAS_RECORD_CONFIGS=1)";
    else EXPECT_EQ(it->second, v) << k << ": differs from the record";
  }
  for (const auto& [k, v] : was) EXPECT_TRUE(now.count(k)) << k << ": recorded but gone";
}

}  // namespace

TEST(ShippedConfigs, ResolveAsRecorded) {
  const fs::path root = CDAS_SOURCE_DIR;
  std::map<std::string, std::string> now;
  for (const auto& f : shipped_configs(root)) {
    try {
      now[f] = cdas::fnv1a64_hex(cdas::load_config((root / f).string()).to_yaml());
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
  ASSERT_GT(now.size(), 50u);
  check_against_record(root / "tests/configs/resolved.fnv1a", now);
}

// Each shipped eval config, on its first two trials, with the search policies (EIG in both forms, TS,
// random): every trial's first recovery and cost as recorded.
TEST(ShippedConfigs, TwoTrialsAsRecorded) {
  const fs::path root = CDAS_SOURCE_DIR;
  cdas::PolicyRegistry registry;
  cdas::register_search_policies(registry);
  std::map<std::string, std::string> now;  // "config policy trial" -> "first_recovery cost"
  for (const auto& f : shipped_configs(root)) {
    if (f.rfind("configs/eval/", 0) != 0) continue;
    cdas::Config c = cdas::load_config((root / f).string());
    c.eval.trials = 2;
    c.eval.policies = {"eig", "eig_bernoulli", "ts", "random"};
    c.threads = 1;
    cdas::EvaluateOptions o;
    o.progress = false;
    for (const auto& p : cdas::evaluate_policies(c, registry, o))
      for (size_t t = 0; t < p.trials.size(); ++t) {
        char cost[32];
        std::snprintf(cost, sizeof cost, "%.9g", p.trials[t].cost_to_recovery_s);
        now[f + " " + p.policy + " " + std::to_string(t)] = std::to_string(p.trials[t].first_recovery) + " " + cost;
      }
  }
  ASSERT_GT(now.size(), 100u);
  check_against_record(root / "tests/configs/two_trials.txt", now);
}
