#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "policies/cast.h"

using namespace cdas;

namespace {

std::vector<int> brute_front(const std::vector<Objectives>& p) {
  std::vector<int> out;
  for (size_t i = 0; i < p.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < p.size() && !dominated; ++j)
      dominated = p[j][0] >= p[i][0] && p[j][1] >= p[i][1] && (p[j][0] > p[i][0] || p[j][1] > p[i][1]);
    if (!dominated) out.push_back(static_cast<int>(i));
  }
  return out;
}

double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// P(estimated support == sample) after sensing each cell looks[i] more times, y ~ N(sample, sigma^2).
double exact_match(const KalmanBelief& b, const std::vector<double>& sample, const std::vector<int>& looks) {
  const double s2 = b.sigma() * b.sigma();
  double p = 1.0;
  for (int i = 0; i < b.cells(); ++i) {
    const int m = looks[static_cast<size_t>(i)];
    const bool target = sample[static_cast<size_t>(i)] > 0.5;
    if (m == 0) {
      p *= ((b.log_odds(i) > 0) == target) ? 1.0 : 0.0;
      continue;
    }
    const double mu = b.log_odds(i) + m * (sample[static_cast<size_t>(i)] - 0.5) / s2;
    const double sd = std::sqrt(static_cast<double>(m) / s2);
    const double p_pos = phi(mu / sd);
    p *= target ? p_pos : 1.0 - p_pos;
  }
  return p;
}

CastOptions reward_only(int depth, int rollouts) {
  CastOptions o;
  o.depth = depth;
  o.rollouts = rollouts;
  o.weighted_root = true;
  o.root_weight = 0.0;
  return o;
}

}  // namespace

TEST(Pareto, HandMadeFront) {
  const std::vector<Objectives> p = {{1, 1}, {2, 0}, {0, 2}, {0.5, 0.5}, {1, 1}, {2, -1}, {-1, 2}};
  std::vector<int> front, scratch;
  pareto_front(p, front, scratch);
  EXPECT_EQ(front, (std::vector<int>{0, 1, 2, 4}));
}

TEST(Pareto, MatchesBruteForceWithTies) {
  Rng rng(1);
  std::vector<int> front, scratch;
  for (int rep = 0; rep < 500; ++rep) {
    std::vector<Objectives> p(1 + rng.below(20));
    for (auto& q : p) q = {static_cast<double>(rng.below(5)), static_cast<double>(rng.below(5))};
    pareto_front(p, front, scratch);
    EXPECT_EQ(front, brute_front(p));
  }
  for (int rep = 0; rep < 50; ++rep) {  // long fronts: anti-correlated objectives
    std::vector<Objectives> p(200);
    for (auto& q : p) {
      const double x = rng.uniform();
      q = {x + 0.01 * rng.uniform(), -x + 0.01 * rng.uniform()};
    }
    pareto_front(p, front, scratch);
    EXPECT_EQ(front, brute_front(p));
    EXPECT_GT(front.size(), 6u);
  }
}

TEST(Cast, UnvisitedChildrenAreExpandedFirst) {
  const ActionTable t(Grid{8, 8}, 3);
  const KalmanBelief b(64, 0.2);
  const CostModel cost;
  const AgentView v{t, b, cost, 0, 1, 10, 0.0, 0};
  CastOptions o;
  o.depth = 2;
  o.rollouts = t.size();
  CastPolicy p(o);
  Rng rng(3);
  p.decide(v, rng);
  const auto kids = p.root_children();
  ASSERT_EQ(kids.size(), static_cast<size_t>(t.size()));
  for (const auto& k : kids) EXPECT_EQ(k.visits, 1);
  EXPECT_EQ(p.tree_size(), static_cast<size_t>(t.size()) + 1);
}

TEST(Cast, DepthOneWithZeroCostWeightPicksBestExpectedReward) {
  const ActionTable t(Grid{1, 8}, 3);
  KalmanBelief b(8, 0.3);
  std::vector<double> sample(8, 0.0);
  sample[6] = 1.0;
  CostModel free;  // no cost at all: the reward alone decides
  free.speed_mps = std::numeric_limits<double>::infinity();  // travel takes 0 s
  const AgentView v{t, b, free, 0, 1, 0, 0.0, 0};
  double best = -2;
  std::vector<double> value(static_cast<size_t>(t.size()));
  for (int a = 0; a < t.size(); ++a) {
    std::vector<int> looks(8, 0);
    for (int c : t.cells(a)) ++looks[static_cast<size_t>(c)];
    value[static_cast<size_t>(a)] = 2 * exact_match(b, sample, looks) - 1;
    best = std::max(best, value[static_cast<size_t>(a)]);
  }
  CastPolicy p(reward_only(1, 40000));
  Rng rng(5);
  const int chosen = p.decide_with_sample(v, sample, rng);
  EXPECT_GE(value[static_cast<size_t>(chosen)], best - 0.05) << t.describe(chosen);
  EXPECT_GT(value[static_cast<size_t>(chosen)], -0.9);  // it senses the sampled target
}

TEST(Cast, FirstActionOfBruteForceOptimalTwoStepPlan) {
  const ActionTable t(Grid{1, 4}, 3);
  ASSERT_EQ(t.size(), 6);
  KalmanBelief b(4, 1.0);
  b.observe(0, 0.1);
  std::vector<double> sample = {0.0, 0.0, 1.0, 0.0};
  CostModel free;
  free.speed_mps = std::numeric_limits<double>::infinity();  // travel takes 0 s
  const AgentView v{t, b, free, 0, 1, 0, 0.0, 0};
  std::vector<double> first_value(6, -1e9);
  for (int a1 = 0; a1 < 6; ++a1) {
    std::vector<int> l1(4, 0);
    for (int c : t.cells(a1)) ++l1[static_cast<size_t>(c)];
    const double r1 = 2 * exact_match(b, sample, l1) - 1;
    for (int a2 = 0; a2 < 6; ++a2) {
      std::vector<int> l2 = l1;
      for (int c : t.cells(a2)) ++l2[static_cast<size_t>(c)];
      first_value[static_cast<size_t>(a1)] =
          std::max(first_value[static_cast<size_t>(a1)], r1 + 2 * exact_match(b, sample, l2) - 1);
    }
  }
  const double optimum = *std::max_element(first_value.begin(), first_value.end());
  CastPolicy p(reward_only(2, 200000));
  Rng rng(7);
  const int chosen = p.decide_with_sample(v, sample, rng);
  EXPECT_GE(first_value[static_cast<size_t>(chosen)], optimum - 0.03)
      << "chosen " << t.describe(chosen) << " value " << first_value[static_cast<size_t>(chosen)] << " optimum "
      << optimum;
}

TEST(Cast, SeededDecisionsAreReproducible) {
  const ActionTable t(Grid{8, 8}, 3);
  KalmanBelief b(64, 0.0625);
  b.observe(10, 0.02);
  CostModel cost;
  cost.sensing_s = 50;
  const AgentView v{t, b, cost, 0, 1, 27, 0.0, 0};
  CastOptions o;
  o.rollouts = 3000;
  for (bool reuse : {false, true}) {
    o.reuse_tree = reuse;
    CastPolicy p1(o), p2(o);
    Rng r1(11), r2(11);
    for (int k = 0; k < 3; ++k) {
      const int a1 = p1.decide(v, r1), a2 = p2.decide(v, r2);
      EXPECT_EQ(a1, a2);
      const auto s1 = p1.root_children(), s2 = p2.root_children();
      ASSERT_EQ(s1.size(), s2.size());
      for (size_t i = 0; i < s1.size(); ++i) {
        EXPECT_EQ(s1[i].visits, s2[i].visits);
        EXPECT_EQ(s1[i].mean, s2[i].mean);
      }
    }
  }
}

TEST(Cast, ReusedTreeKeepsTheChosenSubtree) {
  const ActionTable t(Grid{1, 16}, 3);
  const KalmanBelief b(16, 0.2);
  const CostModel cost;
  const AgentView v{t, b, cost, 0, 1, 3, 0.0, 0};
  CastOptions o;
  o.rollouts = 2000;
  o.reuse_tree = true;
  CastPolicy p(o);
  Rng rng(2);
  const int a = p.decide(v, rng);
  int visits = 0;
  for (const auto& k : p.root_children())
    if (k.action == a) visits = k.visits;
  const size_t before = p.tree_size();
  p.decide(v, rng);
  int total = 0;
  for (const auto& k : p.root_children()) total += k.visits;
  EXPECT_EQ(total, visits - 1 + o.rollouts);  // the old child's visits (minus its own first) plus new ones
  EXPECT_GE(p.tree_size(), 1u + 30u);         // the new root and all its children
  EXPECT_LE(p.tree_size(), 1u + 30u + 900u);  // depth 2 over 30 actions
  EXPECT_LE(p.tree_size(), before + static_cast<size_t>(o.rollouts));
}
