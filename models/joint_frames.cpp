#include "models/joint_frames.h"

namespace cdas {

torch::Tensor normalised_state(const torch::Tensor& s, double sigma) {
  auto mean = s.select(-3, 0) * 2.0 - 1.0;
  auto var = s.select(-3, 1) * (2.0 / (sigma * sigma)) - 1.0;
  return torch::stack({mean, var}, -3);
}

torch::Tensor joint_frames(const torch::Tensor& states, const torch::Tensor& plan, double sigma) {
  const auto B = states.size(0), H = states.size(1), R = states.size(3), C = states.size(4);
  auto x = torch::cat({normalised_state(states, sigma), plan.unsqueeze(2)}, 2);  // [B, H, 3, R, C]
  return x.reshape({B, H * kJointChannels, R, C});
}

torch::Tensor joint_actions(const torch::Tensor& x) {
  const auto B = x.size(0), H = x.size(1) / kJointChannels;
  return x.reshape({B, H, kJointChannels, x.size(2), x.size(3)}).select(2, 2);
}

torch::Tensor joint_means(const torch::Tensor& x) {
  const auto B = x.size(0), H = x.size(1) / kJointChannels;
  return (x.reshape({B, H, kJointChannels, x.size(2), x.size(3)}).select(2, 0) + 1.0) * 0.5;
}

torch::Tensor inpaint_normalised(torch::Tensor x, const torch::Tensor& normalised) {
  x.narrow(1, 0, 2).copy_(normalised.expand({x.size(0), 2, x.size(2), x.size(3)}));
  return x;
}

torch::Tensor inpaint_state(torch::Tensor x, const torch::Tensor& state, double sigma) {
  return inpaint_normalised(std::move(x), normalised_state(state, sigma));
}

}  // namespace cdas
