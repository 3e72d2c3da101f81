#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>

#include "config/config.h"
#include "core/limits.h"
#include "datasets/episodes.h"
#include "datasets/generate.h"
#include "datasets/h5.h"
#include "datasets/h5.h"
#include "datasets/labels.h"
#include "policies/builtin.h"
#include "temp_dir.h"

using namespace cdas;
namespace fs = std::filesystem;

namespace {

using test_util::temp_dir;

Config tiny(int episodes, int threads = 1) {
  Config c = parse_config("grid: {rows: 4, cols: 4}\nsensing: {sigma: 0.2}\n", "t");
  c.data.episodes = episodes;
  c.data.steps = 6;
  c.data.label_samples = 16;
  c.threads = threads;
  return c;
}

PolicyRegistry registry() {
  PolicyRegistry r;
  register_search_policies(r);
  return r;
}

void expect_same(const EpisodeRecord& a, const EpisodeRecord& b) {
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.agent, b.agent);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.var, b.var);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.travel_s, b.travel_s);
  EXPECT_EQ(a.sensing_s, b.sensing_s);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a.recovered, b.recovered);
  EXPECT_EQ(a.targets, b.targets);
}

double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Exact P(est' = beta~) for independent per-cell draws, probability rule.
double exact_label(const KalmanBelief& b, const ActionTable& t, int action, TsSampler sampler) {
  std::vector<int> looks(static_cast<size_t>(b.cells()), 0);
  for (int c : t.cells(action)) ++looks[static_cast<size_t>(c)];
  const double s = b.sigma();
  double p = 1.0;
  for (int i = 0; i < b.cells(); ++i) {
    const double p1 = sampler == TsSampler::kBernoulli ? b.probability(i)
                                                        : phi((b.mean()[i] - 0.5) / std::sqrt(b.var()[i]));
    double match = 0;
    for (int beta = 0; beta <= 1; ++beta) {
      const double pb = beta ? p1 : 1.0 - p1;
      double m;
      if (looks[static_cast<size_t>(i)] == 0) {
        m = ((b.log_odds(i) > 0) == (beta == 1)) ? 1.0 : 0.0;
      } else {
        const double mu = b.log_odds(i) + (beta - 0.5) / (s * s);
        const double pos = phi(mu * s);  // lo' ~ N(mu, 1/sigma^2)
        m = beta ? pos : 1.0 - pos;
      }
      match += pb * m;
    }
    p *= match;
  }
  return 2.0 * p - 1.0;
}

}  // namespace

TEST(RewardLabel, MonteCarloMatchesExactOnTinyGrid) {
  const ActionTable t(Grid{1, 4}, 3);
  for (double sigma : {0.2, 0.6}) {
    KalmanBelief b(4, sigma);
    b.observe(1, 0.3);
    b.observe(2, -0.1);
    for (TsSampler sampler : {TsSampler::kBernoulli, TsSampler::kGaussian}) {
      RewardLabeler labeler(sampler, RecoveryRule::kProbability, 200000);
      for (int a = 0; a < t.size(); ++a) {
        Rng rng(static_cast<std::uint64_t>(a) + 1);
        const double mc = labeler.label(b, t, a, rng);
        EXPECT_NEAR(mc, exact_label(b, t, a, sampler), 0.01) << "sigma " << sigma << " action " << t.describe(a);
      }
    }
  }
}

TEST(RewardLabel, CertainBeliefGivesPlusOne) {
  const ActionTable t(Grid{1, 4}, 3);
  KalmanBelief b(4, 0.05);
  for (int i = 0; i < 4; ++i) b.observe(i, i == 2 ? 1.0 : 0.0);
  RewardLabeler labeler(TsSampler::kBernoulli, RecoveryRule::kProbability, 64);
  Rng rng(1);
  EXPECT_DOUBLE_EQ(labeler.label(b, t, 0, rng), 1.0);
}

TEST(Episodes, WriteReadRoundTripOfEveryField) {
  const fs::path dir = temp_dir("roundtrip");
  const Config c = tiny(5);
  const auto r = registry();
  const ActionTable actions(Grid{4, 4}, 3);
  GenerateOptions o;
  o.out = (dir / "e.h5").string();
  o.progress = false;
  generate_episodes(c, r, o);
  const EpisodeFile f = EpisodeFile::open(o.out);
  ASSERT_EQ(f.episodes(), 5);
  EXPECT_EQ(f.info().config_yaml, c.to_yaml());
  EXPECT_EQ(f.shape().steps, 6);
  EXPECT_EQ(f.shape().max_cells, actions.max_cells());
  for (int e = 0; e < 5; ++e) {
    EpisodeRecord rec;
    simulate_episode(c, r, actions, e, rec);
    expect_same(rec, f.episode(e));
    // Invariants a reader relies on.
    EXPECT_FLOAT_EQ(rec.mean[0], 1.0f / 16);
    EXPECT_FLOAT_EQ(rec.var[0], 0.04f);
    for (int t = 0; t < 6; ++t) {
      const int id = rec.action[static_cast<size_t>(t) * 4 + 3];
      const auto cells = actions.cells(id);
      for (int k = 0; k < actions.max_cells(); ++k)
        EXPECT_EQ(rec.cells[static_cast<size_t>(t * actions.max_cells() + k)], k < cells.size ? cells[k] : -1);
      EXPECT_GE(rec.reward[static_cast<size_t>(t)], -1.0f);
      EXPECT_LE(rec.reward[static_cast<size_t>(t)], 1.0f);
      EXPECT_EQ(rec.position[static_cast<size_t>(t) + 1], actions.action(id).cell);
    }
  }
  fs::remove_all(dir);
}

TEST(Episodes, SameFileForAnyThreadCount) {
  const fs::path dir = temp_dir("threads");
  const auto r = registry();
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / "a.h5").string();
  generate_episodes(tiny(40, 1), r, o);
  o.out = (dir / "b.h5").string();
  generate_episodes(tiny(40, 2), r, o);
  const auto a = EpisodeFile::open((dir / "a.h5").string()), b = EpisodeFile::open((dir / "b.h5").string());
  expect_same(a.all(), b.all());
  fs::remove_all(dir);
}

// An episode file records the commit and build that wrote it, beside its resolved config.
TEST(Episodes, FileRecordsItsProvenance) {
  const fs::path dir = temp_dir("provenance");
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / "p.h5").string();
  generate_episodes(tiny(3), registry(), o);
  const auto f = h5::File::open_read(o.out);
  ASSERT_TRUE(f.has_attr("provenance"));
  const std::string p = f.attr_string("provenance");
  EXPECT_NE(p.find("\"commit\""), std::string::npos) << p;
  EXPECT_NE(p.find("\"build_type\""), std::string::npos) << p;
  EXPECT_TRUE(f.has_attr("config"));
  fs::remove_all(dir);
}

TEST(Episodes, ShardsMergedEqualOneGo) {
  const fs::path dir = temp_dir("shards");
  const auto r = registry();
  const Config c = tiny(11);
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / "all.h5").string();
  generate_episodes(c, r, o);
  std::vector<std::string> parts;
  for (int i = 0; i < 3; ++i) {
    GenerateOptions s;
    s.progress = false;
    s.shard_index = i;
    s.shard_count = 3;
    s.out = shard_path((dir / "x.h5").string(), i, 3);
    Config shard_config = c;
    shard_config.threads = i + 1;  // shards that differ only in threads merge
    parts.push_back(generate_episodes(shard_config, r, s).path);
  }
  EXPECT_EQ(parts[1], (dir / "x.shard1of3.h5").string());
  std::swap(parts[0], parts[2]);  // order of the inputs does not matter
  merge_episode_files(parts, (dir / "merged.h5").string(), config_parser());
  const auto one = EpisodeFile::open((dir / "all.h5").string());
  const auto merged = EpisodeFile::open((dir / "merged.h5").string());
  expect_same(one.all(), merged.all());
  EXPECT_EQ(merged.info().shard_count, 1);
  EXPECT_EQ(merged.info().config_yaml, one.info().config_yaml);
  // Missing shard.
  try {
    merge_episode_files({parts[0], parts[1]}, (dir / "bad.h5").string(), config_parser());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "bad.h5"));
  fs::remove_all(dir);
}

TEST(Episodes, BadFilesGiveClearErrors) {
  const fs::path dir = temp_dir("bad");
  const auto r = registry();
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / "good.h5").string();
  generate_episodes(tiny(30), r, o);
  auto error_of = [](const fs::path& p) {
    try {
      EpisodeFile::open(p.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of(dir / "missing.h5").find("no such file"), std::string::npos);
  // Truncated: the second half is gone.
  fs::copy_file(dir / "good.h5", dir / "trunc.h5");
  fs::resize_file(dir / "trunc.h5", fs::file_size(dir / "good.h5") / 2);
  std::string e = error_of(dir / "trunc.h5");
  EXPECT_NE(e.find("trunc.h5"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated or corrupt"), std::string::npos) << e;
  // Corrupt: garbage over the superblock.
  fs::copy_file(dir / "good.h5", dir / "corrupt.h5");
  {
    std::fstream f(dir / "corrupt.h5", std::ios::in | std::ios::out | std::ios::binary);
    const std::string junk(64, 'x');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  e = error_of(dir / "corrupt.h5");
  EXPECT_NE(e.find("not an HDF5 file"), std::string::npos) << e;
  // Wrong schema and wrong version.
  {
    auto f = h5::File::create((dir / "other.h5").string());
    f.set_attr("schema", std::string("something.else"));
  }
  EXPECT_NE(error_of(dir / "other.h5").find("not a cdas episode file"), std::string::npos);
  {
    auto f = h5::File::create((dir / "v99.h5").string());
    f.set_attr("schema", std::string(kEpisodeSchema));
    f.set_attr("schema_version", std::int64_t(99));
  }
  e = error_of(dir / "v99.h5");
  EXPECT_NE(e.find("schema version 99"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(Episodes, CraftedIndicesAndValuesAreRefusedOnOpen) {
  const fs::path dir = temp_dir("crafted");
  const auto r = registry();
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / "good.h5").string();
  generate_episodes(tiny(6), r, o);
  const EpisodeFile good = EpisodeFile::open(o.out);
  const int steps = good.shape().steps;
  auto crafted = [&](const std::string& name, auto change) {
    const fs::path p = dir / (name + ".h5");
    fs::copy_file(o.out, p, fs::copy_options::overwrite_existing);
    auto f = h5::File::open_write(p.string());
    change(f);
    f.close();
    try {
      EpisodeFile::open(p.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("opened");
  };
  // action[..., 3] = -5 on episode 2, step 1 (it made training abort with free(): invalid pointer).
  std::string e = crafted("action", [&](h5::File& f) {
    std::vector<std::int32_t> row = f.read_rows<std::int32_t>("action", 2, 1);
    row[1 * 4 + 3] = -5;
    f.write_rows("action", 2, 1, row.data());
  });
  EXPECT_NE(e.find("action.h5"), std::string::npos) << e;
  EXPECT_NE(e.find("dataset 'action' at episode 2, index 1: action id -5"), std::string::npos) << e;
  e = crafted("past", [&](h5::File& f) {
    std::vector<std::int32_t> row = f.read_rows<std::int32_t>("action", 0, 1);
    row[3] = 100000;
    f.write_rows("action", 0, 1, row.data());
  });
  EXPECT_NE(e.find("action id 100000"), std::string::npos) << e;
  e = crafted("reward", [&](h5::File& f) {
    std::vector<float> row = f.read_rows<float>("reward", 1, 1);
    row[static_cast<size_t>(steps - 1)] = std::numeric_limits<float>::quiet_NaN();
    f.write_rows("reward", 1, 1, row.data());
  });
  EXPECT_NE(e.find("dataset 'reward' at episode 1"), std::string::npos) << e;
  EXPECT_NE(e.find("finite"), std::string::npos) << e;
  e = crafted("position", [&](h5::File& f) {
    std::vector<std::int32_t> row = f.read_rows<std::int32_t>("position", 0, 1);
    row[0] = -1;
    f.write_rows("position", 0, 1, row.data());
  });
  EXPECT_NE(e.find("dataset 'position' at episode 0, index 0: cell -1"), std::string::npos) << e;
  // Found by fuzz_episodes: agents = 2^31 made the training windows allocate one list per agent.
  e = crafted("agents", [&](h5::File& f) { f.set_attr("agents", std::int64_t(1) << 31); });
  EXPECT_NE(e.find("agents in [1, 1024]"), std::string::npos) << e;
  e = crafted("fov", [&](h5::File& f) { f.set_attr("fov_depth", std::int64_t(1) << 40); });
  EXPECT_NE(e.find("fov_depth in [1, 64]"), std::string::npos) << e;
  // Found by fuzz_episodes: a 1024x64 grid at depth 64 in a small file took over 10 s to enumerate.
  e = crafted("big_grid", [&](h5::File& f) {
    f.set_attr("grid_rows", std::int64_t(1024));
    f.set_attr("grid_cols", std::int64_t(64));
    f.set_attr("fov_depth", std::int64_t(64));
  });
  EXPECT_NE(e.find("1024x64 with fov_depth 64 does not fit the action_table"), std::string::npos) << e;
  // Found by fuzz_episodes: a 256x256 grid at depth 1 in a small file took seconds to enumerate
  // under ASan; an action table with fewer rows than the grid has cells is refused first.
  e = crafted("wide_grid", [&](h5::File& f) {
    f.set_attr("grid_rows", std::int64_t(256));
    f.set_attr("grid_cols", std::int64_t(256));
    f.set_attr("fov_depth", std::int64_t(1));
  });
  EXPECT_NE(e.find("256x256 with fov_depth 1 does not fit the action_table"), std::string::npos) << e;
  fs::remove_all(dir);
}

// The memory an episode file takes in memory is checked against limits.max_memory_mb from its
// dataset shapes, before any dataset is read.
TEST(Episodes, AFileOverTheMemoryBudgetIsRefusedBeforeItIsRead) {
  const fs::path dir = temp_dir("budget");
  const auto r = registry();
  GenerateOptions o;
  o.out = (dir / "e.h5").string();
  o.progress = false;
  generate_episodes(tiny(3), r, o);
  const std::int64_t before = max_memory_mb();
  set_max_memory_mb(0);
  std::string what;
  try {
    EpisodeFile::open(o.out);
  } catch (const ConfigError& e) {
    what = e.what();
  }
  set_max_memory_mb(before);
  EXPECT_NE(what.find("episode file '" + o.out + "' (3 episodes of 6 steps on 4x4) needs about"), std::string::npos) << what;
  EXPECT_NE(what.find("limits.max_memory_mb = 0"), std::string::npos) << what;
  EXPECT_EQ(EpisodeFile::open(o.out).episodes(), 3);
  fs::remove_all(dir);
}

TEST(Episodes, UncommittedWriterLeavesNoFile) {
  const fs::path dir = temp_dir("atomic");
  const ActionTable actions(Grid{4, 4}, 3);
  EpisodeFileInfo info;
  info.shape = {4, 4, 6, 12, 1};
  info.episodes = 3;
  info.episodes_total = 3;
  {
    EpisodeWriter w((dir / "e.h5").string(), info, actions);
    EpisodeRecord r;
    r.resize(info.shape);
    w.write(0, r);
  }  // destroyed without commit(), as when a run is interrupted by an exception
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

// Roll-in: a random policy acts first, then EIG; only EIG's measurements are recorded. Every
// recorded action maximises the Gaussian EIG, sum over the sensed cells of log(1 + var/sigma^2)/2,
// of the variance recorded with it; an episode whose roll-in drew m = 0 is the plain EIG episode.
// With J agents, a decision is the roll-in's while fewer than m team measurements are complete,
// and its measurement is left out even when it completes after the switch.
static void check_rollin(int agents) {
  const fs::path dir = temp_dir("rollin");
  const auto r = registry();
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / "plain.h5").string();
  Config plain = tiny(40);
  plain.team.agents = agents;
  generate_episodes(plain, r, o);
  Config c = plain;
  c.data.rollin_policy = "random";
  c.data.rollin_steps = 3;
  o.out = (dir / "rollin.h5").string();
  generate_episodes(c, r, o);
  o.out = (dir / "again.h5").string();
  generate_episodes(c, r, o);
  const auto a = EpisodeFile::open((dir / "plain.h5").string()), b = EpisodeFile::open((dir / "rollin.h5").string());
  expect_same(b.all(), EpisodeFile::open((dir / "again.h5").string()).all());
  const EpisodeShape& s = b.shape();
  const ActionTable actions(Grid{s.rows, s.cols}, b.info().fov_depth);
  const double sigma2 = c.sensing.sigma * c.sensing.sigma;
  const size_t n = static_cast<size_t>(s.cells());
  int rolled_in = 0;
  for (std::int64_t e = 0; e < b.episodes(); ++e) {
    const EpisodeRecord pe = a.episode(e), be = b.episode(e);
    for (int t = 0; t < s.steps; ++t) {
      auto gain = [&](int id) {
        double g = 0;
        const auto cells = actions.cells(id);
        for (int k = 0; k < cells.size; ++k) g += 0.5 * std::log1p(be.var[size_t(t) * n + size_t(cells[k])] / sigma2);
        return g;
      };
      double best = -1;
      for (int id = 0; id < actions.size(); ++id) best = std::max(best, gain(id));
      EXPECT_NEAR(gain(be.action[size_t(t) * 4 + 3]), best, 1e-5) << agents << " agents, episode " << e << " step " << t;
    }
    const bool from_prior = std::equal(be.var.begin(), be.var.begin() + std::ptrdiff_t(n), pe.var.begin());
    if (from_prior) {
      expect_same(be, pe);
    } else {
      ++rolled_in;
      EXPECT_EQ(be.targets, pe.targets);  // the same scenario, entered later
    }
  }
  EXPECT_GT(rolled_in, 20);  // m = 0 has probability 1/4
  EXPECT_LT(rolled_in, 40);
  fs::remove_all(dir);
}

TEST(Episodes, RollInRecordsOnlyThePolicysMeasurementsFromTheStatesItLeft) {
  check_rollin(1);
  check_rollin(3);
}

TEST(Episodes, RollInKeysAreCheckedTogether) {
  const fs::path dir = temp_dir("rollin_keys");
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / "x.h5").string();
  const auto refused_with = [&](const std::string& policy, int steps, const std::string& expected) {
    Config c = tiny(2);
    c.data.rollin_policy = policy;
    c.data.rollin_steps = steps;
    try {
      generate_episodes(c, registry(), o);
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "rollin_policy '" << policy << "' with rollin_steps " << steps << " was accepted";
  };
  refused_with("nope", 2, "key 'data.rollin_policy': unknown policy 'nope'; known: ");
  refused_with("random", 0, "data.rollin_policy 'random' needs data.rollin_steps >= 1");
  refused_with("", 3, "data.rollin_steps = 3 needs a data.rollin_policy");
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
  try {  // and a config file is refused when it is read, before anything runs
    parse_config("data: {rollin_policy: random}\n", "f.yaml");
    ADD_FAILURE() << "a roll-in policy without steps was read";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml: keys 'data.rollin_policy' and 'data.rollin_steps' go together"),
              std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Episodes, ShardFlagIsValidated) {
  int i = 0, n = 0;
  parse_shard("2/5", i, n);
  EXPECT_EQ(i, 2);
  EXPECT_EQ(n, 5);
  EXPECT_THROW(parse_shard("5/5", i, n), ConfigError);
  EXPECT_THROW(parse_shard("a/5", i, n), ConfigError);
  EXPECT_THROW(parse_shard("3", i, n), ConfigError);
  for (const char* bad : {"+1/2", " 1/2", "1/ 2", "1/+2", "-0/2", "", "/", "1/2/3"})
    EXPECT_THROW(parse_shard(bad, i, n), ConfigError) << "'" << bad << "'";
}
