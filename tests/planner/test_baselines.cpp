// The learned baselines: IQL's losses and updates, Diffusion Policy's noise-prediction training
// and sampling, Diffuser's joint state-action frames and guidance.
#include <gtest/gtest.h>

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config/config.h"
#include "models/joint_frames.h"
#include "models/iql.h"
#include "planner/diffuser.h"
#include "planner/diffusion_policy.h"
#include "planner/iql.h"
#include "sim/team.h"
#include "tiny_models.h"
#include "tiny_run.h"
#include "models/checkpoint.h"
#include "trainers/family.h"
#include "trainers/trainer.h"

using namespace cdas;
using test_util::TinyRun;
using test_util::val_losses;
namespace fs = std::filesystem;

namespace {

ModelSpec iql_spec(int rows, int cols, int actions) {
  ModelSpec s;
  s.family = "iql";
  s.arch = "mlp";
  s.rows = rows;
  s.cols = cols;
  s.actions = actions;
  s.mlp = {16, 16};
  return s;
}

// A hand-made batch of 3 transitions on a 1x4 grid (6 actions).
PlanWindow tiny_transitions() {
  torch::manual_seed(5);
  PlanWindow b;
  b.state = torch::rand({3, 2, 1, 4});
  b.states = torch::stack({b.state, torch::rand({3, 2, 1, 4})}, 1);  // [3, 2 steps, 2, 1, 4]
  b.actions = torch::tensor({{0, 1}, {4, 2}, {5, 0}}, torch::kInt64);
  b.rewards = torch::tensor({{1.0f, 0.0f}, {-1.0f, 0.0f}, {0.5f, 0.0f}});
  return b;
}

Config iql_config() {
  Config c = parse_config("grid: {rows: 1, cols: 4}\nwindows: {horizon: 2, gamma: 0.9}\n", "t");
  c.train.model = "iql";
  c.train.grad_clip = 0;
  c.train.lr = 1e-2;
  return c;
}

}  // namespace

TEST(Iql, ExpectileLossIsAsymmetric) {
  // tau = 0.7: positive errors weigh 0.7, negative ones 0.3.
  EXPECT_NEAR(iql_expectile_loss(torch::tensor({2.0, -1.0}, torch::kFloat64), 0.7).item<double>(), (0.7 * 4 + 0.3 * 1) / 2, 1e-12);
  EXPECT_NEAR(iql_expectile_loss(torch::tensor({1.0}, torch::kFloat64), 0.7).item<double>(), 0.7, 1e-12);
  EXPECT_NEAR(iql_expectile_loss(torch::tensor({-1.0}, torch::kFloat64), 0.7).item<double>(), 0.3, 1e-12);
  EXPECT_NEAR(iql_expectile_loss(torch::tensor({-1.0, 1.0}, torch::kFloat64), 0.5).item<double>(), 0.5, 1e-12);  // tau 1/2: MSE / 2
}

TEST(Iql, AdvantageWeightsAreCapped) {
  auto w = iql_advantage_weights(torch::tensor({0.0, 1.0, 10.0, -1.0}, torch::kFloat64), 3.0, 100.0);
  EXPECT_NEAR(w[0].item<double>(), 1.0, 1e-12);
  EXPECT_NEAR(w[1].item<double>(), std::exp(3.0), 1e-9);
  EXPECT_NEAR(w[2].item<double>(), 100.0, 1e-12);
  EXPECT_NEAR(w[3].item<double>(), std::exp(-3.0), 1e-12);
}

TEST(Iql, LossesMatchAHandComputation) {
  const Config c = iql_config();
  PlanModel m = make_model(iql_spec(1, 4, 6));
  auto& n = *dynamic_cast<IqlNetworksImpl*>(m.module.get());
  const PlanWindow b = tiny_transitions();
  at::Generator gen = at::detail::createCPUGenerator(1);
  const double got = make_family(c)->loss(m, b, gen).item<double>();

  torch::NoGradGuard g;
  const auto f = n.features(b.state), f1 = n.features(b.states.select(1, 1));
  const auto q1t = n.q1_target->forward(f), q2t = n.q2_target->forward(f), v = n.value(f), v1 = n.value(f1);
  const auto q1 = n.q1->forward(f), q2 = n.q2->forward(f);
  const auto logp = torch::log_softmax(n.actor->forward(f), 1);
  double lv = 0, la = 0, lq = 0;
  for (int i = 0; i < 3; ++i) {
    const int64_t a = b.actions[i][0].item<int64_t>();
    const double tq = std::min(q1t[i][a].item<double>(), q2t[i][a].item<double>());
    const double u = tq - v[i].item<double>();
    lv += (u > 0 ? 0.7 : 0.3) * u * u / 3;
    la += -std::min(std::exp(3.0 * u), 100.0) * logp[i][a].item<double>() / 3;
    const double target = b.rewards[i][0].item<double>() + 0.9 * v1[i].item<double>();
    lq += (std::pow(q1[i][a].item<double>() - target, 2) + std::pow(q2[i][a].item<double>() - target, 2)) / 3;
  }
  EXPECT_NEAR(got, lv + la + lq, 1e-4 * (1 + std::abs(got)));
}

TEST(Iql, StepUpdatesEachNetworkAndMovesTargetsByThePolyakRate) {
  Config c = iql_config();
  c.iql.polyak = 0.25;
  c.iql.temperature = 0;  // advantage weights 1: the actor's gradient does not vanish for an unlucky init
  torch::manual_seed(8);
  PlanModel m = make_model(iql_spec(1, 4, 6));
  auto& n = *dynamic_cast<IqlNetworksImpl*>(m.module.get());
  auto family = make_family(c);
  torch::optim::AdamW opt(family->param_groups(m), torch::optim::AdamWOptions(c.train.lr).weight_decay(0));
  auto snapshot = [](const torch::nn::Sequential& s) {
    std::vector<torch::Tensor> out;
    for (const auto& p : s->parameters()) out.push_back(p.detach().clone());
    return out;
  };
  const auto q1_0 = snapshot(n.q1), t1_0 = snapshot(n.q1_target), v_0 = snapshot(n.v), a_0 = snapshot(n.actor);
  EXPECT_TRUE(torch::equal(q1_0[0], t1_0[0]));  // targets start as copies
  at::Generator gen = at::detail::createCPUGenerator(1);
  family->train_step(m, tiny_transitions(), gen, opt, 0);
  const auto q1_1 = snapshot(n.q1), t1_1 = snapshot(n.q1_target), v_1 = snapshot(n.v), a_1 = snapshot(n.actor);
  EXPECT_FALSE(torch::equal(q1_0[0], q1_1[0])) << "Q1";
  EXPECT_FALSE(torch::equal(v_0[0], v_1[0])) << "V";
  EXPECT_FALSE(torch::equal(a_0[0], a_1[0])) << "actor";
  for (size_t i = 0; i < t1_1.size(); ++i)
    EXPECT_TRUE(torch::allclose(t1_1[i], 0.75 * t1_0[i] + 0.25 * q1_1[i], 1e-6, 1e-7)) << i;
  for (const auto& p : n.q1_target->parameters()) EXPECT_FALSE(p.requires_grad());
}

TEST(Iql, TrainedPolicyPicksValidActions) {
  TinyRun run("iql", "iql");
  test_util::make_tiny_iql(run.config);
  TrainOptions o;
  o.progress = false;
  const TrainSummary s = train_model(run.config, o);
  EXPECT_EQ(s.steps, 60);
  auto model = std::make_shared<const PlanModel>(load_model(run.config.train.out, "iql"));
  const ActionTable actions(Grid{1, 16}, 3);
  EXPECT_EQ(model->spec.actions, actions.size());
  KalmanBelief belief(16, 0.0625);
  CostModel cost;
  for (bool sample : {false, true}) {
    IqlPolicy policy(model, sample);
    Rng rng(3);
    for (int k = 0; k < 5; ++k) {
      const int a = policy.decide(AgentView{actions, belief, cost}, rng);
      EXPECT_GE(a, 0);
      EXPECT_LT(a, actions.size());
    }
  }
}

TEST(Iql, ResumeEqualsUninterruptedTraining) {
  // The three parameter groups' Adam states and the target critics come back from the checkpoint.
  TinyRun run("iql_resume", "iql");
  test_util::make_tiny_iql(run.config);
  test_util::expect_resume_equals_uninterrupted(run, "iql", 20, 10);
}

TEST(DiffusionPolicy, NoisePredictionLossFallsOnATinyRun) {
  TinyRun run("dp", "trajectory");
  run.config.diffusion.prediction = "epsilon";
  run.config.train.ema_power = 0.75;
  run.config.train.ema_decay = 0.9999;
  const auto losses = run.train_for_val_losses();
  ASSERT_GE(losses.size(), 3u);
  EXPECT_LT(losses.back(), losses.front());
  EXPECT_EQ(read_checkpoint_meta(run.config.train.out + "/checkpoint.pt").spec.prediction, "epsilon");
}

TEST(DiffusionPolicy, SamplesValidActionsAndExecutesTheFirstOnesOfAPlan) {
  ModelSpec spec = test_util::tiny_spec("trajectory", "unet", 8, 8, 4);
  spec.prediction = "epsilon";
  torch::manual_seed(2);
  auto model = std::make_shared<const PlanModel>(make_model(spec));
  const ActionTable actions(Grid{8, 8}, 3);
  KalmanBelief belief(64, 0.0625);
  CostModel cost;
  DiffusionPolicy policy(model, actions, 16, 3);
  Rng rng(9);
  std::vector<int> taken;
  std::vector<int> plan;
  for (int k = 0; k < 3; ++k) {
    taken.push_back(policy.decide(AgentView{actions, belief, cost}, rng));
    if (k == 0) plan = policy.last_plan();
  }
  ASSERT_EQ(plan.size(), 4u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(taken[size_t(k)], plan[size_t(k)]);  // no new plan within n_action_steps
  for (int a : plan) {
    EXPECT_GE(a, 0);
    EXPECT_LT(a, actions.size());
  }
  policy.decide(AgentView{actions, belief, cost}, rng);  // the fourth decision draws a new plan
  EXPECT_NE(policy.last_plan(), plan);
}

TEST(Diffuser, JointFramesRoundTrip) {
  torch::manual_seed(4);
  const double sigma = 0.2;
  auto states = torch::rand({2, 3, 2, 2, 4}) * torch::tensor({1.0, sigma * sigma}).view({1, 1, 2, 1, 1});
  auto plan = torch::randint(0, 2, {2, 3, 2, 4}).to(torch::kFloat32) * 2 - 1;
  auto x = joint_frames(states, plan, sigma);
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{2, 9, 2, 4}));
  EXPECT_TRUE(torch::equal(joint_actions(x), plan));
  EXPECT_TRUE(torch::allclose(joint_means(x), states.select(2, 0), 1e-6, 1e-6));
  EXPECT_LE(x.max().item<double>(), 1.0 + 1e-6);
  EXPECT_GE(x.min().item<double>(), -1.0 - 1e-6);
  auto y = inpaint_state(torch::zeros({2, 9, 2, 4}), states.select(1, 0).select(0, 0).unsqueeze(0), sigma);
  EXPECT_TRUE(torch::allclose(y.narrow(1, 0, 2)[1], x.narrow(1, 0, 2)[0], 1e-6, 1e-6));
  EXPECT_EQ(y.narrow(1, 2, 7).abs().sum().item<double>(), 0.0);
}

namespace {
struct TinyDiffuser {
  std::shared_ptr<const PlanModel> trajectory, value;
  TinyDiffuser() {
    ModelSpec t = test_util::tiny_spec("diffuser", "unet", 8, 8, 4);
    t.frame_channels = 3;
    ModelSpec v = test_util::tiny_spec("diffuser_value", "unet", 8, 8, 4);
    v.frame_channels = 3;
    torch::manual_seed(6);
    trajectory = std::make_shared<const PlanModel>(make_model(t));
    value = std::make_shared<const PlanModel>(make_model(v));
  }
};
SamplerOptions diffuser_options(double scale) {
  SamplerOptions o;
  o.samples = 6;
  o.steps = 8;
  o.alpha = scale;
  o.guidance = GuidanceMode::kDiffuser;
  o.t_stopgrad = 0;
  o.value_at_step = true;
  return o;
}
}  // namespace

TEST(Diffuser, ProducesStateChannelsForEveryFrameAndValidActions) {
  TinyDiffuser m;
  const ActionTable actions(Grid{8, 8}, 3);
  KalmanBelief belief(64, 0.0625);
  CostModel cost;
  DiffuserPolicy policy(m.trajectory, m.value, actions, diffuser_options(10.0));
  Rng rng(1);
  const int a = policy.decide(AgentView{actions, belief, cost}, rng);
  EXPECT_GE(a, 0);
  EXPECT_LT(a, actions.size());
  const auto& d = policy.last();
  ASSERT_EQ(d.actions.size(), 4u);
  ASSERT_EQ(d.means.sizes(), (std::vector<int64_t>{4, 8, 8}));
  EXPECT_TRUE(torch::isfinite(d.means).all().item<bool>());
  // Frame 0 is the inpainted belief; the later frames are generated, not copies of it.
  EXPECT_NEAR(d.means[0].mean().item<double>(), 1.0 / 64, 1e-6);
  EXPECT_GT((d.means[2] - d.means[0]).abs().max().item<double>(), 1e-3);
}

TEST(Diffuser, GuidanceChangesTheSamples) {
  TinyDiffuser m;
  auto state = torch::stack({torch::full({8, 8}, 1.0f / 64), torch::full({8, 8}, 0.0625f * 0.0625f)});
  auto run = [&](double scale) {
    GuidedSampler sampler(*m.trajectory, *m.value, std::nullopt, diffuser_options(scale));
    at::Generator gen = at::detail::createCPUGenerator(11);
    return sampler.sample(state, gen, nullptr, [&](torch::Tensor x) { return inpaint_state(std::move(x), state, 0.0625); });
  };
  const auto plain = run(0.0), again = run(0.0), guided = run(50.0);
  EXPECT_TRUE(torch::equal(plain, again));
  EXPECT_GT((guided - plain).abs().max().item<double>(), 1e-4);
  // Inpainting holds under guidance too.
  EXPECT_TRUE(torch::allclose(guided.narrow(1, 0, 2), plain.narrow(1, 0, 2)));
}
