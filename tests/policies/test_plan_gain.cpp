#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "policies/eig.h"
#include "policies/plan_gain.h"
#include "sim/cost.h"
#include "beliefs.h"

using namespace cdas;

namespace {
KalmanBelief observed_belief(int n, double sigma, std::uint64_t seed, int looks) {
  return test_util::observed_belief(n, sigma, seed, looks, /*target=*/9);
}

template <int H>
void random_plan(Rng& rng, const ActionTable& t, int (&plan)[H]) {
  for (int& x : plan) x = static_cast<int>(rng.below(static_cast<std::uint64_t>(t.size())));
}
}  // namespace

TEST(PlanGain, OneActionIsTheEigScore) {
  const ActionTable t(Grid{8, 8}, 3);
  const CostModel cost;
  for (EigForm form : {EigForm::kGaussian, EigForm::kBernoulli}) {
    const KalmanBelief b = observed_belief(64, 0.35, 4, 30);
    const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
    EigPolicy eig(form);
    PlanGain gain(form);
    for (int a = 0; a < t.size(); a += 7) EXPECT_NEAR(gain(b, t, &a, 1), eig.score(v, a), 1e-12) << "action " << a;
  }
}

TEST(PlanGain, RepeatedLooksMatchTheGaussianClosedForm) {
  const ActionTable t(Grid{8, 8}, 3);
  const KalmanBelief b = observed_belief(64, 0.2, 2, 40);
  PlanGain gain(EigForm::kGaussian);
  const int a = t.id_of(27, kPlusCol), other = t.id_of(0, kPlusRow);
  const int plan[3] = {a, other, a};
  std::vector<int> looks(64, 0);
  for (int x : plan)
    for (int c : t.cells(x)) ++looks[static_cast<size_t>(c)];
  double expected = 0;
  for (int c = 0; c < 64; ++c) expected += 0.5 * std::log(1.0 + looks[static_cast<size_t>(c)] * b.var()[c] / (0.2 * 0.2));
  EXPECT_NEAR(gain(b, t, plan, 3), expected, 1e-12);
}

TEST(PlanGain, TwoBernoulliLooksMatchMonteCarlo) {
  // The same action twice, each of its cells simulated look after look, against the closed form
  // (one look at sigma / sqrt(2)).
  const ActionTable t(Grid{1, 16}, 3);
  const int a = t.id_of(4, kPlusCol);
  auto H = [](double q) { return q <= 0 || q >= 1 ? 0.0 : -q * std::log(q) - (1 - q) * std::log(1 - q); };
  for (double sigma : {0.2, 0.5}) {
    KalmanBelief b(16, sigma);
    b.observe(5, 0.6);
    Rng rng(21);
    const int M = 100000;
    double mc = 0;
    for (int c : t.cells(a)) {
      const double lo = b.log_odds(c), p = b.probability(c);
      double after = 0;
      for (int m = 0; m < M; ++m) {
        const double beta = rng.bernoulli(p) ? 1.0 : 0.0;
        double z = lo;
        for (int k = 0; k < 2; ++k) z += (beta + sigma * rng.normal() - 0.5) / (sigma * sigma);
        after += H(1.0 / (1.0 + std::exp(-z)));
      }
      mc += H(p) - after / M;
    }
    const int plan[2] = {a, a};
    PlanGain gain(EigForm::kBernoulli);
    EXPECT_NEAR(gain(b, t, plan, 2), mc, 5e-3) << "sigma " << sigma;
    EXPECT_GT(gain(b, t, plan, 2), gain(b, t, plan, 1));
  }
}

TEST(PlanGain, IsMonotoneAndSubmodularInThePlan) {
  const ActionTable t(Grid{8, 8}, 3);
  for (EigForm form : {EigForm::kGaussian, EigForm::kBernoulli}) {
    const KalmanBelief b = observed_belief(64, 0.35, 8, 25);
    PlanGain gain(form);
    Rng rng(5);
    for (int trial = 0; trial < 20; ++trial) {
      int plan[6];
      random_plan(rng, t, plan);
      double sum_single = 0, prefix = 0;
      for (int h = 0; h < 6; ++h) {
        sum_single += gain(b, t, plan + h, 1);
        const double longer = gain(b, t, plan, h + 1);
        EXPECT_GE(longer, prefix - 1e-12);  // one more look never loses information
        prefix = longer;
      }
      EXPECT_LE(prefix, sum_single + 1e-12);  // a cell seen twice is worth less the second time
    }
  }
}

TEST(PlanGain, DiscountWeighsEachActionsMarginalGain) {
  const ActionTable t(Grid{8, 8}, 3);
  for (EigForm form : {EigForm::kGaussian, EigForm::kBernoulli}) {
    const KalmanBelief b = observed_belief(64, 0.35, 3, 25);
    PlanGain gain(form);
    Rng rng(9);
    for (int trial = 0; trial < 10; ++trial) {
      int plan[5];
      random_plan(rng, t, plan);
      plan[3] = plan[1];  // a repeated action adds less the second time
      // The marginal gains telescope: undiscounted, they sum to the whole plan's gain.
      EXPECT_NEAR(gain(b, t, plan, 5, 1.0 - 1e-12), gain(b, t, plan, 5), 1e-9);
      EXPECT_NEAR(gain(b, t, plan, 5, 0.0), gain(b, t, plan, 1), 1e-12);
      double expected = 0, w = 1;
      for (int h = 0; h < 5; ++h, w *= 0.5) expected += w * (gain(b, t, plan, h + 1) - (h > 0 ? gain(b, t, plan, h) : 0.0));
      EXPECT_NEAR(gain(b, t, plan, 5, 0.5), expected, 1e-12);
    }
  }
}
