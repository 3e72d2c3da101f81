// rho_theta: predicts the clean plan from a noised one, ||tau - rho(s, tau_t, t)||^2, t uniform.
// With diffusion.prediction: epsilon (Diffusion Policy) it predicts the noise instead,
// ||eps - eps_theta(s, tau_t, t)||^2.
#include "trainers/family.h"
#include "trainers/train_config.h"

namespace cdas {

Noised noised(const NoiseSchedule& schedule, const torch::Tensor& x0, at::Generator& gen, const BatchSlice& slice) {
  const std::int64_t B = x0.size(0);
  const std::int64_t total = slice.total > 0 ? slice.total : B;
  auto sizes = x0.sizes().vec();
  sizes[0] = total;
  auto t = torch::randint(0, schedule.size(), {total}, gen, torch::TensorOptions().dtype(torch::kInt64));
  auto noise = torch::randn(sizes, gen, torch::TensorOptions().dtype(torch::kFloat32));
  if (total != B) {
    t = t.narrow(0, slice.offset, B);
    noise = noise.narrow(0, slice.offset, B).contiguous();
  }
  noise = noise.to(x0.device());
  t = t.to(x0.device());
  return {schedule.q_sample(x0, t, noise), t, noise};
}

std::vector<torch::optim::OptimizerParamGroup> ModelFamily::param_groups(PlanModel& model) const {
  std::vector<torch::Tensor> params;
  for (const auto& p : model.module->parameters())
    if (p.requires_grad()) params.push_back(p);
  return {torch::optim::OptimizerParamGroup(params)};
}

torch::optim::AdamW make_optimizer(const ModelFamily& family, PlanModel& model, const TrainConfig& t) {
  return torch::optim::AdamW(family.param_groups(model),
                             torch::optim::AdamWOptions(t.lr).weight_decay(t.weight_decay).betas({t.beta1, t.beta2}));
}

torch::Tensor ModelFamily::train_step(PlanModel& model, const PlanWindow& batch, at::Generator& gen,
                                      torch::optim::Optimizer& optimizer, double grad_clip,
                                      const GradientSync& sync) const {
  optimizer.zero_grad();
  torch::Tensor l = loss(model, batch, gen);
  l.backward();
  if (sync) sync(optimizer);
  if (grad_clip > 0) torch::nn::utils::clip_grad_norm_(model.module->parameters(), grad_clip);
  optimizer.step();
  return l.detach();
}

namespace {

class TrajectoryFamily final : public ModelFamily {
 public:
  explicit TrajectoryFamily(const TrainLayerConfig& c)
      : schedule_(c.diffusion.steps, parse_schedule(c.diffusion.schedule)),
        epsilon_(c.diffusion.prediction == "epsilon") {}
  torch::Tensor loss(PlanModel& model, const PlanWindow& b, at::Generator& gen) const override {
    const Noised n = noised(schedule_, b.plan, gen, b.slice);
    const auto state = model_state(model.spec, b.state, b.position);
    auto out = model.forward(state, n.xt, n.t.to(torch::kFloat32));
    return torch::mse_loss(out, epsilon_ ? n.noise : b.plan);
  }

 private:
  NoiseSchedule schedule_;
  bool epsilon_;
};

}  // namespace

std::unique_ptr<ModelFamily> make_trajectory_family(const TrainLayerConfig& c) { return std::make_unique<TrajectoryFamily>(c); }

std::unique_ptr<ModelFamily> make_family(const TrainLayerConfig& c) {
  if (c.train.model == "trajectory") return make_trajectory_family(c);
  if (c.train.model == "return") return make_return_family(c);
  if (c.train.model == "iql") return make_iql_family(c);
  if (c.train.model == "diffuser") return make_diffuser_family(c, false);
  if (c.train.model == "diffuser_value") return make_diffuser_family(c, true);
  return make_distance_family(c);
}

}  // namespace cdas
