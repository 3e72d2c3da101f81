// `diffusion_policy`: behaviour cloning with a plan denoiser (Chi et al.): one plan of H frames
// sampled from the belief without guidance (DDPM, noise prediction, all training steps unless
// diffusion_policy.steps respaces), decoded to actions; the first n_action_steps are executed,
// then a new plan is drawn.
#pragma once

#include <deque>
#include <memory>

#include "planner/decode.h"
#include "planner/guided_sampler.h"
#include "sim/policy.h"

namespace cdas {

class DiffusionPolicy final : public Policy {
 public:
  DiffusionPolicy(std::shared_ptr<const PlanModel> model, const ActionTable& actions, int steps, int n_action_steps);
  int decide(const AgentView& view, Rng& rng) override;
  // The last plan drawn, decoded (for tests and tools).
  const std::vector<int>& last_plan() const { return plan_; }

 private:
  std::shared_ptr<const PlanModel> model_;
  ActionDecoder decoder_;
  GuidedSampler sampler_;
  int n_action_steps_;
  std::deque<int> queue_;
  std::vector<int> plan_;
};

}  // namespace cdas
