#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "planner/decode.h"
#include "planner/guided_sampler.h"
#include "planner/diffusion_planner.h"
#include "planner/learned.h"
#include "planner/planner_config.h"
#include "tiny_models.h"

using namespace cdas;

namespace {

ModelSpec tiny_spec(const std::string& family, const std::string& arch, int rows, int cols, int H) {
  return test_util::tiny_spec(family, arch, rows, cols, H, /*gat_layers=*/1);
}

std::shared_ptr<const PlannerModels> tiny_models(int rows, int cols, int H) {
  torch::manual_seed(5);
  auto m = std::make_shared<PlannerModels>();
  m->trajectory = make_model(tiny_spec("trajectory", "unet", rows, cols, H));
  m->value = make_model(tiny_spec("return", rows == 1 ? "unet" : "gat", rows, cols, H));
  m->distance = make_model(tiny_spec("distance", "gat", rows, cols, H));
  return m;
}

// A stand-in return model that rewards plans for covering one cell: sum over frames of x at it.
PlanModel reward_cell(const ModelSpec& spec, int cell) {
  PlanModel m;
  m.spec = spec;
  m.spec.family = "return";
  m.module = std::make_shared<torch::nn::Module>();
  m.forward = [cell, spec](const torch::Tensor&, const torch::Tensor& x, const torch::Tensor&) {
    return x.reshape({x.size(0), spec.horizon, -1}).select(2, cell).sum(1);
  };
  return m;
}

}  // namespace

TEST(Planner, UntrainedModelsGiveValidActionsAndFiniteScores) {
  for (auto [rows, cols, H] : {std::tuple{1, 16, 8}, std::tuple{8, 8, 10}}) {
    const ActionTable actions(Grid{rows, cols}, 3);
    SamplerOptions o;
    o.samples = 12;
    o.steps = 4;
    o.lambda = 0.5;
    DiffusionPlannerPolicy p(tiny_models(rows, cols, H), actions, o, 1.0);
    const KalmanBelief b(rows * cols, 0.0625);
    const CostModel cost;
    const AgentView v{actions, b, cost, 0, 1, 3, 0.0, 0};
    Rng rng(1);
    const int a = p.decide(v, rng);
    EXPECT_GE(a, 0);
    EXPECT_LT(a, actions.size());
    ASSERT_EQ(p.last().scores.size(), 12u);
    for (double s : p.last().scores) EXPECT_TRUE(std::isfinite(s));
    for (int id : p.last().actions) EXPECT_TRUE(id >= 0 && id < actions.size());
    EXPECT_EQ(a, p.last().actions[size_t(p.last().best * H)]);
    // Same seed, same plan.
    Rng again(1);
    EXPECT_EQ(p.decide(v, again), a);
  }
}

namespace {
// A planner over `models` decides, for an agent at `position`, one of the table's actions.
bool decides_a_valid_action(std::shared_ptr<PlannerModels> models, const ActionTable& actions, const KalmanBelief& b,
                            const SamplerOptions& o, int position) {
  DiffusionPlannerPolicy p(std::move(models), actions, o, 1.0);
  const CostModel cost;
  const AgentView v{actions, b, cost, 0, 1, position, 0.0, 0};
  Rng rng(1);
  const int a = p.decide(v, rng);
  return a >= 0 && a < actions.size();
}
}  // namespace

TEST(Planner, ATrajectoryModelWithPositionPlansFromTheAgentsCell) {
  const int rows = 8, cols = 8, H = 6;
  const ActionTable actions(Grid{rows, cols}, 3);
  const KalmanBelief b(rows * cols, 0.0625);
  const auto state = agent_state(b, Grid{rows, cols}, 19);
  EXPECT_TRUE(torch::equal(state.narrow(0, 0, 2), belief_state(b, Grid{rows, cols})));
  EXPECT_EQ(state[2].sum().item<float>(), 1.0f);
  EXPECT_EQ(state[2][2][3].item<float>(), 1.0f);  // cell 19 = row 2, col 3
  EXPECT_THROW(agent_state(b, Grid{rows, cols}, 64), std::out_of_range);

  torch::manual_seed(5);
  auto models = std::make_shared<PlannerModels>(*tiny_models(rows, cols, H));
  ModelSpec with = tiny_spec("trajectory", "unet", rows, cols, H);
  with.state = "belief_position";
  models->trajectory = make_model(with);
  SamplerOptions o;
  o.samples = 8;
  o.steps = 4;
  o.lambda = 0.5;
  // The same noise from two cells gives other plans: the sampler hands the model the cell.
  GuidedSampler sampler(models->trajectory, models->value, models->distance, o);
  at::Generator g1 = at::detail::createCPUGenerator(3), g2 = at::detail::createCPUGenerator(3);
  const auto from_19 = sampler.sample(state, g1), from_40 = sampler.sample(agent_state(b, Grid{rows, cols}, 40), g2);
  EXPECT_GT((from_19 - from_40).abs().max().item<float>(), 1e-4);
  EXPECT_TRUE(decides_a_valid_action(models, actions, b, o, 19));
}

TEST(Planner, AGainModelIsHandedTheGainMapsOfTheAgentsBelief) {
  const int rows = 8, cols = 8, H = 6;
  const double sigma = 0.35;
  const ActionTable actions(Grid{rows, cols}, 3);
  KalmanBelief b(rows * cols, sigma);
  for (int c = 0; c < 20; ++c) b.observe(c, c == 9 ? 0.9 : 0.1);
  const auto state = agent_state(b, actions, 19, 7);
  ASSERT_EQ(state.size(0), 7);
  EXPECT_TRUE(torch::equal(state.narrow(0, 0, 3), agent_state(b, Grid{rows, cols}, 19)));
  EXPECT_TRUE(torch::equal(state.narrow(0, 3, 4), append_gain_maps(state.narrow(0, 0, 3).unsqueeze(0), sigma, 3)[0].narrow(0, 3, 4)));
  EXPECT_EQ(agent_state(b, actions, 19, 3).size(0), 3);

  torch::manual_seed(6);
  auto models = std::make_shared<PlannerModels>(*tiny_models(rows, cols, H));
  ModelSpec with = tiny_spec("trajectory", "unet", rows, cols, H);
  with.state = "belief_position_gain";
  with.sigma = sigma;
  models->trajectory = make_model(with);
  EXPECT_EQ(models->state_channels(), 7);
  SamplerOptions o;
  o.samples = 8;
  o.steps = 4;
  EXPECT_TRUE(decides_a_valid_action(models, actions, b, o, 19));
}

TEST(Sampler, ZeroAlphaIsPlainAncestralSampling) {
  auto models = tiny_models(1, 16, 6);
  SamplerOptions o;
  o.samples = 5;
  o.steps = 8;
  o.alpha = 0.0;
  GuidedSampler sampler(models->trajectory, models->value, std::nullopt, o);
  auto state = torch::rand({2, 1, 16});
  at::Generator g1 = at::detail::createCPUGenerator(42);
  const auto guided = sampler.sample(state, g1);
  // Reference: x_T ~ N(0, I); x_{t-1} = posterior mean of clipped rho(x_t) + sqrt(var) z.
  torch::NoGradGuard ng;
  const NoiseSchedule sched = NoiseSchedule(16, ScheduleKind::kCosine).respaced(8);
  at::Generator g2 = at::detail::createCPUGenerator(42);
  auto states = state.unsqueeze(0).expand({5, 2, 1, 16}).contiguous();
  auto x = torch::randn({5, 6, 1, 16}, g2, torch::kFloat32);
  for (int i = sched.size() - 1; i >= 0; --i) {
    auto x0 = models->trajectory.forward(states, x, torch::full({5}, float(sched.timesteps[size_t(i)]))).clamp(-1, 1);
    auto mean = sched.coef1[size_t(i)] * x0 + sched.coef2[size_t(i)] * x;
    x = i > 0 ? mean + std::sqrt(sched.posterior_variance[size_t(i)]) * torch::randn(x.sizes(), g2, torch::kFloat32) : mean;
  }
  EXPECT_TRUE(torch::allclose(guided, x, 1e-5, 1e-5)) << (guided - x).abs().max().item<float>();
}

TEST(Sampler, DdimAtEtaOneIsAncestralAndAtEtaZeroFollowsTheImpliedNoise) {
  auto models = tiny_models(1, 16, 6);
  auto state = torch::rand({2, 1, 16});
  auto draw = [&](SamplerKind kind, double eta, double alpha) {
    SamplerOptions o;
    o.samples = 5;
    o.steps = 8;
    o.alpha = alpha;
    o.sampler = kind;
    o.eta = eta;
    GuidedSampler sampler(models->trajectory, models->value, std::nullopt, o);
    at::Generator g = at::detail::createCPUGenerator(42);
    return sampler.sample(state, g);
  };
  // eta = 1: sqrt(abar') x0 + sqrt(1 - abar' - Sigma_t) eps is the q-posterior mean, guided or not.
  for (double alpha : {0.0, 5.0}) {
    const auto ancestral = draw(SamplerKind::kAncestral, 0, alpha), ddim = draw(SamplerKind::kDdim, 1.0, alpha);
    EXPECT_TRUE(torch::allclose(ddim, ancestral, 1e-4, 1e-4)) << alpha << ": " << (ddim - ancestral).abs().max().item<float>();
  }
  // eta = 0: x_{t'} = sqrt(abar') x0 + sqrt(1 - abar') (x_t - sqrt(abar) x0) / sqrt(1 - abar), no noise.
  torch::NoGradGuard ng;
  const NoiseSchedule sched = NoiseSchedule(16, ScheduleKind::kCosine).respaced(8);
  at::Generator g = at::detail::createCPUGenerator(42);
  auto states = state.unsqueeze(0).expand({5, 2, 1, 16}).contiguous();
  auto x = torch::randn({5, 6, 1, 16}, g, torch::kFloat32);
  for (int i = sched.size() - 1; i >= 0; --i) {
    const double abar = sched.alphas_cumprod[size_t(i)], prev = sched.alphas_cumprod_prev[size_t(i)];
    auto x0 = models->trajectory.forward(states, x, torch::full({5}, float(sched.timesteps[size_t(i)]))).clamp(-1, 1);
    x = std::sqrt(prev) * x0 + std::sqrt(1 - prev) * (x - std::sqrt(abar) * x0) / std::sqrt(1 - abar);
  }
  const auto deterministic = draw(SamplerKind::kDdim, 0.0, 0.0);
  EXPECT_TRUE(torch::allclose(deterministic, x, 1e-5, 1e-5)) << (deterministic - x).abs().max().item<float>();
  EXPECT_FALSE(torch::allclose(deterministic, draw(SamplerKind::kAncestral, 0, 0.0), 1e-3, 1e-3));
  // The names the config accepts are the ones the sampler reads, each to its own kind.
  ASSERT_EQ(kSamplerNames.size(), 2u);
  EXPECT_EQ(parse_sampler(kSamplerNames[0]), SamplerKind::kAncestral);
  EXPECT_EQ(parse_sampler(kSamplerNames[1]), SamplerKind::kDdim);
  try {
    parse_sampler("ddpm");
    ADD_FAILURE() << "parsed sampler 'ddpm'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planner.sampler: expected one of ancestral, ddim, got 'ddpm'"), std::string::npos)
        << e.what();
  }
}

TEST(Sampler, GuidanceMovesPlansTowardTheRewardedCell) {
  auto models = tiny_models(1, 16, 6);
  const int cell = 11;
  const PlanModel value = reward_cell(models->trajectory.spec, cell);
  // An analytic stand-in for rho as well (x0 = x_t), so that the sample follows its input: an
  // untrained network's output need not depend on x_t in any particular direction.
  PlanModel identity = models->trajectory;
  identity.forward = [](const torch::Tensor&, const torch::Tensor& x, const torch::Tensor&) { return x; };
  models = std::make_shared<PlannerModels>(PlannerModels{identity, models->value, std::nullopt});
  auto state = torch::rand({2, 1, 16});
  auto mean_at_cell = [&](double alpha, GuidanceMode mode) {
    SamplerOptions o;
    o.samples = 200;
    o.steps = 16;
    o.alpha = alpha;
    o.guidance = mode;
    GuidedSampler s(models->trajectory, value, std::nullopt, o);
    at::Generator g = at::detail::createCPUGenerator(7);
    return s.sample(state, g).select(3, cell).mean().item<double>();
  };
  const double plain = mean_at_cell(0.0, GuidanceMode::kPosterior);
  EXPECT_GT(mean_at_cell(20.0, GuidanceMode::kPosterior), plain + 0.2);
  EXPECT_GT(mean_at_cell(20.0, GuidanceMode::kDiffuser), plain + 0.2);
  // The gradient of the stand-in is exactly 1 at the cell in every frame and 0 elsewhere.
  SamplerOptions o;
  o.samples = 3;
  GuidedSampler s(models->trajectory, value, std::nullopt, o);
  auto g = s.guidance_gradient(torch::rand({3, 2, 1, 16}), torch::randn({3, 6, 1, 16}));
  EXPECT_TRUE(torch::equal(g.select(3, cell), torch::ones({3, 6, 1})));
  EXPECT_EQ(g.abs().sum().item<double>(), 18.0);
}

TEST(Decoding, ClosestMaskAndNearestDuplicate) {
  const ActionTable t(Grid{1, 16}, 3);
  const ActionDecoder d(t);
  EXPECT_EQ(d.groups(), 18);
  // Cells {1, 2, 3}: east from 0 or west from 4.
  auto frame = -torch::ones({1, 1, 1, 16});
  frame.index_put_({0, 0, 0, torch::indexing::Slice(1, 4)}, 1.0);
  frame += 0.3 * torch::randn({1, 1, 1, 16});  // noisy, still closest to {1, 2, 3}
  std::vector<int> actions;
  std::vector<double> travel;
  d.decode(frame, /*position=*/6, actions, travel);
  EXPECT_EQ(actions[0], t.id_of(4, cdas::kMinusCol));
  EXPECT_DOUBLE_EQ(travel[0], 2.0);
  d.decode(frame, /*position=*/0, actions, travel);
  EXPECT_EQ(actions[0], t.id_of(0, cdas::kPlusCol));
  EXPECT_DOUBLE_EQ(travel[0], 0.0);
  // Decoded frames are the masks; a two-frame plan travels from frame to frame.
  auto two = torch::cat({d.frames_of({t.id_of(5, cdas::kPlusCol)}, 1, 1), d.frames_of({t.id_of(12, cdas::kMinusCol)}, 1, 1)}, 1);
  d.decode(two, 1, actions, travel);
  // {9, 10, 11} is also "east from 8", nearer to cell 5 than "west from 12".
  EXPECT_EQ(actions, (std::vector<int>{t.id_of(5, cdas::kPlusCol), t.id_of(8, cdas::kPlusCol)}));
  EXPECT_DOUBLE_EQ(travel[0], 4.0 + 3.0);
  // 8x8: every mask is its own action.
  const ActionTable t8(Grid{8, 8}, 3);
  const ActionDecoder d8(t8);
  EXPECT_EQ(d8.groups(), 224);
  for (int a : {0, 57, 223}) {
    d8.decode(d8.frames_of({a}, 1, 1), 0, actions, travel);
    EXPECT_EQ(actions[0], a);
  }
}

TEST(Selection, PicksTheBestScore) {
  EXPECT_EQ(select_best({0.1, 0.7, -2.0, 0.7}), 1);
  EXPECT_EQ(select_best({-5.0}), 0);
}

TEST(Selection, VoteTakesTheFirstActionMostOfTheTopPlansShare) {
  // Five plans of H = 2; first actions 7, 3, 3, 9, 3 and scores ranking them 0 > 1 > 3 > 2 > 4.
  const std::vector<double> scores{0.9, 0.8, 0.5, 0.6, 0.1};
  const std::vector<int> actions{7, 1, 3, 1, 3, 2, 9, 1, 3, 5};
  EXPECT_EQ(select_by_vote(scores, actions, 2, 0), 0);  // 0 and 1: the best plan, as select_best
  EXPECT_EQ(select_by_vote(scores, actions, 2, 1), 0);
  // Top 2 (plans 0, 1): one vote each, the tie goes to the better plan.
  EXPECT_EQ(select_by_vote(scores, actions, 2, 2), 0);
  // Top 3 (plans 0, 1, 3): 7, 3, 9 — a tie again.
  EXPECT_EQ(select_by_vote(scores, actions, 2, 3), 0);
  // Top 4 adds plan 2: action 3 has two votes, and plan 1 is its best-scored plan.
  EXPECT_EQ(select_by_vote(scores, actions, 2, 4), 1);
  EXPECT_EQ(select_by_vote(scores, actions, 2, 1000), 1);  // more than N: every plan votes
}

TEST(Selection, DescribesWhatThePlansAreRankedBy) {
  PlanRanking r;  // Algorithm 1
  EXPECT_EQ(describe_ranking(r), "nu");
  r.return_weight = 0, r.gain_weight = 1, r.gain_discount = 0.5;
  EXPECT_EQ(describe_ranking(r), "gain(discount 0.5)");
  r.gain_weight = 0, r.rollout_weight = 1, r.rollout.samples = 256, r.rollout.horizon = 40;
  EXPECT_EQ(describe_ranking(r), "rollout(256 draws, horizon 40)");
  r.return_weight = 2, r.gain_weight = 1, r.gain_discount = 1;
  EXPECT_EQ(describe_ranking(r), "2 nu + gain + rollout(256 draws, horizon 40)");
  r.return_weight = r.gain_weight = r.rollout_weight = 0;
  EXPECT_EQ(describe_ranking(r), "travel only");
}

TEST(Sampler, WorkersSplitTheBatchWithoutChangingThePlans) {
  for (auto [rows, cols, H] : {std::tuple{1, 16, 6}, std::tuple{8, 8, 4}}) {
    auto models = tiny_models(rows, cols, H);
    SamplerOptions o;
    o.samples = 9;  // slices of 5 and 4
    o.steps = 6;
    o.lambda = 0.3;
    auto state = torch::rand({2, rows, cols});
    auto run = [&](int workers) {
      o.workers = workers;
      GuidedSampler sampler(models->trajectory, models->value, models->distance, o);
      at::Generator g = at::detail::createCPUGenerator(7);
      return sampler.sample(state, g);
    };
    const auto one = run(1), two = run(2), again = run(2);
    EXPECT_TRUE(torch::equal(two, again));  // same seed, same plans, run after run
    EXPECT_TRUE(torch::allclose(one, two, 1e-4, 1e-4)) << (one - two).abs().max().item<float>();
    // Chunks of at most 2 plans a model call (what a tight limits.max_memory_mb sets): same plans.
    o.max_batch = 2;
    const auto chunked = run(1), chunked_two = run(2);
    o.max_batch = 0;
    EXPECT_TRUE(torch::allclose(one, chunked, 1e-4, 1e-4)) << (one - chunked).abs().max().item<float>();
    EXPECT_TRUE(torch::allclose(one, chunked_two, 1e-4, 1e-4)) << (one - chunked_two).abs().max().item<float>();
  }
}

// A decision scored in chunks picks the same plan as one scored at once.
TEST(Planner, ChunkedDecisionsPickTheSamePlan) {
  const ActionTable actions(Grid{8, 8}, 3);
  const KalmanBelief b(64, 0.0625);
  const CostModel cost;
  const AgentView v{actions, b, cost, 0, 1, 3, 0.0, 0};
  std::vector<int> picked;
  for (int max_batch : {0, 3}) {
    SamplerOptions o;
    o.samples = 10;
    o.steps = 4;
    o.lambda = 0.5;
    o.max_batch = max_batch;
    DiffusionPlannerPolicy p(tiny_models(8, 8, 6), actions, o, 1.0);
    Rng rng(3);
    picked.push_back(p.decide(v, rng));
    picked.push_back(p.last().best);
  }
  EXPECT_EQ(picked[0], picked[2]);
  EXPECT_EQ(picked[1], picked[3]);
}

namespace {
// One decision of the tiny 8x8 planner (16 plans of 6 actions) on a belief whose top half has been
// seen once (less to learn there), ranked by `ranking`.
struct RankedDecision {
  ActionTable actions{Grid{8, 8}, 3};
  KalmanBelief belief{64, 0.35};
  int action = -1;
  DiffusionPlannerPolicy::Decision decision;
  explicit RankedDecision(const PlanRanking& ranking, int workers = 1) {
    for (int c = 0; c < 32; ++c) belief.observe(c, 0.0);
    const CostModel cost;
    const AgentView v{actions, belief, cost, 0, 1, 3, 0.0, 0};
    SamplerOptions o;
    o.samples = 16;
    o.steps = 4;
    o.workers = workers;
    DiffusionPlannerPolicy p(tiny_models(8, 8, 6), actions, o, 1.0, ranking);
    Rng rng(2);
    action = p.decide(v, rng);
    decision = p.last();
  }
};
}  // namespace

TEST(Planner, GainRankingExecutesThePlanThatLearnsTheMost) {
  // planner.return_weight 0, gain_weight 1: every score is the plan's closed-form gain under the
  // belief, and the executed plan is the one with the largest.
  PlanRanking ranking;
  ranking.return_weight = 0.0;
  ranking.gain_weight = 1.0;
  const RankedDecision r(ranking);
  const auto& d = r.decision;
  const int a = r.action;
  ASSERT_EQ(d.gains.size(), 16u);
  PlanGain gain(EigForm::kBernoulli);
  for (size_t i = 0; i < 16; ++i) {
    EXPECT_NEAR(d.gains[i], gain(r.belief, r.actions, d.actions.data() + i * 6, 6), 1e-12);
    EXPECT_DOUBLE_EQ(d.scores[i], d.gains[i]);
  }
  EXPECT_EQ(d.best, select_best(d.gains));
  EXPECT_EQ(a, d.actions[size_t(d.best) * 6]);
}

TEST(Planner, RolloutRankingExecutesThePlanWhoseFirstActionRecoversSoonest) {
  // planner.return_weight 0, rollout_weight 1: every score is minus the expected measurements to
  // recovery of the plan's first action (greedy EIG after it), the same for plans that share it.
  PlanRanking ranking;
  ranking.return_weight = 0.0;
  ranking.rollout_weight = 1.0;
  ranking.rollout.samples = 8;
  const RankedDecision r(ranking);
  const auto& d = r.decision;
  const int a = r.action;
  ASSERT_EQ(d.rollout_measurements.size(), 16u);
  for (size_t i = 0; i < 16; ++i) {
    EXPECT_DOUBLE_EQ(d.scores[i], -d.rollout_measurements[i]);
    for (size_t j = 0; j < 16; ++j) {
      if (d.actions[i * 6] == d.actions[j * 6]) {
        EXPECT_EQ(d.rollout_measurements[i], d.rollout_measurements[j]);
      }
    }
  }
  EXPECT_EQ(d.best, select_best(d.scores));
  EXPECT_EQ(a, d.actions[size_t(d.best) * 6]);
}

TEST(Planner, RolloutRankingScoresTheSameOnOneAndOnThreeWorkers) {
  // The rollouts of the distinct first actions are spread over the sampler's workers; each count
  // depends only on the action, the draw and the decision's draws, so the decision is the one of
  // a single worker.
  PlanRanking ranking;
  ranking.return_weight = 0.0;
  ranking.rollout_weight = 1.0;
  ranking.rollout.samples = 20;  // not a whole number of the workers' blocks
  const RankedDecision one(ranking, 1), three(ranking, 3);
  EXPECT_EQ(one.decision.actions, three.decision.actions);
  EXPECT_EQ(one.decision.rollout_measurements, three.decision.rollout_measurements);
  EXPECT_EQ(one.action, three.action);
  std::set<double> distinct(one.decision.rollout_measurements.begin(), one.decision.rollout_measurements.end());
  EXPECT_GT(distinct.size(), 1u) << "the plans' first actions should differ in value";
}
