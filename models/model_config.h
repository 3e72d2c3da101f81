// The networks' config sections (model.*, diffusion.* for the noise schedule, iql.* for IQL's
// networks, losses and policy). Each maps one to one onto a model's Options struct.
#pragma once

#include <string>
#include <vector>

#include "datasets/data_config.h"

namespace cdas {

struct UNetConfig {
  int width = 32;                     // channels at the first level
  std::vector<int> multipliers = {1, 2};  // channels per level = width * multiplier; one halving between levels
  int time_dim = 32;                  // diffusion-step embedding size
  int state_dim = 64;                 // encoded belief size (FiLM condition = time + state)
  int groups = 8;                     // GroupNorm groups
  template <class V>
  void visit(V& v) {
    v.field("width", width, int_range(4, 1024),
            "U-Net base channels");
    v.field("multipliers", multipliers, positive_int_list(),
            "U-Net channel multiplier per level");
    v.field("time_dim", time_dim, int_range(4, 1024),
            "diffusion time embedding size");
    v.field("state_dim", state_dim, int_range(4, 4096),
            "encoded state size (FiLM input)");
    v.field("groups", groups, int_range(1, 64),
            "GroupNorm groups");
  }
};

struct GatConfig {
  int dim = 32;    // node feature size inside the attention layers
  int heads = 4;   // attention heads (dim must be divisible by heads)
  int layers = 2;  // attention layers
  // Manhattan radius each cell attends within (cost n (2r^2 + 2r + 1) per head instead of n^2);
  // 0, or at least the grid's largest distance: dense.
  int radius = 0;
  template <class V>
  void visit(V& v) {
    v.field("dim", dim, int_range(4, 1024),
            "graph attention width");
    v.field("heads", heads, int_range(1, 64),
            "attention heads");
    v.field("layers", layers, int_range(1, 16),
            "attention layers");
    v.field("radius", radius, int_range(0, 2048),
            "local attention within this Manhattan radius; 0 = dense");
  }
};

struct ModelConfig {
  std::string return_arch = "gat";  // return model nu: gat | unet
  // What the trajectory model sees: belief (mean, var; the paper's), belief_position (plus the
  // acting agent's cell, so a plan can learn to start near it) or belief_position_gain (plus the
  // per-action gain maps, what greedy EIG decides on; for the GAT return model nu too). Other
  // families read the belief.
  std::string state = "belief";
  UNetConfig unet;
  GatConfig gat;
  template <class V>
  void visit(V& v) {
    v.field("return_arch", return_arch, one_of({"gat", "unet"}),
            "return model: gat or unet");
    v.field("state", state, one_of({"belief", "belief_position", "belief_position_gain"}),
            "what the trajectory model sees: belief, belief_position (plus the agent's cell) or "
            "belief_position_gain (plus the four per-action gain maps; also for a gat return model)");
    v.section("unet", unet);
    v.section("gat", gat);
  }
};

struct DiffusionConfig {
  int steps = 64;                    // T_diff, training steps of the noise schedule
  std::string schedule = "cosine";   // cosine (s = 0.008) | linear
  bool clip = true;                  // clamp predicted x0 to [-1, 1]
  // What the denoiser outputs: x0 (the clean plan; the paper's rho and Diffuser) or epsilon (the
  // noise; Diffusion Policy).
  std::string prediction = "x0";
  template <class V>
  void visit(V& v) {
    v.field("steps", steps, int_range(1, 10000),
            "diffusion steps of training");
    v.field("schedule", schedule, one_of({"cosine", "linear"}),
            "noise schedule: cosine or linear");
    v.field("clip", clip, any_bool(),
            "clip the predicted x0 to [-1, 1]");
    v.field("prediction", prediction, one_of({"x0", "epsilon"}),
            "what a trajectory model predicts: x0 or epsilon");
  }
};

// IQL (Kostrikov et al.) with discrete actions: training constants and the policy (key iql.*).
struct IqlConfig {
  std::string checkpoint = "checkpoints/8x8_sigma0.0625_iql";  // for the iql policy
  std::vector<int> hidden = {256, 256};  // MLP widths of Q1, Q2, V and the actor
  double expectile = 0.7;    // tau of the expectile loss on Q - V
  double temperature = 3.0;  // beta: advantage weight exp(beta * (Q - V))
  double max_weight = 100.0; // cap on the advantage weight
  double polyak = 0.005;     // target critics move this far toward the critics per step
  bool sample = false;       // policy: false = argmax of the actor, true = sample from it
  template <class V>
  void visit(V& v) {
    v.field("checkpoint", checkpoint, nonempty_string("a checkpoint path"),
            "IQL: checkpoint to act with");
    v.field("hidden", hidden, positive_int_list(65536, "[256, 256]"),
            "IQL: hidden layer sizes");
    v.field("expectile", expectile, real_range(0.0, 1.0, /*lo_open=*/true),
            "IQL: value expectile");
    v.field("temperature", temperature, real_range(0.0, 1e6),
            "IQL: advantage temperature β");
    v.field("max_weight", max_weight, real_range(0.0, 1e12, /*lo_open=*/true),
            "IQL: cap on the advantage weight");
    v.field("polyak", polyak, real_range(0.0, 1.0),
            "IQL: target network update rate");
    v.field("sample", sample, any_bool(),
            "IQL: sample the actor instead of its argmax");
  }
};

struct ModelLayerConfig : virtual DataLayerConfig {
  ModelLayerConfig() = default;
  ModelLayerConfig(const ModelLayerConfig&) = default;  // copied, never moved (see CoreLayerConfig)
  ModelLayerConfig& operator=(const ModelLayerConfig&) = default;
  ModelConfig model;
  DiffusionConfig diffusion;
  IqlConfig iql;
};

}  // namespace cdas
