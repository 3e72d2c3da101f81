#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "policies/eig.h"
#include "policies/lookahead.h"
#include "sim/cost.h"
#include "beliefs.h"

using namespace cdas;

TEST(EigLookaheadPolicy, TwoDecidingLooksMatchTheClosedForm) {
  // sigma 0.02 decides every sensed cell at its first look; one target, placed uniformly (draws:
  // targets, k = 1), from the 8x8 prior. A first action seeing v cells finds the target with
  // probability v/64 (1 measurement). Otherwise the target is uniform on the 64 - v unseen cells,
  // and the best second action sees u of them: with posterior rollouts of horizon 1 its value is
  // 1 with probability u / (64 - v) and 2 (the horizon + 1) otherwise.
  const ActionTable t(Grid{8, 8}, 3);
  const CostModel cost;
  const KalmanBelief prior(64, 0.02);
  const AgentView v{t, prior, cost, 0, 1, 0, 0.0, 0};
  RolloutOptions rollout;
  rollout.samples = 1000;
  rollout.horizon = 1;
  rollout.targets = 1;
  LookaheadOptions o;
  o.first = 3;
  o.outcomes = 300;
  o.second = 4;
  EigLookaheadPolicy p(t, 0.02, rollout, o);
  Rng rng(21);
  const int chosen = p.decide(v, rng);
  const auto& d = p.last();
  ASSERT_EQ(d.candidates.size(), 3u);
  EXPECT_EQ(chosen, d.candidates[static_cast<size_t>(d.best)]);
  for (size_t i = 0; i < d.candidates.size(); ++i) {
    const CellSpan seen = t.cells(d.candidates[i]);
    std::vector<char> is_seen(64, 0);
    for (int c : seen) is_seen[static_cast<size_t>(c)] = 1;
    int u = 0;
    for (int a = 0; a < t.size(); ++a) {
      int unseen = 0;
      for (int c : t.cells(a)) unseen += !is_seen[static_cast<size_t>(c)];
      u = std::max(u, unseen);
    }
    const double found = seen.size / 64.0, second_finds = u / (64.0 - seen.size);
    const double expected = found + (1.0 - found) * (1.0 + second_finds + 2.0 * (1.0 - second_finds));
    // Four standard errors of the outcomes' mean (each outcome's value lies in [1, 3]).
    EXPECT_NEAR(d.expected[i], expected, 4.0 * 1.0 / std::sqrt(o.outcomes)) << "first action " << d.candidates[i];
  }
}

TEST(EigLookaheadPolicy, MoreSecondActionsNeverScoreAFirstActionWorse) {
  // The second actions of a wider search include the narrower one's, under the same draws.
  const test_util::ObservedView s;
  const ActionTable& t = s.t;
  const AgentView& v = s.v;
  RolloutOptions rollout;
  rollout.samples = 16;
  rollout.horizon = 30;
  LookaheadOptions narrow;
  narrow.first = 6;
  narrow.outcomes = 8;
  narrow.second = 1;
  LookaheadOptions wide = narrow;
  wide.second = 6;
  EigLookaheadPolicy pn(t, 0.35, rollout, narrow), pw(t, 0.35, rollout, wide);
  Rng rn(4), rw(4);
  pn.decide(v, rn);
  pw.decide(v, rw);
  const auto &dn = pn.last(), &dw = pw.last();
  ASSERT_EQ(dn.candidates, dw.candidates);
  bool some_lower = false;
  for (size_t i = 0; i < dn.candidates.size(); ++i) {
    EXPECT_LE(dw.expected[i], dn.expected[i]) << "first action " << dn.candidates[i];
    EXPECT_GE(dw.expected[i], 1.0);
    some_lower = some_lower || dw.expected[i] < dn.expected[i];
  }
  EXPECT_TRUE(some_lower) << "the wider second step found nothing better anywhere";
  // The same seed gives the same decision.
  EigLookaheadPolicy again(t, 0.35, rollout, wide);
  Rng ra(4);
  EXPECT_EQ(again.decide(v, ra), dw.candidates[static_cast<size_t>(dw.best)]);
  EXPECT_EQ(again.last().expected, dw.expected);
}

TEST(EigLookaheadPolicy, OneFirstActionIsGreedyEig) {
  const ActionTable t(Grid{8, 8}, 3);
  const CostModel cost;
  const KalmanBelief b = test_util::observed_belief(64, 0.35, 4, 20, /*target=*/33);
  const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
  RolloutOptions rollout;
  rollout.samples = 4;
  LookaheadOptions o;
  o.first = 1;
  o.outcomes = 2;
  o.second = 2;
  EigLookaheadPolicy p(t, 0.35, rollout, o);
  Rng rng(3);
  const int chosen = p.decide(v, rng);
  EigPolicy eig(EigForm::kBernoulli);
  double top = 0;
  for (int a = 0; a < t.size(); ++a) top = std::max(top, eig.score(v, a));
  EXPECT_NEAR(eig.score(v, chosen), top, 1e-4);  // the gain table's interpolation error
  EXPECT_THROW(EigLookaheadPolicy(t, 0.35, rollout, LookaheadOptions{0, 2, 2}), std::invalid_argument);
}

TEST(EigLookaheadPolicy, ValuesEqualAFreshRolloutPerFirstActionAndOutcome) {
  // The policy draws an outcome's posterior noise once for all first actions; recomputed here with a
  // full reset per (first action, outcome), from the same stream, every value is the same.
  const test_util::ObservedView s;
  const ActionTable& t = s.t;
  RolloutOptions rollout;
  rollout.samples = 12;
  rollout.horizon = 25;
  rollout.targets = 1;
  LookaheadOptions o{5, 6, 3};
  EigLookaheadPolicy p(t, 0.35, rollout, o);
  Rng rng(17);
  p.decide(s.v, rng);
  Rng same(17);
  RolloutOptions first = rollout;
  first.samples = o.outcomes;
  first.horizon = 1;
  RecoveryRollout outcomes(t, 0.35, first), posterior(t, 0.35, rollout);
  outcomes.reset(s.b, same);
  EigOrderScratch scratch;
  std::vector<int> candidates, second;
  highest_eig_actions(t, outcomes.gains(), o.first, same, candidates, scratch);
  ASSERT_EQ(candidates, p.last().candidates);
  std::vector<std::uint64_t> seeds(static_cast<size_t>(o.outcomes));
  for (auto& x : seeds) x = same.next_u64();
  for (size_t i = 0; i < candidates.size(); ++i) {
    double total = 0;
    for (int m = 0; m < o.outcomes; ++m) {
      if (outcomes.drawn_recovered(m)) continue;
      KalmanBelief after = s.b;
      const CellSpan cells = t.cells(candidates[i]);
      std::vector<double> y;
      for (int c : cells) y.push_back((outcomes.drawn_target(m, c) ? 1.0 : 0.0) + 0.35 * outcomes.drawn_noise(m, c, 0));
      after.update(cells, y.data());
      Rng inner(seeds[static_cast<size_t>(m)]);
      posterior.reset(after, inner);
      highest_eig_actions(t, posterior.gains(), o.second, inner, second, scratch);
      double fewest = 1e300;
      for (int a : second) fewest = std::min(fewest, posterior.expected_measurements(a));
      total += 1.0 + fewest;
    }
    EXPECT_EQ(p.last().expected[i], total / o.outcomes) << "first action " << candidates[i];
  }
}
