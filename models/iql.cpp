#include "models/iql.h"

#include <cmath>

#include "models/layers.h"

namespace cdas {

namespace {
// Linear + ReLU layers, orthogonal init with gain sqrt(2) and zero biases (the official code's
// default_init for every layer).
torch::nn::Sequential mlp(int64_t in, const std::vector<int64_t>& hidden, int64_t out) {
  torch::nn::Sequential net;
  int64_t width = in;
  for (int64_t h : hidden) {
    net->push_back(torch::nn::Linear(width, h));
    net->push_back(torch::nn::ReLU());
    width = h;
  }
  net->push_back(torch::nn::Linear(width, out));
  torch::NoGradGuard g;
  for (auto& m : net->modules(false))
    if (auto* lin = m->as<torch::nn::Linear>()) {
      torch::nn::init::orthogonal_(lin->weight, std::sqrt(2.0));
      torch::nn::init::zeros_(lin->bias);
    }
  return net;
}
}  // namespace

IqlNetworksImpl::IqlNetworksImpl(const IqlNetworksOptions& o) : options(o) { reset(); }

void IqlNetworksImpl::reset() {
  const int64_t in = 2 * options.cells(), A = options.actions();
  q1 = register_module("q1", mlp(in, options.hidden(), A));
  q2 = register_module("q2", mlp(in, options.hidden(), A));
  q1_target = register_module("q1_target", mlp(in, options.hidden(), A));
  q2_target = register_module("q2_target", mlp(in, options.hidden(), A));
  v = register_module("v", mlp(in, options.hidden(), 1));
  actor = register_module("actor", mlp(in, options.hidden(), A));
  torch::NoGradGuard g;
  auto copy = [](torch::nn::Sequential& to, const torch::nn::Sequential& from) {
    auto tp = to->parameters(), fp = from->parameters();
    for (size_t i = 0; i < tp.size(); ++i) {
      tp[i].copy_(fp[i]);
      tp[i].set_requires_grad(false);  // targets move only by update_targets
    }
  };
  copy(q1_target, q1);
  copy(q2_target, q2);
}

torch::Tensor IqlNetworksImpl::features(const torch::Tensor& state) const {
  return scaled_belief(state, options.sigma());
}

std::pair<torch::Tensor, torch::Tensor> IqlNetworksImpl::q(const torch::Tensor& f, bool target) {
  if (target) return {q1_target->forward(f), q2_target->forward(f)};
  return {q1->forward(f), q2->forward(f)};
}

void IqlNetworksImpl::update_targets(double polyak) {
  torch::NoGradGuard g;
  for (auto [to, from] : {std::pair{q1_target, q1}, std::pair{q2_target, q2}}) {
    auto tp = to->parameters(), fp = from->parameters();
    for (size_t i = 0; i < tp.size(); ++i) tp[i].mul_(1.0 - polyak).add_(fp[i], polyak);
  }
}

}  // namespace cdas
