#include "planner/diffusion_policy.h"

#include <ATen/CPUGeneratorImpl.h>

#include "planner/planner_config.h"
#include "planner/learned.h"
#include "models/compute.h"

namespace cdas {

namespace {
SamplerOptions unguided(int steps, bool clip) {
  SamplerOptions o;
  o.samples = 1;
  o.steps = steps;
  o.alpha = 0;
  o.guidance = GuidanceMode::kNone;
  o.clip = clip;
  return o;
}
}  // namespace

DiffusionPolicy::DiffusionPolicy(std::shared_ptr<const PlanModel> model, const ActionTable& actions, int steps,
                                 int n_action_steps)
    : model_(std::move(model)),
      decoder_(actions),
      sampler_(*model_, std::nullopt, std::nullopt, unguided(steps, model_->spec.clip)),
      n_action_steps_(n_action_steps) {}

int DiffusionPolicy::decide(const AgentView& view, Rng& rng) {
  if (queue_.empty()) {
    torch::NoGradGuard no_grad;
    auto state = agent_state(view.belief, view.actions, view.position, model_->spec.state_channels());
    const torch::Device device = model_->module->parameters().front().device();
    at::Generator gen = at::detail::createCPUGenerator(rng.next_u64());
    const torch::Tensor plans = sampler_.sample(state.to(device), gen).cpu().contiguous();
    std::vector<double> travel;
    decoder_.decode(plans, view.position, plan_, travel);
    const int n = std::min<int>(n_action_steps_, static_cast<int>(plan_.size()));
    queue_.assign(plan_.begin(), plan_.begin() + n);
  }
  const int a = queue_.front();
  queue_.pop_front();
  return a;
}

void register_diffusion_policy_policy(PolicyRegistry& registry) {
  auto store = std::make_shared<SharedModels>();
  registry.add("diffusion_policy", learned_policy_summary("diffusion_policy"),
               [store](const PolicyContext& ctx) -> std::unique_ptr<Policy> {
                 set_compute_threads(1);
                 const auto& c = ctx.config_as<PlannerLayerConfig>();
                 auto model = store->get(c, "diffusion_policy.checkpoint", c.diffusion_policy.checkpoint, "trajectory");
                 if (c.diffusion_policy.steps > model->spec.diffusion_steps)
                   throw ConfigError(c.source + ": key 'diffusion_policy.steps': " +
                                     std::to_string(c.diffusion_policy.steps) + " sampling steps, but '" +
                                     c.diffusion_policy.checkpoint + "' was trained with " +
                                     std::to_string(model->spec.diffusion_steps));
                 return std::make_unique<DiffusionPolicy>(model, ctx.actions, c.diffusion_policy.steps,
                                                          c.diffusion_policy.n_action_steps);
               });
}

}  // namespace cdas
