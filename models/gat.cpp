#include "models/gat.h"

#include <cmath>
#include <stdexcept>

namespace cdas {

torch::Tensor manhattan_matrix(int64_t rows, int64_t cols) {
  const int64_t n = rows * cols;
  auto idx = torch::arange(n, torch::kInt64);
  auto r = idx.div(cols, "floor"), c = idx.remainder(cols);
  return (r.unsqueeze(1) - r.unsqueeze(0)).abs() + (c.unsqueeze(1) - c.unsqueeze(0)).abs();
}

GraphAttentionImpl::GraphAttentionImpl(const GraphAttentionOptions& o) : options(o) { reset(); }

void GraphAttentionImpl::reset() {
  if (options.out() % options.heads() != 0)
    throw std::invalid_argument("GraphAttention: out (" + std::to_string(options.out()) +
                                ") must be divisible by heads (" + std::to_string(options.heads()) + ")");
  const int64_t d = options.out() / options.heads();
  proj = register_module("proj", torch::nn::Linear(torch::nn::LinearOptions(options.in(), options.out()).bias(false)));
  att_src = register_parameter("att_src", torch::randn({options.heads(), d}) / std::sqrt(double(d)));
  att_dst = register_parameter("att_dst", torch::randn({options.heads(), d}) / std::sqrt(double(d)));
  // Start with a mild preference for nearby cells; learned from there.
  auto bias = -0.1 * torch::arange(options.distances(), torch::kFloat32).unsqueeze(0).repeat({options.heads(), 1});
  distance_bias = register_parameter("distance_bias", bias);
  if (options.in() != options.out())
    residual = register_module("residual", torch::nn::Linear(torch::nn::LinearOptions(options.in(), options.out()).bias(false)));
}

torch::Tensor GraphAttentionImpl::forward(const torch::Tensor& x, const torch::Tensor& distance) {
  const int64_t B = x.size(0), n = x.size(1), Hh = options.heads(), d = options.out() / Hh;
  // One product over all B*n nodes, then heads-first [B, heads, n, d] so that the scores, the
  // n x n logits and the aggregation are batched products without permuting the n x n tensor
  // (measured 29% faster for forward + backward than node-first logits; same result).
  auto h = proj(x.reshape({B * n, options.in()})).view({B, n, Hh, d}).permute({0, 2, 1, 3}).contiguous();
  auto s_src = torch::matmul(h, att_src.unsqueeze(2));                 // [B, heads, n, 1]
  auto s_dst = torch::matmul(h, att_dst.unsqueeze(2)).transpose(2, 3);  // [B, heads, 1, n]
  auto bias = distance_bias.index_select(1, distance.reshape({-1})).view({Hh, n, n});
  auto att = torch::softmax(torch::leaky_relu(s_src + s_dst, options.negative_slope()) + bias, -1);
  auto out = torch::matmul(att, h).transpose(1, 2).reshape({B, n, options.out()});  // [B, n, heads*d]
  auto skip = residual ? residual(x) : x;
  return torch::elu(out) + skip;
}

GatScorerImpl::GatScorerImpl(const GatOptions& o) : options(o) { reset(); }

void GatScorerImpl::reset() {
  const int64_t features = options.horizon() + (options.use_state() ? 2 : 0) + 1;
  const int64_t distances = options.rows() + options.cols() - 1;
  step_embedding = register_module("step_embedding", torch::nn::Embedding(options.diffusion_steps() + 1, 1));
  input = register_module("input", torch::nn::Linear(features, options.dim()));
  layers = register_module("layers", torch::nn::ModuleList());
  for (int64_t l = 0; l < options.layers(); ++l)
    layers->push_back(GraphAttention(GraphAttentionOptions(options.dim(), options.dim(), options.heads(), distances)));
  head1 = register_module("head1", torch::nn::Linear(2 * options.dim(), options.dim()));
  head2 = register_module("head2", torch::nn::Linear(options.dim(), 1));
  distance = register_buffer("distance", manhattan_matrix(options.rows(), options.cols()));
  target_mean = register_buffer("target_mean", torch::zeros({1}));
  target_std = register_buffer("target_std", torch::ones({1}));
}

torch::Tensor GatScorerImpl::node_features(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t) {
  const int64_t B = x.size(0), n = options.rows() * options.cols();
  std::vector<torch::Tensor> parts{x.reshape({B, options.horizon(), n}).transpose(1, 2)};  // [B, n, H]
  if (options.use_state()) {
    auto s = state.reshape({B, 2, n});
    parts.push_back(s.select(1, 0).unsqueeze(2));
    parts.push_back((s.select(1, 1) / (options.sigma() * options.sigma())).unsqueeze(2));
  }
  auto steps = t.to(torch::kInt64).clamp(0, options.diffusion_steps());
  parts.push_back(step_embedding(steps).view({B, 1, 1}).expand({B, n, 1}));
  return torch::cat(parts, 2);
}

torch::Tensor GatScorerImpl::forward_nodes(const torch::Tensor& features, const torch::Tensor& dist) {
  const int64_t B = features.size(0), n = features.size(1);
  auto h = input(features.reshape({B * n, features.size(2)})).view({B, n, options.dim()});
  for (const auto& layer : *layers) h = layer->as<GraphAttention>()->forward(h, dist);
  auto pooled = torch::cat({h.mean(1), std::get<0>(h.max(1))}, 1);
  return head2(torch::mish(head1(pooled))).squeeze(1) * target_std + target_mean;
}

torch::Tensor GatScorerImpl::forward(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t) {
  return forward_nodes(node_features(state, x, t), distance);
}

}  // namespace cdas
