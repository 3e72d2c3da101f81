// The worked example of docs/extending.md: a return model in LibTorch's module style. It scores a
// plan of H action frames against the belief: each frame's cells weighted by a learned function of
// their mean and variance, summed over cells and discounted over the plan.
#pragma once

#include <torch/torch.h>

namespace cdas {

struct MeanGainReturnOptions {
  MeanGainReturnOptions(int64_t horizon) : horizon_(horizon) {}
  TORCH_ARG(int64_t, horizon);
  TORCH_ARG(int64_t, hidden) = 16;
};

class MeanGainReturnImpl : public torch::nn::Module {
 public:
  explicit MeanGainReturnImpl(MeanGainReturnOptions options) : options_(std::move(options)) { reset(); }

  void reset() {
    cell_ = register_module("cell", torch::nn::Sequential(torch::nn::Linear(2, options_.hidden()), torch::nn::Mish(),
                                                          torch::nn::Linear(options_.hidden(), 1)));
    discount_ = register_parameter("discount", torch::zeros({options_.horizon()}));
  }

  // state [B, 2, rows, cols] (mean, variance); plan [B, H, rows, cols] in {-1, 1}. Returns [B].
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& plan) {
    const auto b = state.size(0);
    const auto cells = state.flatten(2).transpose(1, 2);           // [B, n, 2]
    const auto value = cell_->forward(cells).squeeze(-1);           // [B, n]
    const auto looked = (plan.flatten(2) + 1) / 2;                  // [B, H, n] in {0, 1}
    const auto per_step = (looked * value.unsqueeze(1)).sum(-1);    // [B, H]
    return (per_step * torch::sigmoid(discount_).view({1, -1})).sum(-1).view({b});
  }

  const MeanGainReturnOptions& options() const { return options_; }

 private:
  MeanGainReturnOptions options_;
  torch::nn::Sequential cell_{nullptr};
  torch::Tensor discount_;
};
TORCH_MODULE(MeanGainReturn);

}  // namespace cdas
