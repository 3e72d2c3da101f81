// `diffuser`: Janner et al.'s planner on joint state-action plans (models/joint_frames.h).
// N plans of H frames (belief mean, variance, action) are sampled with the current belief
// inpainted into frame 0 and guided by gradient steps of the value model on x_t; the plan with
// the highest value V(s, plan, 0) is kept, its action channels decoded, its first action
// executed; replan every step. The generated belief channels are what the model expects to see:
// `last()` keeps them for `cdas explain optimism-bias`.
#pragma once

#include <memory>
#include <vector>

#include "planner/decode.h"
#include "planner/guided_sampler.h"
#include "sim/policy.h"
#include "planner/planner_config.h"

namespace cdas {

class DiffuserPolicy final : public Policy {
 public:
  DiffuserPolicy(std::shared_ptr<const PlanModel> trajectory, std::shared_ptr<const PlanModel> value,
                 const ActionTable& actions, SamplerOptions options);
  int decide(const AgentView& view, Rng& rng) override;

  struct Decision {
    std::vector<int> actions;          // the kept plan's decoded actions [H]
    torch::Tensor means;               // its generated belief means [H, R, C] (frame 0 = the inpainted s_t)
    double value = 0;
  };
  const Decision& last() const { return last_; }

 private:
  std::shared_ptr<const PlanModel> trajectory_, value_;
  ActionDecoder decoder_;
  GuidedSampler sampler_;
  Decision last_;
};

class SharedModels;
// The Diffuser models of a config (diffuser.trajectory, diffuser.value) from `store`, checked
// against its world.
std::pair<std::shared_ptr<const PlanModel>, std::shared_ptr<const PlanModel>> load_diffuser_models(const PlannerLayerConfig& config,
                                                                                                  SharedModels& store);
SamplerOptions diffuser_sampler_options(const PlannerLayerConfig& config, const PlanModel& trajectory);

}  // namespace cdas
