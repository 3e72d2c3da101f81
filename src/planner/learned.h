// Policies that need LibTorch (the planner layer, cdas_planner), one file each: diffusion_planner (das,
// cdas: the guided diffusion planner), iql, diffusion_policy, diffuser. What they share: the belief as
// the networks' state, checkpoints loaded once and checked against the config's world.
#pragma once

#include <torch/torch.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "models/factory.h"
#include "sim/policy.h"
#include "planner/catalog.h"
#include "planner/planner_config.h"

namespace cdas {

void register_diffusion_planner_policies(PolicyRegistry& registry);  // das, cdas
void register_iql_policy(PolicyRegistry& registry);
void register_diffusion_policy_policy(PolicyRegistry& registry);
void register_diffuser_policy(PolicyRegistry& registry);

// The belief as the networks' state [2, R, C]: per-cell mean, then variance.
torch::Tensor belief_state(const KalmanBelief& belief, const Grid& grid);
// belief_state plus the agent's cell, one-hot, as a third channel [3, R, C]: what a planner hands
// its models, each reading the channels its spec names (a belief model the first two).
torch::Tensor agent_state(const KalmanBelief& belief, const Grid& grid, int position);
// agent_state with `channels` >= 7: plus the four per-action gain maps [7, R, C], what a
// belief_position_gain model reads; 3 or fewer: agent_state.
torch::Tensor agent_state(const KalmanBelief& belief, const ActionTable& actions, int position, int channels);

// Throws ConfigError naming `key` and `path` when the model was trained for another grid or
// field of view; warns when its noise level differs.
void check_model_world(const PlannerLayerConfig& config, const PlanModel& model, const std::string& key, const std::string& path);

// Checkpoints (or bundles) loaded once per registry and shared by every agent and trial, moved
// to the config's device.
class SharedModels {
 public:
  std::shared_ptr<const PlanModel> get(const PlannerLayerConfig& config, const std::string& key, const std::string& path,
                                       const std::string& family);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const PlanModel>> loaded_;
};

}  // namespace cdas
