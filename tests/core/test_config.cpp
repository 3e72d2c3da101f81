#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config/config.h"
#include "core/files.h"
#include "temp_dir.h"

using cdas::Config;
using cdas::ConfigError;
using cdas::parse_config;
using cdas::describe_config;

namespace {
std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parse_config(yaml, "test.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, DefaultsAndValues) {
  const Config c = parse_config("grid: {rows: 8, cols: 8}\nsensing: {sigma: 0.2}\neval: {policies: [eig]}\n", "t");
  EXPECT_EQ(c.grid.rows, 8);
  EXPECT_EQ(c.grid.cols, 8);
  EXPECT_DOUBLE_EQ(c.sensing.sigma, 0.2);
  EXPECT_EQ(c.sensing.fov_depth, 3);
  ASSERT_EQ(c.eval.policies.size(), 1u);
  EXPECT_EQ(c.eval.policies[0], "eig");
}

TEST(Config, EachPlannerCanRankItsPlansItsOwnWay) {
  // planner.das.* / planner.cdas.* ranking weights: -1 (the default) takes the shared key.
  const Config c = parse_config(
      "planner: {gain_weight: 0.5, gain_discount: 0.9, rollout_weight: 2, das: {return_weight: 0, gain_weight: 1}, "
      "cdas: {rollout_weight: 0}}",
      "t");
  EXPECT_EQ(c.planner.return_weight_for(false), 0.0);
  EXPECT_EQ(c.planner.return_weight_for(true), 1.0);
  EXPECT_EQ(c.planner.gain_weight_for(false), 1.0);
  EXPECT_EQ(c.planner.gain_weight_for(true), 0.5);
  EXPECT_EQ(c.planner.gain_discount_for(false), 0.9);
  EXPECT_EQ(c.planner.gain_discount_for(true), 0.9);
  EXPECT_EQ(c.planner.rollout_weight_for(false), 2.0);
  EXPECT_EQ(c.planner.rollout_weight_for(true), 0.0);
}

TEST(Config, UnknownKeyNamesKeyAndKnownKeys) {
  const std::string e = error_of("grid: {rows: 8, colz: 8}\n");
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'grid.colz'"), std::string::npos) << e;
  EXPECT_NE(e.find("rows, cols"), std::string::npos) << e;
  EXPECT_NE(error_of("sead: 3\n").find("unknown key 'sead'"), std::string::npos);
}

TEST(Config, WrongTypeNamesKeyAndExpectation) {
  const std::string e = error_of("grid: {rows: eight}\n");
  EXPECT_NE(e.find("key 'grid.rows'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected an integer"), std::string::npos) << e;
  EXPECT_NE(e.find("'eight'"), std::string::npos) << e;
  EXPECT_NE(error_of("grid: {rows: 1.5}\n").find("grid.rows"), std::string::npos);
  EXPECT_NE(error_of("eval: {policies: eig}\n").find("eval.policies"), std::string::npos);
  EXPECT_NE(error_of("grid: 8\n").find("expected a section"), std::string::npos);
  EXPECT_NE(error_of("eval: {plots: maybe}\n").find("true or false"), std::string::npos);
}

TEST(Config, OutOfRangeNamesKeyAndRange) {
  std::string e = error_of("sensing: {sigma: -0.1}\n");
  EXPECT_NE(e.find("key 'sensing.sigma'"), std::string::npos) << e;
  EXPECT_NE(e.find("a number in [1e-04, 10.0]"), std::string::npos) << e;
  // sigma^2 of 1e-160 underflows and turns every belief into NaN: refused at the key.
  e = error_of("sensing: {sigma: 1.0e-160}\n");
  EXPECT_NE(e.find("key 'sensing.sigma'"), std::string::npos) << e;
  e = error_of("team: {p_drop: 1.5}\n");
  EXPECT_NE(e.find("team.p_drop"), std::string::npos) << e;
  e = error_of("recovery: {rule: majority}\n");
  EXPECT_NE(e.find("one of probability, relative"), std::string::npos) << e;
  e = error_of("grid: {rows: 2, cols: 2}\ntargets: {k: 5}\n");
  EXPECT_NE(e.find("targets.k"), std::string::npos) << e;
}

TEST(Config, RepeatedKeysAndSecondDocumentsAreRefused) {
  std::string e = error_of("grid: {rows: 8, cols: 8}\ngrid: {rows: 4, cols: 4}\n");
  EXPECT_NE(e.find("key 'grid' is given twice"), std::string::npos) << e;
  e = error_of("grid:\n  rows: 8\n  rows: 4\n");
  EXPECT_NE(e.find("key 'grid.rows' is given twice"), std::string::npos) << e;
  e = error_of("seed: 1\n---\nseed: 2\n");
  EXPECT_NE(e.find("2 YAML documents"), std::string::npos) << e;
  e = error_of("# a comment\n---\nseed: 1\n--- # again\nseed: 2\n");
  EXPECT_NE(e.find("2 YAML documents"), std::string::npos) << e;
  EXPECT_EQ(parse_config("# header\n---\nseed: 3\n", "t").seed, 3);  // one document with its start marker
  // What follows an end-of-document marker would be dropped by the YAML reader: refused.
  e = error_of("seed: 1\n...\nseed: 2\n");
  EXPECT_NE(e.find("2 YAML documents (separated by --- or ...)"), std::string::npos) << e;
  EXPECT_EQ(parse_config("seed: 4\n...\n# a comment after the end\n", "t").seed, 4);
  // And so is a --set value that holds a second document.
  try {
    parse_config("", "t", {"seed=5\n---\n6"});
    FAIL() << "a --set value with two documents was accepted";
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("the value holds 2 YAML documents"), std::string::npos) << err.what();
  }
  EXPECT_EQ(parse_config("", "t", {"seed=7\n..."}).seed, 7);
}

// Found by fuzz_config: yaml-cpp's LoadAll never returned on these. yaml-cpp reads each as an
// empty (null) document, so they give the defaults, as an empty file does.
TEST(Config, InputsThatHungTheYamlReaderReadAsEmpty) {
  const std::string defaults = parse_config("", "t").to_yaml();
  for (const char* text : {",#", ",", ",\n#"}) EXPECT_EQ(parse_config(text, "t").to_yaml(), defaults) << text;
}

TEST(Config, AFolderIsNotAConfig) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  try {
    cdas::load_config(dir);
    FAIL() << "expected ConfigError";
  } catch (const cdas::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
  // Nor a device: --config /dev/zero would otherwise read until memory runs out.
  try {
    cdas::load_config("/dev/zero");
    FAIL() << "expected ConfigError";
  } catch (const cdas::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: not a regular file"), std::string::npos) << e.what();
  }
}

TEST(Config, ChecksAcrossKeysNameTheOverrides) {
  try {
    cdas::parse_config("grid: {rows: 2, cols: 2}\n", "small.yaml", {"targets.k=5"});
    FAIL() << "expected ConfigError";
  } catch (const cdas::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("small.yaml with --set targets.k=5: key 'targets.k'"), std::string::npos)
        << e.what();
  }
}

TEST(Config, MissingFileNamesPath) {
  try {
    cdas::load_config("/nonexistent/dir/cfg.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/cfg.yaml"), std::string::npos) << e.what();
  }
}

TEST(Config, ABaseIsReadFirstAndThisFilesKeysOverIt) {
  const auto dir = cdas::test_util::temp_dir("config_base");
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  };
  const std::string root = write("root.yaml", "grid: {rows: 8, cols: 8}\nsensing: {sigma: 0.5}\n");
  const std::string base = write("base.yaml", "base: " + root + "\nplanner: {samples: 100, steps: 8}\neval: {policies: [eig, cast], trials: 7}\n");
  const std::string child = write("child.yaml", "base: " + base + "\nplanner: {samples: 200}\neval: {policies: [cdas]}\n");
  const Config c = cdas::load_config(child);
  EXPECT_EQ(c.grid.rows, 8);                 // from the base's base
  EXPECT_DOUBLE_EQ(c.sensing.sigma, 0.5);
  EXPECT_EQ(c.planner.samples, 200);         // this file's value over the base's
  EXPECT_EQ(c.planner.steps, 8);             // a section merges key by key
  EXPECT_EQ(c.eval.policies, std::vector<std::string>{"cdas"});  // a list replaces
  EXPECT_EQ(c.eval.trials, 7);
  EXPECT_EQ(c.source, child);
  EXPECT_EQ(c.to_yaml().find("base"), std::string::npos);  // the resolved config stands alone
  EXPECT_EQ(parse_config(c.to_yaml(), "resolved").to_yaml(), c.to_yaml());

  const auto error = [](const std::string& path) {
    try {
      cdas::load_config(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string a = (dir / "a.yaml").string(), b = (dir / "b.yaml").string();
  write("a.yaml", "base: " + b + "\n");
  write("b.yaml", "base: " + a + "\n");
  std::string e = error(a);
  EXPECT_NE(e.find(b + ": key 'base': '" + a + "' extends itself (" + a + " -> " + b + " -> " + a + ")"), std::string::npos) << e;
  e = error(write("missing.yaml", "base: " + (dir / "nope.yaml").string() + "\n"));
  EXPECT_NE(e.find("missing.yaml: key 'base': " + (dir / "nope.yaml").string() + ": config file not found"), std::string::npos) << e;
  e = error(write("device.yaml", "base: /dev/zero\n"));
  EXPECT_NE(e.find("key 'base': /dev/zero: not a regular file"), std::string::npos) << e;
  e = error(write("listed.yaml", "base: [x.yaml]\n"));
  EXPECT_NE(e.find("key 'base': expected the path of a config file to extend"), std::string::npos) << e;
  // A key the base gets wrong is named with the base's path.
  const std::string bad = write("bad.yaml", "grid: {rowz: 8}\n");
  e = error(write("on_bad.yaml", "base: " + bad + "\n"));
  EXPECT_NE(e.find(bad + ": unknown key 'grid.rowz'"), std::string::npos) << e;
  std::filesystem::remove_all(dir);
}

TEST(Config, InvalidYamlNamesLine) {
  const std::string e = error_of("grid:\n  rows: [1, 2\n");
  EXPECT_NE(e.find("test.yaml: not valid YAML at line"), std::string::npos) << e;
}

TEST(Config, OverridesAreYaml) {
  const Config c = parse_config("grid: {rows: 8, cols: 8}\n", "t",
                                {"eval.policies=[eig,ts]", "grid.cols=4", "sensing.sigma=0.2", "eval.out_dir=x/y"});
  EXPECT_EQ(c.grid.cols, 4);
  EXPECT_EQ(c.grid.rows, 8);
  EXPECT_DOUBLE_EQ(c.sensing.sigma, 0.2);
  ASSERT_EQ(c.eval.policies.size(), 2u);
  EXPECT_EQ(c.eval.policies[1], "ts");
  EXPECT_EQ(c.eval.out_dir, "x/y");
  std::string e = error_of("", {"grid.rowz=3"});
  EXPECT_NE(e.find("--set grid.rowz=3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'grid.rowz'"), std::string::npos) << e;
  e = error_of("", {"grid.rows=abc"});
  EXPECT_NE(e.find("key 'grid.rows'"), std::string::npos) << e;
  EXPECT_NE(error_of("", {"grid.rows"}).find("expected key=value"), std::string::npos);
}

TEST(Config, YamlRoundTrip) {
  const Config a = parse_config("seed: 7\nsensing: {sigma: 0.2}\ncost: {sensing_s: 50}\neval: {policies: [ts]}\n", "t");
  const Config b = parse_config(a.to_yaml(), "roundtrip");
  EXPECT_EQ(a.to_yaml(), b.to_yaml());
  EXPECT_EQ(b.seed, 7);
  EXPECT_DOUBLE_EQ(b.sensing.sigma, 0.2);
  EXPECT_DOUBLE_EQ(b.cost.sensing_s, 50.0);
  EXPECT_NE(a.to_string().find("grid.rows = 1\n"), std::string::npos);
  EXPECT_NE(a.to_json().find("\"sigma\": 0.2"), std::string::npos) << a.to_json();
}

TEST(Files, AKilledWritersLeftoversAreRemovedByTheNextWrite) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cdas_files_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string target = (dir / "metrics.jsonl").string();
  // pid 999999999 does not run; our own pid's temporary is someone at work (this process). The
  // leftovers go at this process's first write of the target (later writes do not scan again).
  std::ofstream(target) << "first\n";
  std::ofstream(target + ".tmp.999999999") << "half";
  std::ofstream(target + ".old.999999999") << "older";
  cdas::write_file_atomic(target, "whole\n");
  EXPECT_EQ(cdas::read_file(target), "whole\n");
  EXPECT_FALSE(fs::exists(target + ".tmp.999999999"));
  EXPECT_FALSE(fs::exists(target + ".old.999999999"));  // target exists: the old copy is stale
  // A scratch folder of a dead process goes, one of a live process stays.
  fs::create_directories(dir / "cdas_bench_999999999");
  fs::create_directories(dir / ("cdas_bench_" + std::to_string(::getppid())));
  EXPECT_EQ(cdas::remove_stale_scratch(dir.string(), "cdas_bench_"), 1);
  EXPECT_TRUE(fs::exists(dir / ("cdas_bench_" + std::to_string(::getppid()))));
  fs::remove_all(dir);
}

// Every key describes itself: `cdas config --describe` and docs/configs.md are made of this.
TEST(Config, EveryKeyHasADescriptionTypeDefaultAndRange) {
  const Config c;
  const std::string all = describe_config(c, "", /*markdown=*/true);
  std::istringstream lines(all);
  std::string line;
  int keys = 0;
  std::getline(lines, line);
  EXPECT_EQ(line, "| key | type | default | allowed | description |");
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    ++keys;
    // | `key` | type | `default` | allowed | description |: five cells, none empty
    std::vector<std::string> cells;
    size_t start = 1;
    for (size_t i = 1; i < line.size(); ++i)
      if (line[i] == '|' && line[i - 1] != '\\') {
        cells.push_back(line.substr(start, i - start));
        start = i + 1;
      }
    ASSERT_EQ(cells.size(), 5u) << line;
    for (const auto& cell : cells) EXPECT_GT(cell.find_first_not_of(' '), 0u) << line;
    EXPECT_GT(cells[4].size(), 8u) << "a description of one word: " << line;
  }
  EXPECT_GE(keys, 130);
  EXPECT_NE(all.find("| `grid.rows` | int | `1` | an integer in [1, 1024] | grid rows"), std::string::npos) << all;
  EXPECT_NE(all.find("| `planner.das.steps` | int |"), std::string::npos);
}

TEST(Config, DescribeShowsOneSectionAndRefusesAnUnknownOne) {
  const Config c;
  const std::string team = describe_config(c, "team", /*markdown=*/false);
  EXPECT_NE(team.find("team.agents (int) = 1"), std::string::npos) << team;
  EXPECT_NE(team.find("allowed: an integer in [1, 1024]"), std::string::npos) << team;
  EXPECT_EQ(team.find("grid.rows"), std::string::npos) << team;
  try {
    describe_config(c, "nosuch", false);
    FAIL() << "an unknown section was described";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'nosuch'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("planner"), std::string::npos) << e.what();
  }
}

// AdamW's betas must stay below 1: LibTorch refuses 1, so the config does, naming the key.
TEST(Config, AdamBetasBelowOne) {
  EXPECT_NO_THROW(parse_config("train: {beta2: 0.999}\n", "b.yaml"));
  try {
    parse_config("train: {beta2: 1.0}\n", "b.yaml");
    FAIL() << "beta2 = 1 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("train.beta2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0.0, 1.0)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_config("train: {beta1: 1.0}\n", "b.yaml"), ConfigError);
}
