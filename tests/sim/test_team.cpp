#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "policies/eig.h"
#include "policies/ts.h"
#include "sim/team.h"

using namespace cdas;

namespace {

struct Recorder : TeamObserver {
  std::vector<StepRecord> steps;
  std::vector<KalmanBelief> agent_beliefs, team_beliefs;
  std::vector<std::vector<double>> ys;  // StepRecord::y is valid only during the callback
  std::vector<std::pair<int, int>> decisions;  // (step T, measurements in the deciding belief)
  void on_decision(const AgentView& v, int) override { decisions.push_back({v.step, v.belief.measurements()}); }
  void on_measurement(const StepRecord& r) override {
    steps.push_back(r);
    ys.emplace_back(r.y, r.y + r.cells.size);
    agent_beliefs.push_back(*r.agent_belief);
    team_beliefs.push_back(*r.team_belief);
  }
};

struct Team {
  std::vector<std::unique_ptr<Policy>> owned;
  std::vector<Policy*> raw;
  explicit Team(int J) {
    for (int j = 0; j < J; ++j) {
      owned.push_back(std::make_unique<TsPolicy>(TsSampler::kBernoulli));
      raw.push_back(owned.back().get());
    }
  }
};

TeamSettings settings(int J, double p_drop, double delay) {
  TeamSettings s;
  s.sigma = 0.2;
  s.agents = J;
  s.p_drop = p_drop;
  s.delay_s = delay;
  s.cost.sensing_s = 1.0;
  return s;
}

}  // namespace

TEST(Team, NoDropNoDelayBeliefsAgreeAfterEveryBroadcast) {
  const ActionTable t(Grid{8, 8}, 3);
  const TeamSimulator sim(t, settings(3, 0.0, 0.0));
  Rng srng(1);
  const Scenario sc = sample_scenario(t.grid(), 4, 3, srng);
  Team team(3);
  Recorder rec;
  sim.run(sc, team.raw, 30, 77, &rec);
  ASSERT_EQ(rec.steps.size(), 30u);
  for (size_t k = 0; k < rec.steps.size(); ++k) {
    EXPECT_EQ(rec.agent_beliefs[k].measurements(), static_cast<int>(k) + 1);
    EXPECT_LT((rec.agent_beliefs[k].mean() - rec.team_beliefs[k].mean()).abs().maxCoeff(), 1e-12);
    EXPECT_LT((rec.agent_beliefs[k].var() - rec.team_beliefs[k].var()).abs().maxCoeff(), 1e-15);
  }
  for (auto [T, m] : rec.decisions) EXPECT_EQ(m, T);  // every decision sees every measurement so far
}

TEST(Team, FullDropKeepsBeliefsPrivate) {
  const ActionTable t(Grid{8, 8}, 3);
  const TeamSimulator sim(t, settings(3, 1.0, 0.0));
  Rng srng(2);
  const Scenario sc = sample_scenario(t.grid(), 4, 3, srng);
  Team team(3);
  Recorder rec;
  sim.run(sc, team.raw, 30, 78, &rec);
  std::vector<KalmanBelief> own(3, KalmanBelief(64, 0.2));
  for (size_t k = 0; k < rec.steps.size(); ++k) {
    const auto& r = rec.steps[k];
    own[static_cast<size_t>(r.agent)].update(r.cells, rec.ys[k].data());
    const auto& b = rec.agent_beliefs[k];
    EXPECT_EQ(b.measurements(), own[static_cast<size_t>(r.agent)].measurements());
    EXPECT_LT((b.mean() - own[static_cast<size_t>(r.agent)].mean()).abs().maxCoeff(), 1e-15);
  }
  EXPECT_EQ(rec.team_beliefs.back().measurements(), 30);
}

TEST(Team, DelayedMessagesArriveLater) {
  const ActionTable t(Grid{8, 8}, 3);
  const TeamSimulator sim(t, settings(2, 0.0, 1000.0));  // longer than the whole episode
  Rng srng(3);
  const Scenario sc = sample_scenario(t.grid(), 1, 2, srng);
  Team team(2);
  Recorder rec;
  sim.run(sc, team.raw, 12, 5, &rec);
  for (size_t k = 0; k < rec.steps.size(); ++k) EXPECT_LT(rec.agent_beliefs[k].measurements(), static_cast<int>(k) + 1 + (k == 0));
}

TEST(Team, CostIsTravelPlusSensing) {
  const ActionTable t(Grid{1, 16}, 3);
  TeamSettings s = settings(1, 0.0, 0.0);
  s.cost.sensing_s = 50.0;
  s.cost.speed_mps = 2.0;
  const TeamSimulator sim(t, s);
  Rng srng(4);
  const Scenario sc = sample_scenario(t.grid(), 1, 1, srng);
  Team team(1);
  Recorder rec;
  const EpisodeResult res = sim.run(sc, team.raw, 10, 6, &rec);
  double total = 0;
  int pos = sc.starts[0];
  for (const auto& r : rec.steps) {
    const int to = t.action(r.action).cell;
    EXPECT_EQ(r.from_cell, pos);
    EXPECT_NEAR(r.travel_s, std::abs(to - pos) / 2.0, 1e-12);
    total += r.travel_s + 50.0;
    EXPECT_NEAR(r.agent_cost_s, total, 1e-9);
    EXPECT_NEAR(r.time_s, total, 1e-9);  // one agent: the clock is its cost
    pos = to;
  }
  EXPECT_NEAR(res.team_cost_s.back(), total, 1e-9);
}

TEST(Team, SeededRunsAreIdentical) {
  const ActionTable t(Grid{8, 8}, 3);
  const TeamSimulator sim(t, settings(3, 0.3, 2.0));
  Rng srng(5);
  const Scenario sc = sample_scenario(t.grid(), 4, 3, srng);
  Recorder a, b, c;
  Team t1(3), t2(3), t3(3);
  const auto ra = sim.run(sc, t1.raw, 40, 123, &a);
  const auto rb = sim.run(sc, t2.raw, 40, 123, &b);
  const auto rc = sim.run(sc, t3.raw, 40, 124, &c);
  EXPECT_EQ(ra.recovered, rb.recovered);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  bool differs = false;
  for (size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].action, b.steps[k].action);
    EXPECT_EQ(a.steps[k].agent, b.steps[k].agent);
    EXPECT_EQ(a.agent_beliefs[k].mean().matrix(), b.agent_beliefs[k].mean().matrix());
    differs |= a.steps[k].action != c.steps[k].action;
  }
  EXPECT_TRUE(differs) << "another seed should give another episode";
}

TEST(Team, ScenarioHasDistinctTargets) {
  Rng rng(9);
  for (int rep = 0; rep < 100; ++rep) {
    const Scenario s = sample_scenario(Grid{4, 4}, 5, 3, rng);
    std::set<int> distinct(s.targets.begin(), s.targets.end());
    EXPECT_EQ(distinct.size(), 5u);
    int ones = 0;
    for (auto v : s.truth) ones += v;
    EXPECT_EQ(ones, 5);
    EXPECT_EQ(s.starts.size(), 3u);
  }
}
