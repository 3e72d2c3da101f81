#include <gtest/gtest.h>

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
      for (TsSampler sampler : {TsSampler::kBernoulli, TsSampler::kGaussian}) {
        TsPolicy p(sampler);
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
  const Config c;
  const ActionTable t(Grid{1, 16}, 3);
  try {
    r.create("nope", PolicyContext{c, t});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known policies: cast, eig, eig_bernoulli, eig_rollout, eig_travel, random, ts"), std::string::npos) << e.what();
  }
}
