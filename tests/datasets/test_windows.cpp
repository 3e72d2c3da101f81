#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "config/config.h"
#include "datasets/generate.h"
#include "datasets/windows.h"
#include "policies/builtin.h"
#include "policies/gain_maps.h"
#include "policies/plan_gain.h"

using namespace cdas;
namespace fs = std::filesystem;

namespace {
std::shared_ptr<const EpisodeFile> small_file(const std::string& name, int rows, int cols, int episodes, int steps,
                                              int agents = 1, int k = 1) {
  const fs::path dir = fs::temp_directory_path() / ("cdas_win_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Config c = parse_config("", "t");
  c.grid.rows = rows;
  c.grid.cols = cols;
  c.data.episodes = episodes;
  c.data.steps = steps;
  c.data.label_samples = 8;
  c.cost.sensing_s = 3.0;
  c.team.agents = agents;
  c.targets.k = k;
  PolicyRegistry r;
  register_search_policies(r);
  GenerateOptions o;
  o.progress = false;
  o.out = (dir / (name + ".h5")).string();
  generate_episodes(c, r, o);
  auto f = std::make_shared<const EpisodeFile>(EpisodeFile::open(o.out));
  fs::remove_all(dir);
  return f;
}
}  // namespace

TEST(Windows, CountIsEpisodesTimesStepsMinusHPlusOne) {
  auto f = small_file("count", 1, 16, 7, 12);
  for (int H : {1, 4, 8, 12}) {
    std::vector<std::int64_t> all(7);
    for (int e = 0; e < 7; ++e) all[static_cast<size_t>(e)] = e;
    WindowIndex idx(f, all, {H, 0.99});
    EXPECT_EQ(idx.size(), static_cast<size_t>(7 * (12 - H + 1))) << "H = " << H;
  }
  std::vector<std::int64_t> one{0};
  EXPECT_THROW(WindowIndex(f, one, {13, 0.99}), std::invalid_argument);
}

TEST(Windows, ContentsMatchTheEpisode) {
  auto f = small_file("content", 8, 8, 3, 10);
  const int H = 4;
  const double gamma = 0.9;
  auto idx = std::make_shared<const WindowIndex>(f, std::vector<std::int64_t>{0, 1, 2}, WindowOptions{H, gamma});
  PlanWindows ds(idx);
  const ActionTable actions(Grid{8, 8}, 3);
  const auto& all = f->all();
  for (size_t i = 0; i < ds.size().value(); i += 5) {
    const PlanWindow w = ds.get(i);
    const std::int64_t e = idx->episode_of(i);
    const int t = idx->step_of(i);
    ASSERT_EQ(w.state.sizes(), (std::vector<std::int64_t>{2, 8, 8}));
    ASSERT_EQ(w.plan.sizes(), (std::vector<std::int64_t>{H, 8, 8}));
    const size_t base = static_cast<size_t>(e) * 11 + static_cast<size_t>(t);
    EXPECT_FLOAT_EQ(w.state[0].flatten()[5].item<float>(), all.mean[base * 64 + 5]);
    EXPECT_FLOAT_EQ(w.state[1].flatten()[9].item<float>(), all.var[base * 64 + 9]);
    double ret = 0, dist = 0;
    int prev = -1;
    for (int h = 0; h < H; ++h) {
      const size_t step = static_cast<size_t>(e) * 10 + static_cast<size_t>(t + h);
      const int id = all.action[step * 4 + 3];
      const auto mask = actions.mask(id);
      const auto frame = w.plan[h].flatten();
      for (int c = 0; c < 64; ++c) EXPECT_EQ(frame[c].item<float>(), mask[static_cast<size_t>(c)] > 0 ? 1.0f : -1.0f);
      ret += std::pow(gamma, h) * all.reward[step];
      const int cell = actions.action(id).cell;
      if (prev >= 0) dist += actions.grid().distance(prev, cell);
      prev = cell;
    }
    EXPECT_NEAR(w.ret.item<float>(), ret, 1e-5);
    EXPECT_NEAR(w.distance.item<float>(), dist, 1e-4);
  }
  const PlanWindow b = ds.batch({0, 3, 4});
  EXPECT_EQ(b.plan.sizes(), (std::vector<std::int64_t>{3, H, 8, 8}));
  EXPECT_TRUE(torch::equal(b.plan[1], ds.get(3).plan));
  StateActionWindows sa(idx);
  const PlanWindow w = sa.get(2);
  ASSERT_EQ(w.states.sizes(), (std::vector<std::int64_t>{H, 2, 8, 8}));
  EXPECT_TRUE(torch::equal(w.states[0], w.state));
  EXPECT_TRUE(torch::equal(w.states[1], episode_state(*f, idx->episode_of(2), idx->step_of(2) + 1)));
}

TEST(Windows, TransitionsAndSplit) {
  auto f = small_file("trans", 1, 16, 10, 6);
  const EpisodeSplit s = split_episodes(10, 0.3, 42);
  EXPECT_EQ(s.val.size(), 3u);
  EXPECT_EQ(s.train.size(), 7u);
  std::vector<std::int64_t> joined = s.train;
  joined.insert(joined.end(), s.val.begin(), s.val.end());
  std::sort(joined.begin(), joined.end());
  for (int e = 0; e < 10; ++e) EXPECT_EQ(joined[static_cast<size_t>(e)], e);
  const EpisodeSplit again = split_episodes(10, 0.3, 42), other = split_episodes(10, 0.3, 43);
  EXPECT_EQ(again.val, s.val);
  EXPECT_NE(other.val, s.val);
  Transitions tr(f, s.train);
  EXPECT_EQ(tr.size().value(), 7u * 6u);
  const Transition last = tr.get(5), mid = tr.get(2);
  EXPECT_EQ(last.done.item<float>(), 1.0f);
  EXPECT_EQ(mid.done.item<float>(), 0.0f);
  EXPECT_TRUE(torch::equal(tr.get(2).next_state, tr.get(3).state));
}

TEST(Windows, TeamWindowsFollowOneAgentsOwnActions) {
  auto f = small_file("team", 6, 6, 5, 20, 3, 2);
  const int H = 3;
  std::vector<std::int64_t> all{0, 1, 2, 3, 4};
  auto idx = std::make_shared<const WindowIndex>(f, all, WindowOptions{H, 0.99});
  const auto& d = f->all();
  const int T = f->shape().steps;
  size_t expected = 0;
  for (int e = 0; e < 5; ++e)
    for (int j = 0; j < 3; ++j) {
      int count = 0;
      for (int t = 0; t < T; ++t) count += d.agent[static_cast<size_t>(e * T + t)] == j;
      expected += static_cast<size_t>(std::max(0, count - H + 1));
    }
  EXPECT_EQ(idx->size(), expected);
  const ActionTable actions(Grid{6, 6}, 3);
  PlanWindows ds(idx);
  for (size_t i = 0; i < idx->size(); i += 7) {
    const std::int64_t e = idx->episode_of(i);
    const int t = idx->step_of(i);
    const int agent = d.agent[static_cast<size_t>(e * T + t)];
    const PlanWindow w = ds.get(i);
    // The h-th plan action is the agent's h-th action from t on, whatever its teammates did between.
    int h = 0;
    for (int u = t; u < T && h < H; ++u) {
      if (d.agent[static_cast<size_t>(e * T + u)] != agent) continue;
      EXPECT_EQ(w.actions[h].item<std::int64_t>(), d.action[static_cast<size_t>(e * T + u) * 4 + 3]) << "window " << i;
      EXPECT_FLOAT_EQ(w.rewards[h].item<float>(), d.reward[static_cast<size_t>(e * T + u)]);
      ++h;
    }
    EXPECT_EQ(h, H);
    EXPECT_EQ(w.position.item<std::int64_t>(), d.position[static_cast<size_t>(e * (T + 1) + t)]);
    EXPECT_TRUE(torch::equal(w.state, episode_state(*f, e, t)));
  }
}

TEST(Windows, SearchTargetsScoreTheTeachersPlanAndTheHighestEigAlternatives) {
  auto f = small_file("search", 8, 8, 3, 10);
  const int H = 4, K = 2;
  const std::vector<std::int64_t> episodes{0, 1, 2};
  const WindowIndex realised(f, episodes, {H, 0.9});
  WindowOptions o{H, 0.9};
  o.search.target = ReturnTarget::kRollout;
  o.search.alternatives = K;
  o.search.rollout.samples = 2000;
  o.search.rollout.targets = 1;
  o.search.seed = 7;
  o.search.threads = 2;
  const WindowIndex rollout(f, episodes, o);
  o.search.threads = 1;
  const WindowIndex rollout_one_thread(f, episodes, o);
  o.search.target = ReturnTarget::kPlanGain;
  const WindowIndex plan_gain(f, episodes, o);
  ASSERT_EQ(rollout.size(), realised.size() * (K + 1));
  ASSERT_EQ(plan_gain.size(), rollout.size());

  const auto maps = GainMaps::shared(f->info().sigma, Grid{8, 8}, f->info().fov_depth);
  const ActionTable& table = maps->actions();
  for (size_t b = 0; b < realised.size(); b += 3) {
    const PlanWindow own = realised.window(b, false);
    const float* mean = own.state.data_ptr<float>();
    const KalmanBelief belief = maps->belief(mean, mean + 64);
    std::vector<double> gain;
    maps->action_gains(mean, mean + 64, gain);
    std::vector<int> firsts;
    RecoveryRollout independent(table, f->info().sigma, {4000, 20, 1});
    Rng rng(99 + b);
    independent.reset(belief, rng);
    for (int v = 0; v <= K; ++v) {
      const size_t i = b * (K + 1) + static_cast<size_t>(v);
      EXPECT_EQ(rollout.episode_of(i), realised.episode_of(b));
      EXPECT_EQ(rollout.step_of(i), realised.step_of(b));
      const PlanWindow w = rollout.window(i, false);
      EXPECT_TRUE(torch::equal(w.state, own.state));
      EXPECT_TRUE(torch::equal(w.plan.slice(0, 1), own.plan.slice(0, 1)));
      EXPECT_TRUE(torch::equal(w.actions.slice(0, 1), own.actions.slice(0, 1)));
      const int first = static_cast<int>(w.actions[0].item<std::int64_t>());
      firsts.push_back(first);
      std::vector<float> mask = table.mask(first);
      for (float& x : mask) x = 2.0f * x - 1.0f;
      EXPECT_TRUE(torch::equal(w.plan[0].flatten(), torch::tensor(mask)));
      EXPECT_EQ(w.ret.item<float>(), rollout_one_thread.window(i, false).ret.item<float>()) << "threads change the targets";
      EXPECT_NEAR(w.ret.item<float>(), -independent.expected_measurements(first), 0.6) << "window " << b << " variant " << v;
      std::vector<int> actions(static_cast<size_t>(H));
      for (int h = 0; h < H; ++h) actions[size_t(h)] = static_cast<int>(w.actions[h].item<std::int64_t>());
      PlanGain scorer(EigForm::kBernoulli);
      EXPECT_FLOAT_EQ(plan_gain.window(i, false).ret.item<float>(),
                      static_cast<float>(scorer(belief, table, actions.data(), H, 0.9)));
    }
    EXPECT_EQ(firsts[0], own.actions[0].item<std::int64_t>());
    double weakest_alternative = 1e300;
    for (int v = 1; v <= K; ++v) {
      EXPECT_NE(firsts[size_t(v)], firsts[0]);
      weakest_alternative = std::min(weakest_alternative, gain[size_t(firsts[size_t(v)])]);
    }
    EXPECT_NE(firsts[1], firsts[2]);
    for (int a = 0; a < table.size(); ++a)
      if (std::find(firsts.begin(), firsts.end(), a) == firsts.end()) {
        EXPECT_LE(gain[size_t(a)], weakest_alternative) << a;
      }
  }
  EXPECT_THROW(parse_return_target("returns"), std::invalid_argument);
}

TEST(Windows, SampledAlternativesAreDistinctSeededAndDrawnWithTheirGainWeights) {
  auto f = small_file("sampled", 8, 8, 2, 8);
  const int H = 4, K = 5;
  const std::vector<std::int64_t> episodes{0, 1};
  WindowOptions o{H, 0.9};
  o.search.target = ReturnTarget::kPlanGain;
  o.search.alternatives = K;
  o.search.choice = AlternativeChoice::kSampled;
  o.search.temperature = 0.2;
  o.search.seed = 3;
  o.search.threads = 2;
  const WindowIndex sampled(f, episodes, o);
  o.search.threads = 1;
  const WindowIndex again(f, episodes, o);
  o.search.seed = 4;
  const WindowIndex other_seed(f, episodes, o);
  const std::size_t windows = sampled.size() / (K + 1);
  bool seed_matters = false;
  for (size_t b = 0; b < windows; ++b) {
    std::vector<std::int64_t> firsts;
    for (int v = 0; v <= K; ++v) {
      const size_t i = b * (K + 1) + static_cast<size_t>(v);
      const std::int64_t first = sampled.window(i, false).actions[0].item<std::int64_t>();
      EXPECT_EQ(first, again.window(i, false).actions[0].item<std::int64_t>()) << "threads change the alternatives";
      seed_matters |= first != other_seed.window(i, false).actions[0].item<std::int64_t>();
      EXPECT_EQ(std::count(firsts.begin(), firsts.end(), first), 0) << "window " << b << " repeats action " << first;
      firsts.push_back(first);
    }
  }
  EXPECT_TRUE(seed_matters);

  // One alternative is one draw: action a != own with probability w_a / sum of w, w = exp((g / g_max - 1) / T).
  const auto maps = GainMaps::shared(f->info().sigma, Grid{8, 8}, f->info().fov_depth);
  auto one_window = small_file("one_window", 8, 8, 1, H);
  const WindowIndex realised(one_window, {0}, {H, 0.9});
  ASSERT_EQ(realised.size(), 1u);
  const PlanWindow own = realised.window(0, false);
  const int own_first = static_cast<int>(own.actions[0].item<std::int64_t>());
  std::vector<double> gain;
  maps->action_gains(own.state.data_ptr<float>(), own.state.data_ptr<float>() + 64, gain);
  const double top = *std::max_element(gain.begin(), gain.end());
  const double T = 0.5;
  std::vector<double> p(gain.size());
  double total = 0;
  for (size_t a = 0; a < gain.size(); ++a) total += p[a] = int(a) == own_first ? 0.0 : std::exp((gain[a] / top - 1.0) / T);
  for (double& x : p) x /= total;
  o.search.alternatives = 1;
  o.search.temperature = T;
  const int draws = 3000;
  std::vector<int> count(gain.size(), 0);
  for (int s = 0; s < draws; ++s) {
    o.search.seed = static_cast<std::uint64_t>(s);
    const WindowIndex one(one_window, {0}, o);
    ++count[static_cast<size_t>(one.window(1, false).actions[0].item<std::int64_t>())];
  }
  EXPECT_EQ(count[static_cast<size_t>(own_first)], 0);
  for (size_t a = 0; a < gain.size(); ++a) {
    const double se = std::sqrt(p[a] * (1 - p[a]) / draws) + 1e-3;
    EXPECT_NEAR(static_cast<double>(count[a]) / draws, p[a], 5 * se) << "action " << a;
  }
  EXPECT_THROW(parse_alternative_choice("random"), std::invalid_argument);
}
