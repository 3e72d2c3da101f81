// Builds the network of a model family from its architecture spec, which is stored in every
// checkpoint so that a checkpoint alone is enough to rebuild its model.
#pragma once

#include <torch/torch.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"

namespace cdas {

struct ModelSpec {
  // trajectory | return | distance | iql | diffuser (joint state-action frames) | diffuser_value
  std::string family = "trajectory";
  std::string arch = "unet";          // unet | gat | mlp (iql)
  int horizon = 8, rows = 1, cols = 16, fov_depth = 3;
  double sigma = 0.0625;
  int diffusion_steps = 64;
  std::string schedule = "cosine";
  bool clip = true;
  std::string prediction = "x0";  // trajectory: x0 | epsilon
  int actions = 0;                // iql: size of the action table
  int frame_channels = 1;         // channels per plan frame: 3 for the diffuser families
  std::vector<int> mlp;           // iql: hidden widths
  UNetConfig unet;
  GatConfig gat;

  std::string to_json() const;
  // Parses and check()s; throws std::invalid_argument naming the key.
  static ModelSpec from_json(const std::string& text);
  // Every size within the bounds a model of this project can have, checked before anything is
  // built: a crafted spec ("gat.heads: 0", "gat.layers: 100000") fails here, naming the key.
  void check() const;
  // A lower bound on the parameters and buffers of the model this spec builds (its larger weight
  // matrices and the GAT's n x n distance table; biases, norms and resampling layers are left
  // out), computed without building it: what a spec read from a file is checked against (the
  // file's size, limits.max_memory_mb) before anything is allocated.
  double min_parameters() const;
  bool operator==(const ModelSpec& o) const { return to_json() == o.to_json(); }
};

// The spec `cdas train` builds for config.train.model on a dataset of this grid and noise.
ModelSpec spec_from_config(const Config& config, int rows, int cols, double sigma);

// A built network: its module (for parameters, buffers and serialisation) and a forward over
// (state [B,2,R,C], plan [B,H,R,C], step [B]) -> [B,H,R,C] (trajectory) or [B] (return, distance);
// iql: actor logits [B, A] from the state alone (plan and step are ignored).
struct PlanModel {
  ModelSpec spec;
  std::shared_ptr<torch::nn::Module> module;
  std::function<torch::Tensor(const torch::Tensor&, const torch::Tensor&, const torch::Tensor&)> forward;
  // Output normalisation of scalar models (target = raw * std + mean); null for trajectory.
  torch::Tensor target_mean, target_std;
};

PlanModel make_model(const ModelSpec& spec);

// The config's `device`: cpu, cuda (an error naming the key when CUDA is absent) or auto (CUDA
// when present, else the CPU).
torch::Device resolve_device(const std::string& name);

// Sets LibTorch's intra-op threads and, when the BLAS is OpenBLAS, its own thread pool (whose
// idle threads otherwise spin in sched_yield next to single-threaded workers); also tunes glibc's
// allocator to reuse large tensor buffers instead of mapping them anew on every call.
void set_compute_threads(int threads);

// Forward FLOPs per sample: 2 x the multiply-adds of convolutions, linear layers and attention
// products, from the weight shapes and the positions each layer runs at (element-wise operations
// such as GroupNorm and Mish are not counted).
double forward_flops_per_sample(const PlanModel& model);
// The part of forward_flops_per_sample that depends on the belief and the diffusion step only (the
// U-Net's time embedding, state encoder and FiLM projections): computed once per call, not once
// per sample, when those are broadcast along the batch as in the planner.
double shared_condition_flops(const PlanModel& model);

}  // namespace cdas
