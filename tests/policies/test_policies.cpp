#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "config/config.h"
#include "policies/eig.h"
#include "policies/ts.h"
#include "policies/builtin.h"
#include "beliefs.h"

using namespace cdas;

namespace {
KalmanBelief random_belief(int n, double sigma, std::uint64_t seed, int looks) {
  return test_util::observed_belief(n, sigma, seed, looks, /*target=*/7);
}
}  // namespace

TEST(Eig, GaussianPicksTheBruteForceArgmax) {
  for (Grid g : {Grid{1, 16}, Grid{8, 8}}) {
    const ActionTable t(g, 3);
    const CostModel cost;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const KalmanBelief b = random_belief(g.cells(), 0.2, seed, 40);
      EigPolicy p(EigForm::kGaussian);
      const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
      double best = -1;
      for (int a = 0; a < t.size(); ++a) {
        double s = 0;
        for (int c : t.cells(a)) s += 0.5 * std::log(1.0 + b.var()[c] / (0.2 * 0.2));
        best = std::max(best, s);
      }
      Rng rng(seed);
      const int chosen = p.decide(v, rng);
      EXPECT_NEAR(p.score(v, chosen), best, 1e-12);
    }
  }
}

// eig_travel maximises EIG less w per second of travel from the agent's cell; w = 0 is greedy EIG, and a
// weight no gain can repay keeps the agent where it stands.
TEST(Eig, TravelWeightTradesGainForTravelTime) {
  const Grid g{8, 8};
  const ActionTable t(g, 3);
  CostModel cost;
  cost.speed_mps = 2.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const KalmanBelief b = random_belief(g.cells(), 0.2, seed, 40);
    const int position = static_cast<int>(seed * 7 % 64);
    const AgentView v{t, b, cost, 0, 1, position, 0.0, 0};
    for (double w : {0.0, 0.3, 1e5}) {
      EigPolicy p(EigForm::kGaussian, w);
      double best = -1e300;
      for (int a = 0; a < t.size(); ++a) {
        double s = 0;
        for (int c : t.cells(a)) s += 0.5 * std::log(1.0 + b.var()[c] / (0.2 * 0.2));
        s -= w * g.distance(position, t.action(a).cell) / 2.0;
        best = std::max(best, s);
      }
      Rng rng(seed);
      const int chosen = p.decide(v, rng);
      EXPECT_NEAR(p.score(v, chosen), best, 1e-9 * (1.0 + std::abs(best))) << "w " << w;
      if (w > 1e4) {
        EXPECT_EQ(t.action(chosen).cell, position);
      }
    }
    Rng a(seed), b2(seed);
    EigPolicy plain(EigForm::kGaussian), zero(EigForm::kGaussian, 0.0);
    EXPECT_EQ(plain.decide(v, a), zero.decide(v, b2));
  }
}

// The registered eig_travel reads its weight and its gain's form from the config: eig.travel_form, where set,
// overrides eig.form (so a table can show the Gaussian eig beside a travel-aware bernoulli gain).
TEST(Eig, TravelPolicyTakesItsFormAndWeightFromTheConfig) {
  PolicyRegistry r;
  register_search_policies(r);
  const Grid g{8, 8};
  const ActionTable t(g, 3);
  const CostModel cost;
  const Config c = parse_config("grid: {rows: 8, cols: 8}\nsensing: {sigma: 0.35}\n"
                                "eig: {form: gaussian, travel_form: bernoulli, travel_weight: 0.02}\n", "t");
  int differs_from_gaussian = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const KalmanBelief b = random_belief(g.cells(), 0.35, seed, 30);
    const AgentView v{t, b, cost, 0, 1, static_cast<int>(seed * 5 % 64), 0.0, 0};
    EigPolicy expected(EigForm::kBernoulli, 0.02), gaussian(EigForm::kGaussian, 0.02);
    auto made = r.create("eig_travel", PolicyContext{c, t});
    Rng a(seed), b2(seed), b3(seed);
    const int chosen = made->decide(v, a);
    EXPECT_EQ(chosen, expected.decide(v, b2)) << "seed " << seed;
    differs_from_gaussian += chosen != gaussian.decide(v, b3);
  }
  EXPECT_GT(differs_from_gaussian, 0);  // the two forms choose apart here, so the check above can fail
  try {
    parse_config("eig: {travel_form: bernouli}\n", "t.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("eig.travel_form"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gaussian or bernoulli"), std::string::npos) << e.what();
  }
}

TEST(Eig, TheFormNamesTheConfigTakesAreTheOnesParsed) {
  ASSERT_EQ(kEigFormNames.size(), 2u);
  EXPECT_EQ(parse_eig_form(kEigFormNames[0], "eig.form"), EigForm::kGaussian);
  EXPECT_EQ(parse_eig_form(kEigFormNames[1], "eig.form"), EigForm::kBernoulli);
  try {
    parse_eig_form("entropy", "planner.gain_form");
    ADD_FAILURE() << "parsed form 'entropy'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planner.gain_form: expected one of gaussian, bernoulli, got 'entropy'"),
              std::string::npos)
        << e.what();
  }
}

TEST(Eig, TiesAreBrokenAtRandom) {
  const ActionTable t(Grid{8, 8}, 3);
  const KalmanBelief b(64, 0.0625);
  const CostModel cost;
  const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
  std::set<int> chosen;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    EigPolicy p(EigForm::kGaussian);
    Rng rng(seed);
    const int a = p.decide(v, rng);
    EXPECT_EQ(t.cells(a).size, 12);  // at the prior the full wedges tie for the best
    chosen.insert(a);
  }
  EXPECT_GT(chosen.size(), 10u);
}

TEST(Eig, CacheFollowsBeliefChanges) {
  const ActionTable t(Grid{1, 16}, 3);
  KalmanBelief b(16, 0.0625);
  const CostModel cost;
  EigPolicy p(EigForm::kGaussian);
  Rng rng(3);
  const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
  for (int step = 0; step < 10; ++step) {
    const int a = p.decide(v, rng);
    double best = -1;
    for (int x = 0; x < t.size(); ++x) {
      double s = 0;
      for (int c : t.cells(x)) s += 0.5 * std::log1p(b.var()[c] / (0.0625 * 0.0625));
      best = std::max(best, s);
    }
    EXPECT_NEAR(p.score(v, a), best, 1e-12) << "step " << step;
    std::vector<double> y(static_cast<size_t>(t.cells(a).size), 0.0);
    b.update(t.cells(a), y.data());
  }
}

TEST(Eig, BernoulliCacheFollowsTheObservationsNotOnlyTheirCount) {
  // Two beliefs with the same looks, so the same variances, but other observations: a policy reused
  // from one to the other (a new episode, as a Python user may step it) scores as a fresh one does.
  const ActionTable t(Grid{8, 8}, 3);
  const CostModel cost;
  KalmanBelief seen_empty(64, 0.35), seen_target(64, 0.35), other_sigma(64, 0.2);
  for (int c = 0; c < 12; ++c) {
    seen_empty.observe(c, 0.0);
    seen_target.observe(c, c == 5 ? 1.0 : 0.0);
    other_sigma.observe(c, 0.0);
  }
  ASSERT_EQ(seen_empty.var()[5], seen_target.var()[5]);
  EigPolicy reused(EigForm::kBernoulli);
  Rng rng(1);
  const AgentView empty_view{t, seen_empty, cost, 0, 1, 0, 0.0, 0};
  reused.decide(empty_view, rng);
  for (const KalmanBelief* b : {&seen_target, &other_sigma}) {
    const AgentView v{t, *b, cost, 0, 1, 0, 0.0, 0};
    EigPolicy fresh(EigForm::kBernoulli);
    for (int a = 0; a < t.size(); ++a) EXPECT_DOUBLE_EQ(reused.score(v, a), fresh.score(v, a)) << "action " << a;
  }
}

TEST(Eig, BernoulliGainMatchesMonteCarlo) {
  for (double sigma : {0.0625, 0.2, 0.5}) {
    for (double lo : {-3.0, 0.0, 1.5}) {
      Rng rng(11);
      const int M = 200000;
      const double p = 1.0 / (1.0 + std::exp(-lo));
      auto H = [](double q) { return q <= 0 || q >= 1 ? 0.0 : -q * std::log(q) - (1 - q) * std::log(1 - q); };
      double acc = 0;
      for (int m = 0; m < M; ++m) {
        const double beta = rng.bernoulli(p) ? 1.0 : 0.0;
        const double y = beta + sigma * rng.normal();
        acc += H(1.0 / (1.0 + std::exp(-(lo + (y - 0.5) / (sigma * sigma)))));
      }
      const double mc = H(p) - acc / M;
      EXPECT_NEAR(EigPolicy::bernoulli_cell_gain(lo, sigma), mc, 3e-3) << "sigma " << sigma << " lo " << lo;
    }
  }
}

TEST(Ts, PicksTheBruteForceArgmaxOfItsSample) {
  for (Grid g : {Grid{1, 16}, Grid{8, 8}}) {
    const ActionTable t(g, 3);
    const CostModel cost;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const KalmanBelief b = random_belief(g.cells(), 0.2, seed, 30);
      for (auto [sampler, cut] : {std::pair{TsSampler::kBernoulli, TsCut::kAbsolute},
                                  std::pair{TsSampler::kGaussian, TsCut::kAbsolute},
                                  std::pair{TsSampler::kBernoulli, TsCut::kRelative}}) {
        TsPolicy p(sampler, cut);
        const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
        Rng rng(seed), copy(seed);
        std::vector<double> sample;
        p.sample(b, copy, sample);  // the same draw decide() makes first
        const int chosen = p.decide(v, rng);
        double best = -1e300;
        for (int a = 0; a < t.size(); ++a) best = std::max(best, TsPolicy::score(t, b, sample, a));
        EXPECT_NEAR(TsPolicy::score(t, b, sample, chosen), best, 1e-12);
      }
    }
  }
}

// The relative cut keeps cell i when its clipped draw X_i+ = max(X_i, 0) is positive and above half
// the largest. For two cells, P(keep 1) = E_X2[1 - Phi((max(0, X2 / 2) - m1) / s1)] (X1 > 0 and X1 >
// X2+ / 2), a one-dimensional integral, against the frequency over 200,000 draws; and the absolute
// cut's frequency of an all-zero draw at the N(1/n, .) prior, which the relative cut never gives.
TEST(Ts, RelativeCutMatchesItsClosedFormAndIsNeverEmptyAtThePrior) {
  KalmanBelief b(2, 0.3);
  for (double y : {0.9, 0.7}) b.observe(0, y);
  b.observe(1, 0.2);
  const double m1 = b.mean()[0], s1 = std::sqrt(b.var()[0]), m2 = b.mean()[1], s2 = std::sqrt(b.var()[1]);
  const auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  auto keep_probability = [&](double ma, double sa, double mb, double sb) {  // P(keep a), by Simpson's rule over X_b
    const int K = 4000;
    const double lo = mb - 10 * sb, h = 20 * sb / K;
    double sum = 0;
    for (int k = 0; k <= K; ++k) {
      const double x = lo + k * h, w = (k == 0 || k == K) ? 1 : (k % 2 ? 4 : 2);
      const double density = std::exp(-0.5 * (x - mb) * (x - mb) / (sb * sb)) / (sb * std::sqrt(2 * M_PI));
      sum += w * density * (1.0 - Phi((std::max(0.0, x / 2) - ma) / sa));
    }
    return sum * h / 3;
  };
  const double p1 = keep_probability(m1, s1, m2, s2), p2 = keep_probability(m2, s2, m1, s1);
  Rng rng(11);
  std::vector<double> draw;
  const int N = 200000;
  int kept1 = 0, kept2 = 0;
  for (int i = 0; i < N; ++i) {
    thompson_sample_relative(b, rng, draw);
    kept1 += draw[0] == 1.0, kept2 += draw[1] == 1.0;
    ASSERT_TRUE((draw[0] == 0.0 || draw[0] == 1.0) && (draw[1] == 0.0 || draw[1] == 1.0));
  }
  EXPECT_NEAR(static_cast<double>(kept1) / N, p1, 4 * std::sqrt(p1 * (1 - p1) / N)) << p1;
  EXPECT_NEAR(static_cast<double>(kept2) / N, p2, 4 * std::sqrt(p2 * (1 - p2) / N)) << p2;
  EXPECT_GT(p1, 0.9);
  EXPECT_GT(p2, 0.1);

  const KalmanBelief prior(64, 0.2);
  int empty_absolute = 0, empty_relative = 0;
  for (int i = 0; i < 2000; ++i) {
    thompson_sample(prior, TsSampler::kGaussian, rng, draw);
    empty_absolute += std::all_of(draw.begin(), draw.end(), [](double v) { return v == 0.0; });
    thompson_sample_relative(prior, rng, draw);
    empty_relative += std::all_of(draw.begin(), draw.end(), [](double v) { return v == 0.0; });
  }
  EXPECT_GT(empty_absolute, 100);  // the absolute cut often sees nothing at the prior
  EXPECT_EQ(empty_relative, 0);    // 64 cells: some draw is positive, and the largest is kept
}

TEST(Ts, ClosedFormMatchesMonteCarloSquaredError) {
  const ActionTable t(Grid{8, 8}, 3);
  const double sigma = 0.2;
  const KalmanBelief b = random_belief(64, sigma, 5, 25);
  std::vector<double> sample(64, 0.0);
  sample[7] = 1.0;
  sample[20] = 1.0;
  const int action = t.id_of(t.grid().index(1, 4), cdas::kPlusRow);
  double before = 0;
  for (int i = 0; i < 64; ++i) before += std::pow(sample[static_cast<size_t>(i)] - b.mean()[i], 2);
  Rng rng(9);
  const int M = 200000;
  double acc = 0;
  const auto cells = t.cells(action);
  std::vector<double> y(static_cast<size_t>(cells.size));
  for (int m = 0; m < M; ++m) {
    KalmanBelief after = b;
    for (int k = 0; k < cells.size; ++k) y[static_cast<size_t>(k)] = sample[static_cast<size_t>(cells[k])] + sigma * rng.normal();
    after.update(cells, y.data());
    double err = 0;
    for (int i = 0; i < 64; ++i) err += std::pow(sample[static_cast<size_t>(i)] - after.mean()[i], 2);
    acc += err;
  }
  const double expected_after = acc / M;
  const double closed = before - TsPolicy::score(t, b, sample, action);
  EXPECT_NEAR(closed, expected_after, 2e-3 * expected_after);
}

TEST(Registry, KnowsTheSearchPolicies) {
  PolicyRegistry r;
  register_search_policies(r);
  EXPECT_TRUE(r.contains("eig"));
  EXPECT_TRUE(r.contains("ts"));
  EXPECT_TRUE(r.contains("random"));
  EXPECT_TRUE(r.contains("eig_bernoulli"));
  EXPECT_TRUE(r.contains("eig_travel"));
  EXPECT_TRUE(r.contains("eig_lookahead"));
  const Config c;
  const ActionTable t(Grid{1, 16}, 3);
  try {
    r.create("nope", PolicyContext{c, t});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known policies: cast, eig, eig_bernoulli, eig_lookahead, eig_rollout, eig_travel, random, ts"), std::string::npos) << e.what();
  }
}
