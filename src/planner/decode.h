// Decoding generated plans into executable actions. Each frame becomes the valid action whose
// {-1,+1} mask is closest (largest correlation, i.e. smallest squared distance); where several
// actions share that mask (1 x n grids), the one nearest the agent's current position.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "sim/actions.h"

namespace cdas {

class ActionDecoder {
 public:
  explicit ActionDecoder(const ActionTable& actions);
  // frames [N, H, R, C] -> action ids [N, H]; travel [N] in cells from `position` along the plan.
  void decode(const torch::Tensor& frames, int position, std::vector<int>& actions, std::vector<double>& travel) const;
  // The {-1,+1} frames of decoded plans [N, H, R, C].
  torch::Tensor frames_of(const std::vector<int>& actions, int n_plans, int horizon) const;
  int groups() const { return static_cast<int>(members_.size()); }

 private:
  const ActionTable& actions_;
  torch::Tensor unique_masks_;             // [G, n] in {-1, +1}
  std::vector<std::vector<int>> members_;  // actions of each distinct mask
  torch::Tensor action_masks_;             // [A, n] in {-1, +1}
};

}  // namespace cdas
