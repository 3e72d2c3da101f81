// Every shipped config resolves to what it resolved to when its fingerprint was recorded.
//
// A config's resolved form (every key, after its base chain: what `cdas config` prints) fixes what a
// run of it does, so a change of layout (bases, comments, key order) that keeps every fingerprint
// leaves every result as it was. A config changed on purpose is recorded again with
//   CDAS_RECORD_CONFIGS=1 build/bin/test_core --gtest_filter='ShippedConfigs.*'
// and the change shows in the diff of tests/configs/resolved.fnv1a.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "config/config.h"
#include "core/hash.h"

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

}  // namespace

TEST(ShippedConfigs, ResolveAsRecorded) {
  const fs::path root = CDAS_SOURCE_DIR;
  const fs::path record = root / "tests/configs/resolved.fnv1a";
  const fs::path cwd = fs::current_path();
  fs::current_path(root);  // a config's paths are read from the repository root
  std::map<std::string, std::string> now;
  for (const auto& f : shipped_configs(root)) {
    try {
      now[f] = cdas::fnv1a64_hex(cdas::load_config(f).to_yaml());
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
  fs::current_path(cwd);
  ASSERT_GT(now.size(), 50u);
  const char* write = std::getenv("CDAS_RECORD_CONFIGS");
  if (write && std::string(write) == "1") {
    std::ofstream out(record);
    for (const auto& [f, h] : now) out << h << "  " << f << "\n";
    GTEST_SKIP() << "recorded " << now.size() << " configs in " << record;
  }
  std::map<std::string, std::string> was;
  std::ifstream in(record);
  ASSERT_TRUE(in) << record << " is missing; record it with CDAS_RECORD_CONFIGS=1";
  for (std::string h, f; in >> h >> f;) was[f] = h;
  for (const auto& [f, h] : now) {
    const auto it = was.find(f);
    if (it == was.end()) ADD_FAILURE() << f << ": not recorded (a new config? record it with CDAS_RECORD_CONFIGS=1)";
    else EXPECT_EQ(it->second, h) << f << ": resolves differently than recorded";
  }
  for (const auto& [f, h] : was) EXPECT_TRUE(now.count(f)) << f << ": recorded but gone";
}
