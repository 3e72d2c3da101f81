// Dense graph attention over the n cells of the grid (every cell attends to every cell), with a
// learned per-head additive bias indexed by the Manhattan distance between the two cells: the
// "edge weights as a soft attention mask" of the paper. The node projection is one matrix
// product over all cells of the batch; aggregation is one batched matrix product per layer.
//   GatReturn   (nu):  node features [plan_i (H), mean_i, var_i / sigma^2, t-embedding] -> scalar
//   GatDistance (d):   node features [plan_i (H), t-embedding] -> scalar
#pragma once

#include <torch/torch.h>

namespace cdas {

struct GraphAttentionOptions {
  GraphAttentionOptions(int64_t in, int64_t out, int64_t heads, int64_t distances)
      : in_(in), out_(out), heads_(heads), distances_(distances) {}
  TORCH_ARG(int64_t, in);
  TORCH_ARG(int64_t, out);        // heads * per-head size
  TORCH_ARG(int64_t, heads);
  TORCH_ARG(int64_t, distances);  // number of distinct distance values (max distance + 1)
  TORCH_ARG(double, negative_slope) = 0.2;
};

class GraphAttentionImpl : public torch::nn::Cloneable<GraphAttentionImpl> {
 public:
  explicit GraphAttentionImpl(const GraphAttentionOptions& options);
  void reset() override;
  // x [B, n, in], distance [n, n] (int64 in [0, distances)) -> [B, n, out]
  // On the CPU (float32) the attention runs as one fused kernel with its own backward; elsewhere,
  // or with reference_path set (tests), as ATen operations. Both compute the same function.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& distance);
  GraphAttentionOptions options;
  bool reference_path = false;
  torch::nn::Linear proj{nullptr}, residual{nullptr};
  torch::Tensor att_src, att_dst, distance_bias;
};
TORCH_MODULE(GraphAttention);

struct GatOptions {
  GatOptions(int64_t horizon, int64_t rows, int64_t cols) : horizon_(horizon), rows_(rows), cols_(cols) {}
  TORCH_ARG(int64_t, horizon);
  TORCH_ARG(int64_t, rows);
  TORCH_ARG(int64_t, cols);
  TORCH_ARG(int64_t, dim) = 32;
  TORCH_ARG(int64_t, heads) = 4;
  TORCH_ARG(int64_t, layers) = 2;
  TORCH_ARG(int64_t, diffusion_steps) = 64;  // size of the learned scalar step embedding
  TORCH_ARG(double, sigma) = 0.0625;
  TORCH_ARG(bool, use_state) = true;  // false: plans alone (the distance model)
};

// The Manhattan distance matrix of a grid, [n, n] int64.
torch::Tensor manhattan_matrix(int64_t rows, int64_t cols);

class GatScorerImpl : public torch::nn::Cloneable<GatScorerImpl> {
 public:
  explicit GatScorerImpl(const GatOptions& options);
  void reset() override;
  // state [B,2,R,C] (ignored when !use_state), x [B,H,R,C], t [B] -> [B]
  torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t);
  // Node-level entry point (for tests): features [B, n, F], distance [n, n] -> [B]
  torch::Tensor forward_nodes(const torch::Tensor& features, const torch::Tensor& distance);
  torch::Tensor node_features(const torch::Tensor& state, const torch::Tensor& x, const torch::Tensor& t);
  GatOptions options;
  torch::nn::Embedding step_embedding{nullptr};
  torch::nn::Linear input{nullptr}, head1{nullptr}, head2{nullptr};
  torch::nn::ModuleList layers{nullptr};
  torch::Tensor distance, target_mean, target_std;
};
TORCH_MODULE(GatScorer);

// nu and d share the architecture; the distance model sees the plan only.
inline GatOptions gat_return_options(GatOptions o) { return o.use_state(true); }
inline GatOptions gat_distance_options(GatOptions o) { return o.use_state(false); }

}  // namespace cdas

namespace cdas {
// The paper's return model nu and distance model d: one architecture, with and without the belief.
using GatReturn = GatScorer;
using GatDistance = GatScorer;
}  // namespace cdas
