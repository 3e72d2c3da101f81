// Building blocks shared by the CD-AS networks: diffusion-step embedding, FiLM and the
// conditional residual block (GroupNorm + Mish, FiLM between the two convolutions), following
// Diffusion Policy's ConditionalResidualBlock with 2D convolutions.
#pragma once

#include <torch/torch.h>

#include <array>
#include <utility>

namespace cdas {

// Sinusoidal embedding of a (possibly fractional) diffusion step, then Linear -> Mish -> Linear.
struct TimeEmbeddingOptions {
  explicit TimeEmbeddingOptions(int64_t dim) : dim_(dim) {}
  TORCH_ARG(int64_t, dim);
};

class TimeEmbeddingImpl : public torch::nn::Cloneable<TimeEmbeddingImpl> {
 public:
  explicit TimeEmbeddingImpl(const TimeEmbeddingOptions& options);
  void reset() override;
  torch::Tensor forward(const torch::Tensor& t);  // [B] -> [B, dim]
  TimeEmbeddingOptions options;
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(TimeEmbedding);

torch::Tensor sinusoidal_embedding(const torch::Tensor& t, int64_t dim);

// FiLM: (scale, shift) per channel from a condition vector; out = scale * x + shift (as in
// Diffusion Policy, without 1 + scale).
struct FiLMOptions {
  FiLMOptions(int64_t cond_dim, int64_t channels) : cond_dim_(cond_dim), channels_(channels) {}
  TORCH_ARG(int64_t, cond_dim);
  TORCH_ARG(int64_t, channels);
};

class FiLMImpl : public torch::nn::Cloneable<FiLMImpl> {
 public:
  explicit FiLMImpl(const FiLMOptions& options);
  void reset() override;
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& cond);  // x [B,C,H,W], cond [B,D]
  torch::Tensor scale_shift(const torch::Tensor& cond);                     // [B, 2, C]: (scale, shift)
  torch::Tensor scale_shift_of_activated(const torch::Tensor& mish_cond);   // the same from mish(cond)
  FiLMOptions options;
  torch::nn::Linear proj{nullptr};
};
TORCH_MODULE(FiLM);

struct ResidualBlockOptions {
  ResidualBlockOptions(int64_t in, int64_t out, int64_t cond_dim) : in_(in), out_(out), cond_dim_(cond_dim) {}
  TORCH_ARG(int64_t, in);
  TORCH_ARG(int64_t, out);
  TORCH_ARG(int64_t, cond_dim);
  TORCH_ARG(int64_t, groups) = 8;
  TORCH_ARG(bool, one_row) = false;  // 1 x n grids: (1, 3) kernels
};

class ResidualBlockImpl : public torch::nn::Cloneable<ResidualBlockImpl> {
 public:
  explicit ResidualBlockImpl(const ResidualBlockOptions& options);
  void reset() override;
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& cond);
  // forward(x, cond) given mish(cond), the FiLM input, which a network computes once for all its blocks
  torch::Tensor forward_activated(const torch::Tensor& x, const torch::Tensor& mish_cond);
  ResidualBlockOptions options;
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr}, skip{nullptr};
  torch::nn::GroupNorm norm1{nullptr}, norm2{nullptr};
  FiLM film{nullptr};
};
TORCH_MODULE(ResidualBlock);

// The belief as network input: state [B, 2, R, C] -> [B, 2 R C] = [mean; var / sigma^2] (mean in
// [0, 1], variance in (0, 1]). Channels past the second (the agent's cell) are passed as they are.
torch::Tensor scaled_belief(const torch::Tensor& state, double sigma);

// Mish, x * tanh(softplus(x)), as x * n / (n + 2) with n = e^x (e^x + 2): one vectorised exp
// instead of ATen 1.13's CPU kernel (exp, log1p and tanh per element, ~3x slower here, and the
// largest cost of the U-Net's forward). Same values to float rounding; its own backward.
// CUDA tensors use torch::mish.
torch::Tensor mish(const torch::Tensor& x);

// mish(GroupNorm(x)) * scale + shift + residual (scale/shift [B, C] and residual optional:
// undefined tensors). On the CPU, without gradients (the planner's trajectory forward), one fused pass
// per sample instead of five to eight ATen passes; in training (the norm's weights take gradients),
// the same pass keeping each group's statistics and one fused backward pass for every input.
// Otherwise (CUDA; guidance gradients through a loaded model) the ATen operations, the same arithmetic
// as mish(norm(x)) * scale + shift + residual.
torch::Tensor group_norm_mish(const torch::Tensor& x, const torch::nn::GroupNormImpl& norm, const torch::Tensor& scale,
                              const torch::Tensor& shift, const torch::Tensor& residual);

// A ConvTranspose2d with kernel 4, stride 2, padding 1 on each upsampled axis (kernel 1, stride 1,
// padding 0 on a one-row grid's rows). Without gradients on the CPU it runs as a 3-tap convolution
// with one output channel per (channel, sub-pixel phase) followed by a pixel shuffle: the same
// sums (each output takes two taps per upsampled axis), but through oneDNN's batched convolution
// where LibTorch 1.13 takes its per-sample slow_conv_transpose2d for float transposed
// convolutions. Training (the module's weights take gradients) differentiates the same form;
// guidance through a loaded model and CUDA take the module's own forward.
torch::Tensor upsample_2x(torch::nn::ConvTranspose2dImpl& up, const torch::Tensor& x);

// A 2D convolution (groups 1, dilation 1, zero padding). On the CPU in float, where
// direct_conv_enabled() (models/cpu_isa.h) says so, it runs cdas's direct convolution
// (models/direct_conv.h): without gradients (the planners' trajectory forward, ranking), and in
// training (the weights take gradients; LibTorch's convolution backward). Otherwise, and for
// guidance gradients through a loaded model, torch::conv2d.
torch::Tensor conv2d(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                     std::array<int64_t, 2> stride, std::array<int64_t, 2> padding);
// A Conv2d module's forward through conv2d above when its options allow it (else the module's own).
torch::Tensor conv2d_forward(torch::nn::Conv2dImpl& conv, const torch::Tensor& x);

// Largest divisor of `channels` that is <= `groups` (GroupNorm needs a divisor).
int64_t group_count(int64_t channels, int64_t groups);

}  // namespace cdas
