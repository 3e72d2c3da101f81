// The trajectory model rho_theta: a 2D U-Net over a plan of H action frames (the frames are the
// channels), conditioned by FiLM on [diffusion-step embedding, encoded belief]. It predicts the
// clean plan x0 (rho, the paper's loss) or the noise epsilon (Diffusion Policy; spec.prediction),
// with the same network. One-row grids (1 x n) use (1, 3) kernels and (1, 2) strides. UNetReturn is the
// paper's U-Net alternative for the return model nu: the encoder half, pooled to a scalar.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "models/layers.h"

namespace cdas {

struct UNet2dOptions {
  UNet2dOptions(int64_t horizon, int64_t rows, int64_t cols) : horizon_(horizon), rows_(rows), cols_(cols) {}
  TORCH_ARG(int64_t, horizon);
  TORCH_ARG(int64_t, rows);
  TORCH_ARG(int64_t, cols);
  TORCH_ARG(int64_t, width) = 32;
  TORCH_ARG(std::vector<int64_t>, multipliers) = std::vector<int64_t>{1, 2};
  TORCH_ARG(int64_t, time_dim) = 32;
  TORCH_ARG(int64_t, state_dim) = 64;
  TORCH_ARG(int64_t, groups) = 8;
  TORCH_ARG(double, sigma) = 0.0625;  // the belief's variance is fed as var / sigma^2
  // Channels per plan frame: 1 (action masks) or 3 (Diffuser's joint mean, variance, action).
  TORCH_ARG(int64_t, frame_channels) = 1;
  // State channels after the belief's mean and variance (the acting agent's cell, one-hot; then the
  // per-action gain maps): the belief encoder reads them, and they are stacked onto the plan frames
  // the first block sees, so a plan can start near the agent and on the actions that gain most.
  TORCH_ARG(int64_t, extra_state_channels) = 0;
};

// Throws std::invalid_argument when the grid cannot be halved (levels - 1) times.
void check_unet_grid(const UNet2dOptions& o);

// Encodes the belief s = [mean; var] (2 x rows x cols), with the agent's cell as a third channel
// when channels = 3, into a vector.
class StateEncoderImpl : public torch::nn::Cloneable<StateEncoderImpl> {
 public:
  StateEncoderImpl(int64_t cells, int64_t dim, double sigma, int64_t channels = 2);
  void reset() override;
  torch::Tensor forward(const torch::Tensor& state);
  int64_t cells, dim, channels;
  double sigma;
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(StateEncoder);

class UNet2dImpl : public torch::nn::Cloneable<UNet2dImpl> {
 public:
  explicit UNet2dImpl(const UNet2dOptions& options);
  void reset() override;
  // state [B,2+E,R,C] (E = extra_state_channels), x [B,H*F,R,C], t [B] (diffusion step, float) ->
  // prediction [B,H*F,R,C] (F = frame_channels)
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t);
  UNet2dOptions options;
  TimeEmbedding time{nullptr};
  StateEncoder state_encoder{nullptr};
  torch::nn::ModuleList down_blocks{nullptr}, down_samples{nullptr}, mid{nullptr}, up_blocks{nullptr}, up_samples{nullptr};
  torch::nn::Conv2d final_conv{nullptr}, out_conv{nullptr};
  torch::nn::GroupNorm final_norm{nullptr};
};
TORCH_MODULE(UNet2d);

struct UNetReturnOptions {
  explicit UNetReturnOptions(UNet2dOptions unet) : unet_(std::move(unet)) {}
  TORCH_ARG(UNet2dOptions, unet);
};

class UNetReturnImpl : public torch::nn::Cloneable<UNetReturnImpl> {
 public:
  explicit UNetReturnImpl(const UNetReturnOptions& options);
  void reset() override;
  // -> [B] predicted return, in target units (the normalisation buffers undo the scaling)
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t);
  UNetReturnOptions options;
  TimeEmbedding time{nullptr};
  StateEncoder state_encoder{nullptr};
  torch::nn::ModuleList blocks{nullptr}, samples{nullptr};
  torch::nn::Linear head1{nullptr}, head2{nullptr};
  torch::Tensor target_mean, target_std;
};
TORCH_MODULE(UNetReturn);

}  // namespace cdas
