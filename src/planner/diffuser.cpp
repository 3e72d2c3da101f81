#include "planner/diffuser.h"

#include <ATen/CPUGeneratorImpl.h>

#include "planner/planner_config.h"
#include "models/joint_frames.h"
#include "planner/learned.h"
#include "models/checkpoint.h"
#include "models/compute.h"

namespace cdas {

DiffuserPolicy::DiffuserPolicy(std::shared_ptr<const PlanModel> trajectory, std::shared_ptr<const PlanModel> value,
                               const ActionTable& actions, SamplerOptions options)
    : trajectory_(std::move(trajectory)),
      value_(std::move(value)),
      decoder_(actions),
      sampler_(*trajectory_, *value_, std::nullopt, options) {}

int DiffuserPolicy::decide(const AgentView& view, Rng& rng) {
  torch::NoGradGuard no_grad;
  const Grid& g = view.actions.grid();
  const double sigma = trajectory_->spec.sigma;
  const torch::Device device = trajectory_->module->parameters().front().device();
  auto state = belief_state(view.belief, g).to(device);
  at::Generator gen = at::detail::createCPUGenerator(rng.next_u64());
  const torch::Tensor s0 = normalised_state(state, sigma);  // inpainted after every sampling step
  const SampleCondition inpaint = [&](torch::Tensor x) { return inpaint_normalised(std::move(x), s0); };
  const torch::Tensor plans = sampler_.sample(state, gen, nullptr, inpaint);
  const int64_t N = plans.size(0);
  auto states = state.unsqueeze(0).expand({N, 2, g.rows, g.cols}).contiguous();
  auto values = value_->forward(states, plans, torch::zeros({N}, plans.options())).cpu().contiguous();
  const int64_t best = values.argmax().item<int64_t>();
  const torch::Tensor kept = plans.narrow(0, best, 1);
  std::vector<double> travel;
  decoder_.decode(joint_actions(kept).cpu().contiguous(), view.position, last_.actions, travel);
  last_.means = joint_means(kept).squeeze(0).cpu();
  last_.value = values[best].item<double>();
  return last_.actions.front();
}

std::pair<std::shared_ptr<const PlanModel>, std::shared_ptr<const PlanModel>> load_diffuser_models(const PlannerLayerConfig& c,
                                                                                                  SharedModels& store) {
  auto trajectory = store.get(c, "diffuser.trajectory", c.diffuser.trajectory, "diffuser");
  auto value = store.get(c, "diffuser.value", c.diffuser.value, "diffuser_value");
  if (value->spec.horizon != trajectory->spec.horizon)
    throw ConfigError(c.source + ": key 'diffuser.value': checkpoint horizon " + std::to_string(value->spec.horizon) +
                      " differs from the trajectory model's " + std::to_string(trajectory->spec.horizon));
  return {trajectory, value};
}

SamplerOptions diffuser_sampler_options(const PlannerLayerConfig& c, const PlanModel& trajectory) {
  if (c.diffuser.steps > trajectory.spec.diffusion_steps)
    throw ConfigError(c.source + ": key 'diffuser.steps': " + std::to_string(c.diffuser.steps) +
                      " sampling steps, but the model was trained with " + std::to_string(trajectory.spec.diffusion_steps));
  SamplerOptions o;
  o.samples = c.diffuser.samples;
  o.steps = c.diffuser.steps;
  o.alpha = c.diffuser.scale;
  o.guidance = GuidanceMode::kDiffuser;
  o.n_guide_steps = c.diffuser.n_guide_steps;
  o.t_stopgrad = c.diffuser.t_stopgrad;
  o.clip = trajectory.spec.clip;
  o.value_at_step = true;
  return o;
}

void register_diffuser_policy(PolicyRegistry& registry) {
  auto store = std::make_shared<SharedModels>();
  registry.add("diffuser", learned_policy_summary("diffuser"),
               [store](const PolicyContext& ctx) -> std::unique_ptr<Policy> {
                 set_compute_threads(1);
                 const auto& c = ctx.config_as<PlannerLayerConfig>();
                 auto [trajectory, value] = load_diffuser_models(c, *store);
                 return std::make_unique<DiffuserPolicy>(trajectory, value, ctx.actions, diffuser_sampler_options(c, *trajectory));
               });
}

}  // namespace cdas
