// A model's architecture spec: what is stored in every checkpoint and bundle, so that a
// checkpoint alone is enough to rebuild its model. Checked before anything is built.
#pragma once

#include <string>
#include <vector>

#include "models/model_config.h"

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
  // What the network sees of the world: belief (mean, var), belief_position (plus the acting
  // agent's cell, one-hot) or belief_position_gain (plus the four per-action gain maps of
  // policies/gain_maps.h); belief_position for trajectory U-Nets only, belief_position_gain for
  // them and return GATs. Older checkpoints have no such key: belief.
  std::string state = "belief";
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
  // Floats one plan keeps alive in a guided denoising step of the planner: in inference mode only
  // a few of the model's largest maps exist at once; with the guidance gradient about eight maps
  // per residual block, or per graph-attention layer its node features and each head's n x n
  // attention. What the planner's memory budget (limits.max_memory_mb) is checked against.
  double floats_per_plan(bool with_gradient) const;
  // The cells each graph-attention node attends to: n when dense, at most 2r^2 + 2r + 1 when local.
  double attended_cells() const;
  // Channels of the state the network reads: 2 (belief), 3 (belief_position) or 7 (belief_position_gain).
  int state_channels() const { return state == "belief_position" ? 3 : state == "belief_position_gain" ? 7 : 2; }
  bool operator==(const ModelSpec& o) const { return to_json() == o.to_json(); }
};

}  // namespace cdas
