// Diffuser's joint state-action plans (Janner et al. 2022) in our frame layout: frame h of a plan
// has three channels, the belief mean and variance before action h and that action's mask, all
// in [-1, 1] (mean: 2m - 1; variance: 2v / sigma^2 - 1; mask: {-1, +1}). A plan of H frames is a
// [B, 3H, R, C] tensor, channel 3h + {0, 1, 2}. Conditioning on the current belief is Diffuser's
// inpainting: the state channels of frame 0 are overwritten with s_t.
#pragma once

#include <torch/torch.h>

namespace cdas {

constexpr int kJointChannels = 3;

// states [B, H, 2, R, C] (raw mean, variance), plan [B, H, R, C] in {-1, +1} -> [B, 3H, R, C]
torch::Tensor joint_frames(const torch::Tensor& states, const torch::Tensor& plan, double sigma);
// x [B, 3H, R, C] -> action channels [B, H, R, C]
torch::Tensor joint_actions(const torch::Tensor& x);
// x [B, 3H, R, C] -> the generated belief means, back in belief units [B, H, R, C]
torch::Tensor joint_means(const torch::Tensor& x);
// A raw state [..., 2, R, C] normalised as above.
torch::Tensor normalised_state(const torch::Tensor& state, double sigma);
// Overwrites frame 0's mean and variance channels of x [B, 3H, R, C] (in place) with an already
// normalised state ([2, R, C] or [B, 2, R, C]); returns x. Compute the normalised state once
// when inpainting repeatedly (every sampling step).
torch::Tensor inpaint_normalised(torch::Tensor x, const torch::Tensor& normalised);
// The same from a raw state [B, 2, R, C].
torch::Tensor inpaint_state(torch::Tensor x, const torch::Tensor& state, double sigma);

}  // namespace cdas
