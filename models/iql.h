// IQL's networks for discrete sensing actions (Kostrikov et al., with a softmax actor as the
// discrete-action variant): twin critics Q1, Q2 over all actions with their target copies, a
// state value V and an actor, each an MLP on the flattened belief [mean; var / sigma^2].
#pragma once

#include <torch/torch.h>

#include <utility>
#include <vector>

namespace cdas {

struct IqlNetworksOptions {
  IqlNetworksOptions(int64_t cells, int64_t actions) : cells_(cells), actions_(actions) {}
  TORCH_ARG(int64_t, cells);
  TORCH_ARG(int64_t, actions);
  TORCH_ARG(std::vector<int64_t>, hidden) = std::vector<int64_t>{256, 256};
  TORCH_ARG(double, sigma) = 0.0625;  // scales the variance input to [0, 1]
};

class IqlNetworksImpl : public torch::nn::Cloneable<IqlNetworksImpl> {
 public:
  explicit IqlNetworksImpl(const IqlNetworksOptions& options);
  void reset() override;
  // state [B, 2, R, C] -> actor logits [B, A]
  torch::Tensor forward(const torch::Tensor& state) { return actor->forward(features(state)); }
  torch::Tensor features(const torch::Tensor& state) const;
  // Q1(s, .), Q2(s, .) [B, A] each; `target` uses the target critics.
  std::pair<torch::Tensor, torch::Tensor> q(const torch::Tensor& features, bool target);
  torch::Tensor value(const torch::Tensor& features) { return v->forward(features).squeeze(-1); }
  // target <- polyak * critic + (1 - polyak) * target
  void update_targets(double polyak);

  IqlNetworksOptions options;
  torch::nn::Sequential q1{nullptr}, q2{nullptr}, q1_target{nullptr}, q2_target{nullptr}, v{nullptr}, actor{nullptr};
};
TORCH_MODULE(IqlNetworks);

}  // namespace cdas
