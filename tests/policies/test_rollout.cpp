#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/config_fields.h"
#include "policies/eig.h"
#include "policies/policy_config.h"
#include "policies/rollout.h"
#include "sim/cost.h"
#include "beliefs.h"

using namespace cdas;

TEST(BernoulliGainTable, MatchesTheQuadrature) {
  for (double sigma : {0.0625, 0.35}) {
    const BernoulliGainTable table(sigma);
    Rng rng(5);
    for (int k = 0; k < 200; ++k) {
      const double z = -30.0 + 60.0 * rng.uniform();
      EXPECT_NEAR(table(z), EigPolicy::bernoulli_cell_gain(z, sigma), 2e-5) << "sigma " << sigma << " log-odds " << z;
    }
    EXPECT_LT(table(-1e6), 1e-12);  // far outside: the end values, nothing to learn
    EXPECT_LT(table(1e6), 1e-12);
  }
}

namespace {
// Horizon 1 at sigma 0.02 (the look decides every sensed cell) from the 8x8 prior, over 40,000
// draws (rollout.draws: `targets` targets, 0 = independent cells): the value of an interior and a
// corner action against `expected(cells in view)`. A draw's value is in {0, 1, 2}, so its standard
// deviation is below 1 and 4 / sqrt(draws) is four standard errors.
template <class Expected>
void check_one_deciding_look(int targets, std::uint64_t seed, Expected expected) {
  const ActionTable t(Grid{8, 8}, 3);
  RolloutOptions o;
  o.samples = 40000;
  o.horizon = 1;
  o.targets = targets;
  RecoveryRollout r(t, 0.02, o);
  Rng rng(seed);
  r.reset(KalmanBelief(64, 0.02), rng);
  for (int a : {t.id_of(27, kPlusCol), t.id_of(0, kPlusRow)}) {
    const int v = t.cells(a).size;
    EXPECT_NEAR(r.expected_measurements(a), expected(v), 4.0 / std::sqrt(o.samples)) << "action " << a << ", " << v << " cells";
  }
}
}  // namespace

TEST(RecoveryRollout, OneNearlyNoiselessMeasurementMatchesTheClosedForm) {
  // sigma 0.02 decides every sensed cell at the first look, and every unseen cell keeps its prior
  // (estimated empty). With horizon 1, a draw counts 0 when it has no target, 1 when all its
  // targets lie in the action's view, and 2 otherwise. Cells hold targets independently with
  // probability q = 1/n, so with v cells in view:
  //   E = (1 - q)^(n - v) - (1 - q)^n + 2 (1 - (1 - q)^(n - v)).
  check_one_deciding_look(/*targets=*/0, /*seed=*/11, [](int v) {
    const double q = 1.0 / 64, none_outside = std::pow(1 - q, 64 - v), none = std::pow(1 - q, 64);
    return (none_outside - none) + 2.0 * (1.0 - none_outside);
  });
}

TEST(RecoveryRollout, DrawsOfExactlyOneTargetMatchTheClosedForm) {
  // rollout.draws: targets with k = 1: at the prior every draw holds one target, uniformly placed,
  // so with horizon 1 and a deciding look: E = 1 * v/n + 2 * (1 - v/n).
  check_one_deciding_look(/*targets=*/1, /*seed=*/12, [](int v) {
    const double in_view = v / 64.0;
    return in_view + 2.0 * (1.0 - in_view);
  });
}

TEST(RecoveryRollout, DrawsOfKTargetsFollowTheOdds) {
  // Two cells seen as targets (log-odds far above the rest): every draw of k = 2 holds those two,
  // so a belief that already marks them, and nothing else, is recovered in every draw.
  const ActionTable t(Grid{4, 4}, 2);
  KalmanBelief b(16, 0.02);
  b.observe(3, 1.0);
  b.observe(12, 1.0);
  RolloutOptions o;
  o.targets = 2;
  RecoveryRollout r(t, 0.02, o);
  Rng rng(4);
  r.reset(b, rng);
  EXPECT_EQ(r.expected_measurements(0), 0.0);
}

TEST(RecoveryRollout, ABeliefThatIsAlreadyRecoveredCostsNothing) {
  // Every cell seen once at sigma 0.02 and found empty: every draw is empty and the belief agrees.
  const ActionTable t(Grid{4, 4}, 2);
  KalmanBelief b(16, 0.02);
  for (int c = 0; c < 16; ++c) b.observe(c, 0.0);
  RecoveryRollout r(t, 0.02, RolloutOptions{});
  Rng rng(1);
  r.reset(b, rng);
  for (int a = 0; a < t.size(); ++a) EXPECT_EQ(r.expected_measurements(a), 0.0) << "action " << a;
}

TEST(RecoveryRollout, CandidatesShareTheDrawsAndTheSameSeedGivesTheSameValues) {
  const ActionTable t(Grid{8, 8}, 3);
  const KalmanBelief b = test_util::observed_belief(64, 0.35, 3, 12, /*target=*/20);
  RolloutOptions o;
  o.samples = 32;
  RecoveryRollout r1(t, 0.35, o), r2(t, 0.35, o);
  Rng a(9), c(9);
  r1.reset(b, a);
  r2.reset(b, c);
  for (int x = 0; x < t.size(); x += 17) {
    const double v = r1.expected_measurements(x);
    EXPECT_EQ(v, r1.expected_measurements(x)) << "a second call re-uses the same draws";
    EXPECT_EQ(v, r2.expected_measurements(x));
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, o.horizon + 1.0);
  }
}

TEST(RecoveryRollout, ValuesOnTheCallersScratchEqualTheOwnOnesFromConcurrentThreads) {
  const ActionTable t(Grid{8, 8}, 3);
  const KalmanBelief b = test_util::observed_belief(64, 0.35, 3, 12, /*target=*/20);
  RolloutOptions o;
  o.samples = 32;
  RecoveryRollout r(t, 0.35, o);
  Rng rng(4);
  r.reset(b, rng);
  std::vector<double> own;
  std::vector<std::vector<int>> own_draws;
  for (int x = 0; x < t.size(); ++x) {
    own_draws.emplace_back();
    own.push_back(r.expected_measurements(x, own_draws.back()));
  }
  std::vector<double> shared(own.size());
  std::vector<std::vector<int>> shared_draws(own.size());
  std::vector<std::thread> pool;
  for (int w = 0; w < 3; ++w)
    pool.emplace_back([&, w] {
      RolloutScratch scratch;
      for (int x = w; x < t.size(); x += 3) {
        shared[static_cast<size_t>(x)] = r.expected_measurements(x, scratch);
        shared_draws[static_cast<size_t>(x)] = scratch.per_draw;
      }
    });
  for (auto& th : pool) th.join();
  EXPECT_EQ(shared, own);
  EXPECT_EQ(shared_draws, own_draws);
  RolloutScratch scratch;
  EXPECT_THROW(r.expected_measurements(t.size(), scratch), std::out_of_range);
}

TEST(EigRolloutPolicy, OneCandidateIsGreedyEig) {
  const ActionTable t(Grid{8, 8}, 3);
  const CostModel cost;
  const KalmanBelief b = test_util::observed_belief(64, 0.35, 4, 20, /*target=*/33);
  const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
  EigRolloutPolicy greedy(t, 0.35, RolloutOptions{}, 1);
  Rng rng(3);
  const int chosen = greedy.decide(v, rng);
  EigPolicy eig(EigForm::kBernoulli);
  int best = 0;
  for (int a = 1; a < t.size(); ++a)
    if (eig.score(v, a) > eig.score(v, best) + 1e-9) best = a;
  EXPECT_NEAR(eig.score(v, chosen), eig.score(v, best), 1e-4);  // the table's interpolation error
}

using test_util::ObservedView;

TEST(EigRolloutPolicy, TakesTheCandidateWithTheFewestExpectedMeasurements) {
  const ObservedView s;
  const ActionTable& t = s.t;
  const AgentView& v = s.v;
  RolloutOptions o;
  o.samples = 16;
  EigRolloutPolicy p(t, 0.35, o, 12);
  Rng rng(8);
  const int chosen = p.decide(v, rng);
  const auto& d = p.last();
  ASSERT_EQ(d.candidates.size(), 12u);
  ASSERT_EQ(d.expected.size(), 12u);
  EXPECT_EQ(chosen, d.candidates[static_cast<size_t>(d.best)]);
  for (double e : d.expected) EXPECT_LE(d.expected[static_cast<size_t>(d.best)], e);
  // Candidates come by EIG, highest first.
  EigPolicy eig(EigForm::kBernoulli);
  for (size_t i = 1; i < d.candidates.size(); ++i)
    EXPECT_GE(eig.score(v, d.candidates[i - 1]) + 1e-4, eig.score(v, d.candidates[i]));
}

TEST(EigRolloutPolicy, AMarginKeepsGreedyEigUnlessTheAdvantageIsResolved) {
  const ObservedView s;
  const ActionTable& t = s.t;
  const KalmanBelief& b = s.b;
  const AgentView& v = s.v;
  RolloutOptions o;
  o.samples = 32;
  o.targets = 1;
  const double z = 1.0;
  EigRolloutPolicy p(t, 0.35, o, 12, z);
  Rng rng(8);
  const int chosen = p.decide(v, rng);
  const auto& d = p.last();
  ASSERT_EQ(d.paired_se.size(), 12u);
  EXPECT_EQ(chosen, d.candidates[static_cast<size_t>(d.best)]);
  // The paired SE, recomputed from each draw's value under the same draws.
  RecoveryRollout r(t, 0.35, o);
  Rng same(8);
  r.reset(b, same);
  std::vector<int> greedy, other;
  EXPECT_DOUBLE_EQ(r.expected_measurements(d.candidates[0], greedy), d.expected[0]);
  size_t expected_best = 0;
  for (size_t i = 1; i < d.candidates.size(); ++i) {
    EXPECT_DOUBLE_EQ(r.expected_measurements(d.candidates[i], other), d.expected[i]);
    const double mean = d.expected[i] - d.expected[0];
    double ss = 0;
    for (size_t m = 0; m < other.size(); ++m) ss += std::pow(other[m] - greedy[m] - mean, 2);
    EXPECT_NEAR(d.paired_se[i], std::sqrt(ss / 31.0 / 32.0), 1e-12);
    if (mean < -z * d.paired_se[i] && d.expected[i] < d.expected[expected_best]) expected_best = i;
  }
  EXPECT_EQ(static_cast<size_t>(d.best), expected_best);
  // A margin no advantage reaches is greedy EIG.
  EigRolloutPolicy never(t, 0.35, o, 12, 100.0);
  Rng again(8);
  EXPECT_EQ(never.decide(v, again), d.candidates[0]);
  EXPECT_THROW(EigRolloutPolicy(t, 0.35, o, 12, -1.0), std::invalid_argument);
}

TEST(EigRolloutPolicy, BreaksTiesInEigAtRandomSoTeammatesAtThePriorSpreadOut) {
  const ActionTable t(Grid{8, 8}, 3);
  const CostModel cost;
  const KalmanBelief prior(64, 0.0625);
  const AgentView v{t, prior, cost, 0, 3, 0, 0.0, 0};
  RolloutOptions o;
  o.samples = 8;
  o.targets = 1;
  EigPolicy eig(EigForm::kBernoulli);
  double top = 0;
  for (int a = 0; a < t.size(); ++a) top = std::max(top, eig.score(v, a));
  std::set<int> chosen;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    EigRolloutPolicy greedy(t, 0.0625, o, 4, /*margin=*/100.0);  // always its first candidate
    Rng rng(seed);
    const int a = greedy.decide(v, rng);
    EXPECT_NEAR(eig.score(v, a), top, 1e-4);
    chosen.insert(a);
  }
  // Many actions see 12 cells at the prior; a fixed tie-break would give one action for every seed.
  EXPECT_GE(chosen.size(), 4u);
}

TEST(RolloutOptions, TargetsDrawsTakeTheConfiguredNumberOfTargets) {
  PolicyLayerConfig c;
  c.targets.k = 4;
  EXPECT_EQ(rollout_options(c).targets, 0);
  c.rollout.draws = "targets";
  EXPECT_EQ(rollout_options(c).targets, 4);
}

TEST(RolloutOptions, RefuseTheRelativeRecoveryRule) {
  PolicyLayerConfig c;
  c.source = "run.yaml";
  c.recovery.rule = "relative";
  try {
    rollout_options(c);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("recovery.rule"), std::string::npos) << what;
    EXPECT_NE(what.find("probability"), std::string::npos) << what;
  }
}
