// Builds the network of a model family from its architecture spec (models/spec.h).
#pragma once

#include <torch/torch.h>

#include <functional>
#include <memory>

#include "models/spec.h"

namespace cdas {

// A built network: its module (for parameters, buffers and serialisation) and a forward over
// (state [B,2,R,C] or [B,3,R,C], plan [B,H,R,C], step [B]) -> [B,H,R,C] (trajectory) or [B] (return, distance);
// iql: actor logits [B, A] from the state alone (plan and step are ignored).
struct PlanModel {
  ModelSpec spec;
  std::shared_ptr<torch::nn::Module> module;
  std::function<torch::Tensor(const torch::Tensor&, const torch::Tensor&, const torch::Tensor&)> forward;
  // Output normalisation of scalar models (target = raw * std + mean); null for trajectory.
  torch::Tensor target_mean, target_std;
};

// forward takes a state of at least spec.state_channels() channels and reads the first that many;
// fewer throw std::invalid_argument naming the spec's state.
PlanModel make_model(const ModelSpec& spec);

// belief [B,2,R,C] and the agent's cell (row-major index) [B] -> [B,3,R,C], the third channel
// one-hot at the cell: the state of a belief_position model.
torch::Tensor append_position(const torch::Tensor& belief, const torch::Tensor& position);

// state [B,S,R,C] (S >= 2, mean and variance first) -> [B,S+4,R,C], the four per-action gain maps
// of policies/gain_maps.h appended, computed from the mean and variance under noise sigma.
torch::Tensor append_gain_maps(const torch::Tensor& state, double sigma, int fov_depth);

// What a model of this spec reads, from the belief [B,2,R,C] and the agent's cell [B]: the
// belief, plus the cell (belief_position), plus the gain maps (belief_position_gain).
torch::Tensor model_state(const ModelSpec& spec, const torch::Tensor& belief, const torch::Tensor& position);

}  // namespace cdas
