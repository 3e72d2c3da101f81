#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "config/config.h"
#include "datasets/episodes.h"
#include "datasets/generate.h"
#include "datasets/select.h"
#include "policies/builtin.h"
#include "cli.h"
#include "temp_dir.h"

using namespace cdas;
namespace fs = std::filesystem;

namespace {

EpisodeSelection selection(int recovered_within, const std::string& median_of) {
  EpisodeSelection s;
  s.recovered_within = recovered_within;
  s.median_of = median_of;
  return s;
}

using test_util::temp_dir;

// 60 episodes of random search on 4x4 at low noise: first recoveries spread over the 12 steps.
std::string generate(const fs::path& dir, const std::string& name, const std::string& policy,
                     const std::string& setting = "grid: {rows: 4, cols: 4}", std::int64_t seed = 0) {
  Config c = parse_config(setting + "\nsensing: {sigma: 0.0625}\n", "t");
  c.seed = seed;
  c.data.episodes = 60;
  c.data.steps = 12;
  c.data.label_samples = 8;
  c.data.policy = policy;
  c.threads = 1;
  PolicyRegistry r;
  register_search_policies(r);
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / name).string();
  return generate_episodes(c, r, o).path;
}

}  // namespace

TEST(Select, FirstRecoveryAndMedianAgainstTheRecoveredFlags) {
  const fs::path dir = temp_dir("median");
  const auto f = EpisodeFile::open(generate(dir, "r.h5", "random"));
  const int T = f.shape().steps;
  std::vector<int> firsts;
  for (std::int64_t e = 0; e < f.episodes(); ++e) {
    const int t = first_recovery(f, e);
    ASSERT_GE(t, 1);
    ASSERT_LE(t, T + 1);
    const auto ep = f.episode(e);
    for (int s = 1; s < std::min(t, T + 1); ++s) EXPECT_EQ(ep.recovered[static_cast<size_t>(s)], 0);
    if (t <= T) {
      EXPECT_EQ(ep.recovered[static_cast<size_t>(t)], 1);
    }
    firsts.push_back(t);
  }
  std::sort(firsts.begin(), firsts.end());  // 60 episodes: the mean of the 30th and 31st
  EXPECT_DOUBLE_EQ(median_first_recovery(f), 0.5 * (firsts[29] + firsts[30]));
  EXPECT_LT(firsts.front(), firsts.back()) << "the fixture should spread first recoveries";
  fs::remove_all(dir);
}

TEST(Select, KeepsExactlyTheEpisodesRecoveredWithinTheBoundInOrder) {
  const fs::path dir = temp_dir("keep");
  const std::string in = generate(dir, "r.h5", "random");
  const auto f = EpisodeFile::open(in);
  const int bound = static_cast<int>(median_first_recovery(f));
  const SelectSummary s = select_episodes(in, (dir / "kept.h5").string(), selection(bound, ""));
  const auto kept = EpisodeFile::open((dir / "kept.h5").string());
  std::vector<std::int64_t> want;
  for (std::int64_t e = 0; e < f.episodes(); ++e)
    if (first_recovery(f, e) <= bound) want.push_back(e);
  ASSERT_EQ(s.kept, static_cast<std::int64_t>(want.size()));
  ASSERT_EQ(kept.episodes(), s.kept);
  EXPECT_EQ(s.episodes, f.episodes());
  EXPECT_GT(s.kept, 0);
  EXPECT_LT(s.kept, f.episodes());
  for (size_t k = 0; k < want.size(); ++k) {
    const auto a = kept.episode(static_cast<std::int64_t>(k)), b = f.episode(want[k]);
    EXPECT_EQ(a.action, b.action);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.reward, b.reward);
    EXPECT_EQ(a.targets, b.targets);
  }
  EXPECT_EQ(kept.info().episodes_total, s.kept);
  EXPECT_EQ(kept.info().first_episode, 0);
  EXPECT_EQ(kept.info().config_yaml, f.info().config_yaml);
  EXPECT_NE(kept.info().selection.find("recovered within " + std::to_string(bound)), std::string::npos)
      << kept.info().selection;
  EXPECT_TRUE(f.info().selection.empty());
  fs::remove_all(dir);
}

TEST(Select, TheBoundFromAReferenceFilesMedian) {
  const fs::path dir = temp_dir("ref");
  const std::string in = generate(dir, "r.h5", "random"), ref = generate(dir, "eig.h5", "eig");
  const double median = median_first_recovery(EpisodeFile::open(ref));
  const SelectSummary s = select_episodes(in, (dir / "kept.h5").string(), selection(0, ref));
  EXPECT_DOUBLE_EQ(s.reference_median, median);
  EXPECT_EQ(s.recovered_within, static_cast<int>(median));
  fs::remove_all(dir);
}

TEST(Select, RefusesItsOwnInputNothingKeptAndNoBound) {
  const fs::path dir = temp_dir("refuse");
  // Four targets on 8x8: no first look sees them all.
  const std::string in = generate(dir, "r.h5", "random", "grid: {rows: 8, cols: 8}\ntargets: {k: 4}");
  const auto size = fs::file_size(in);
  auto expect_refused = [&](const std::string& out, const EpisodeSelection& sel, const std::string& says) {
    try {
      select_episodes(in, out, sel);
      FAIL() << "accepted " << out;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  expect_refused(in, selection(3, ""), "is the input file");
  expect_refused((dir / "." / "r.h5").string(), selection(3, ""), "is the input file");
  expect_refused((dir / "none.h5").string(), selection(0, ""), "--recovered-within");
  // A bound below every episode's first recovery keeps nothing.
  const auto f = EpisodeFile::open(in);
  int least = f.shape().steps + 1;
  for (std::int64_t e = 0; e < f.episodes(); ++e) least = std::min(least, first_recovery(f, e));
  ASSERT_GT(least, 1);
  expect_refused((dir / "none.h5").string(), selection(least - 1, ""), "nothing to write");
  EXPECT_FALSE(fs::exists(dir / "none.h5"));
  EXPECT_EQ(fs::file_size(in), size);
  fs::remove_all(dir);
}

// Paired: the same seed gives every policy the same scenarios (targets), so an episode is kept
// when it recovered no later than the reference policy did on its own scenario.
TEST(Select, PairedKeepsTheEpisodesNoLaterThanTheSameScenarioOfTheReference) {
  const fs::path dir = temp_dir("paired");
  const std::string in = generate(dir, "r.h5", "random"), ref = generate(dir, "eig.h5", "eig");
  const auto f = EpisodeFile::open(in), g = EpisodeFile::open(ref);
  std::vector<std::int64_t> want;
  for (std::int64_t e = 0; e < f.episodes(); ++e) {
    ASSERT_EQ(f.episode(e).targets, g.episode(e).targets) << "episode " << e << ": another scenario";
    const int t = first_recovery(f, e);
    if (t <= f.shape().steps && t <= first_recovery(g, e)) want.push_back(e);
  }
  EpisodeSelection sel;
  sel.paired_with = ref;
  const SelectSummary s = select_episodes(in, (dir / "kept.h5").string(), sel);
  ASSERT_EQ(s.kept, static_cast<std::int64_t>(want.size()));
  EXPECT_GT(s.kept, 0);
  EXPECT_LT(s.kept, f.episodes());
  const auto kept = EpisodeFile::open((dir / "kept.h5").string());
  for (size_t k = 0; k < want.size(); ++k) EXPECT_EQ(kept.episode(static_cast<std::int64_t>(k)).action, f.episode(want[k]).action);
  EXPECT_NE(kept.info().selection.find("no later than the same scenario"), std::string::npos) << kept.info().selection;
  // Another seed's episodes are other scenarios: refused, naming both seeds.
  const std::string other = generate(dir, "eig7.h5", "eig", "grid: {rows: 4, cols: 4}", 7);
  sel.paired_with = other;
  try {
    select_episodes(in, (dir / "none.h5").string(), sel);
    FAIL() << "paired with another seed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has seed 7"), std::string::npos) << e.what();
  }
  // Two rules at once are refused.
  sel.recovered_within = 3;
  EXPECT_THROW(select_episodes(in, (dir / "none.h5").string(), sel), InputError);
  EXPECT_FALSE(fs::exists(dir / "none.h5"));
  fs::remove_all(dir);
}

// The kept episodes, then every episode of the appended file in its order; another setting is refused.
TEST(Select, AppendWritesTheOtherFilesEpisodesAfterTheKeptOnes) {
  const fs::path dir = temp_dir("append");
  const std::string in = generate(dir, "r.h5", "random"), teacher = generate(dir, "eig.h5", "eig");
  EpisodeSelection sel = selection(6, "");
  sel.append = teacher;
  const SelectSummary s = select_episodes(in, (dir / "mix.h5").string(), sel);
  const auto mix = EpisodeFile::open((dir / "mix.h5").string()), t = EpisodeFile::open(teacher);
  ASSERT_EQ(s.appended, t.episodes());
  ASSERT_EQ(mix.episodes(), s.kept + t.episodes());
  for (std::int64_t e = 0; e < t.episodes(); ++e) {
    EXPECT_EQ(mix.episode(s.kept + e).action, t.episode(e).action) << e;
    EXPECT_EQ(mix.episode(s.kept + e).reward, t.episode(e).reward) << e;
  }
  EXPECT_EQ(mix.info().episodes_total, mix.episodes());
  EXPECT_NE(mix.info().selection.find("then all " + std::to_string(t.episodes()) + " episodes of"), std::string::npos);
  const std::string big = generate(dir, "big.h5", "eig", "grid: {rows: 8, cols: 8}");
  sel.append = big;
  try {
    select_episodes(in, (dir / "none.h5").string(), sel);
    FAIL() << "appended another grid";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another setting"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "none.h5"));
  fs::remove_all(dir);
}

#ifdef CDAS_BIN
TEST(Cli, SelectRefusesAnExistingOutputWithoutOverwrite) {
  const fs::path dir = temp_dir("cli");
  const std::string in = generate(dir, "r.h5", "random");
  const fs::path out = dir / "kept.h5", log = dir / "log";
  std::ofstream(out) << "the user's file";
  EXPECT_EQ(test_util::run_cli("select " + in + " --recovered-within 12 -o " + out.string(), log), 2);
  std::ifstream msg(log);
  const std::string said((std::istreambuf_iterator<char>(msg)), std::istreambuf_iterator<char>());
  EXPECT_NE(said.find("exists; choose a new file or pass --overwrite"), std::string::npos) << said;
  std::ifstream kept_file(out);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(kept_file)), std::istreambuf_iterator<char>()), "the user's file");
  EXPECT_EQ(test_util::run_cli("select " + in + " --recovered-within 12 --overwrite -o " + out.string(), log), 0);
  EXPECT_GT(EpisodeFile::open(out.string()).episodes(), 0);
  EXPECT_EQ(test_util::run_cli("select " + in + " --recovered-within 3 --median-of " + in + " -o " + out.string(), log), 2);
  fs::remove_all(dir);
}
#endif
