// Graph attention over the n cells of the grid, with a learned per-head additive bias indexed by
// the Manhattan distance between the two cells: the "edge weights as a soft attention mask" of the
// paper. Dense (every cell attends to every cell: n^2 per head) or local (each cell attends to the
// cells within a Manhattan radius r: n (2r^2 + 2r + 1) per head, what lets 32x32 grids fit).
// The node projection is one matrix product over all cells of the batch.
//   GatReturn   (nu):  node features [plan_i (H), mean_i, var_i / sigma^2, extra state channels_i,
//                      t-embedding] -> scalar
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

// The cells within Manhattan distance `radius` of each cell, for local attention. Row i holds
// count[i] neighbour indices (in increasing order) then repeats of i up to the width K, which are
// masked; distance holds their Manhattan distances (0 for the masked ones).
struct LocalGraph {
  torch::Tensor neighbors, distance;  // [n, K] int64
  torch::Tensor count;                // [n] int64
  bool defined() const { return neighbors.defined(); }
  int64_t width() const { return neighbors.size(1); }
};
// From an [n, n] distance matrix (any permutation of a grid's).
LocalGraph local_graph(const torch::Tensor& distance, int64_t radius);

class GraphAttentionImpl : public torch::nn::Cloneable<GraphAttentionImpl> {
 public:
  explicit GraphAttentionImpl(const GraphAttentionOptions& options);
  void reset() override;
  // x [B, n, in], distance [n, n] (int64 in [0, distances)) -> [B, n, out]
  // On the CPU (float32) the attention runs as one fused kernel with its own backward; elsewhere,
  // or with reference_path set (tests), as ATen operations. Both compute the same function.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& distance);
  // Local attention over a LocalGraph: the same function as the dense forward with the weights of
  // the cells beyond the radius set to 0, computed in n K instead of n^2.
  torch::Tensor forward(const torch::Tensor& x, const LocalGraph& graph);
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
  // Manhattan radius of the attention; 0 (or at least the grid's largest distance): dense.
  TORCH_ARG(int64_t, radius) = 0;
  TORCH_ARG(int64_t, diffusion_steps) = 64;  // size of the learned scalar step embedding
  TORCH_ARG(double, sigma) = 0.0625;
  TORCH_ARG(bool, use_state) = true;  // false: plans alone (the distance model)
  // State channels after the mean and variance (agent's cell, gain maps), read as node features.
  TORCH_ARG(int64_t, extra_state_channels) = 0;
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
  LocalGraph local;  // of `distance`; undefined when the attention is dense
  bool is_local() const { return local.defined(); }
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
