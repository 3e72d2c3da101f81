// The training loop's config section (train.*).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "models/model_config.h"

namespace cdas {

// AdamW's betas: a number in [0, 1); at 1 the moment estimates never move (LibTorch refuses it).
inline Constraint<double> below_one() {
  return {[](const double& x) { return x >= 0.0 && x < 1.0; }, "a number in [0.0, 1.0)"};
}

struct TrainConfig {
  // trajectory (rho; also Diffusion Policy with diffusion.prediction: epsilon) | return (nu) |
  // distance (d) | iql (twin Q, V and a softmax actor on transitions) | diffuser (joint
  // state-action frames, Janner et al.) | diffuser_value (its return model on noised joint plans)
  std::string model = "trajectory";
  std::string data = "datasets/episodes.h5";
  std::string out = "checkpoints/run";
  int steps = 2000;
  int batch = 64;
  double lr = 1e-3;
  double weight_decay = 1e-4;
  int warmup = 100;             // linear warm-up steps, then cosine decay to lr * lr_min_ratio
  double lr_min_ratio = 0.05;
  double grad_clip = 1.0;       // max global gradient norm (0 = off)
  double ema_decay = 0.995;     // with ema_power > 0: the most the warm-up decay reaches
  // > 0: Diffusion Policy's EMA warm-up, decay = 1 - (1 + k)^-ema_power at optimiser step k + 1.
  double ema_power = 0.0;
  double beta1 = 0.9, beta2 = 0.999;  // AdamW moment decays
  int log_every = 50;
  int val_every = 250;
  int val_windows = 2048;       // validation windows evaluated (a fixed seeded subset)
  int checkpoint_every = 500;
  bool noise_return = false;    // train nu on noised plans (paper: clean plans work better)
  // nu's target (datasets/windows.h): realised (the teacher's discounted rewards, the paper), or a
  // search value of the plan under the window's belief: plan_gain or rollout.
  std::string return_target = "realised";
  int target_alternatives = 0;  // other first actions scored per window beside the teacher's
  // How they are chosen (datasets/windows.h): top_eig, or sampled with weight
  // exp((EIG / max EIG - 1) / target_alternative_temperature).
  std::string target_alternatives_from = "top_eig";
  double target_alternative_temperature = 0.2;
  int target_samples = 64;      // rollout: belief draws per window
  int target_horizon = 20;      // rollout: simulated measurements
  int target_k = 0;             // rollout: 0 = each cell drawn by its probability; k = exactly k targets
  bool target_centre = false;   // search targets: each window's values less their mean over its variants
  std::int64_t target_episodes = 0;  // search targets: train on the file's first this many episodes (0 = all)
  // nu's loss: mse (regression onto the target), or listwise: over the 1 + target_alternatives
  // variants of each window, the KL divergence from softmax(target / T) to softmax(nu / T), which
  // weighs the variants a ranker would pick and is least at nu = target + a constant per window.
  std::string return_loss = "mse";
  double rank_temperature = 1.0;  // listwise: T in units of the targets' standard deviation
  // A checkpoint of the same architecture to start from (its EMA weights and output
  // normalisation) instead of random weights: fine-tuning, e.g. on a planner's own episodes.
  std::string init = "";
  // Data-parallel runs (RANK/WORLD_SIZE set): how long a rank waits for the others to join, and
  // for any collective, before it stops with an error naming the rank and the address.
  double dist_timeout_s = 300;
  template <class V>
  void visit(V& v) {
    v.field("model", model, one_of({"trajectory", "return", "distance", "iql", "diffuser", "diffuser_value"}),
            "family to train: trajectory, return, distance, iql, diffuser or diffuser_value");
    v.field("data", data, nonempty_string("a path to an episode file"),
            "episode file to train on");
    v.field("out", out, nonempty_string("a checkpoint folder"),
            "checkpoint folder to write");
    v.field("steps", steps, int_range(1, 100000000),
            "optimiser steps");
    v.field("batch", batch, int_range(1, 1000000),
            "global batch (split across ranks)");
    v.field("lr", lr, real_range(0.0, 10.0, /*lo_open=*/true),
            "peak learning rate");
    v.field("weight_decay", weight_decay, real_range(0.0, 10.0),
            "AdamW weight decay");
    v.field("warmup", warmup, int_range(0, 100000000),
            "linear warm-up steps");
    v.field("lr_min_ratio", lr_min_ratio, real_range(0.0, 1.0),
            "final learning rate as a fraction of lr (cosine decay)");
    v.field("grad_clip", grad_clip, real_range(0.0, 1e9),
            "gradient norm clip; 0 = none");
    v.field("ema_decay", ema_decay, real_range(0.0, 1.0),
            "largest EMA decay of the weights");
    v.field("ema_power", ema_power, real_range(0.0, 100.0),
            "EMA warm-up power");
    v.field("beta1", beta1, below_one(),
            "AdamW beta1");
    v.field("beta2", beta2, below_one(),
            "AdamW beta2");
    v.field("log_every", log_every, int_range(1, 100000000),
            "steps between metrics lines");
    v.field("val_every", val_every, int_range(1, 100000000),
            "steps between validations");
    v.field("val_windows", val_windows, int_range(1, 100000000),
            "validation windows");
    v.field("checkpoint_every", checkpoint_every, int_range(1, 100000000),
            "steps between checkpoints");
    v.field("noise_return", noise_return, any_bool(),
            "train the return model on noised plans as well");
    v.field("return_target", return_target, one_of({"realised", "plan_gain", "rollout"}),
            "return model target: realised (teacher's rewards), plan_gain or rollout (search values)");
    v.field("target_alternatives", target_alternatives, int_range(0, 1000),
            "search targets: other first actions scored per window beside the data's");
    v.field("target_alternatives_from", target_alternatives_from, one_of({"top_eig", "sampled"}),
            "search targets: alternatives are the highest-EIG actions (top_eig) or drawn by EIG (sampled)");
    v.field("target_alternative_temperature", target_alternative_temperature, real_range(1e-3, 1e3),
            "sampled alternatives: weight exp((EIG / max EIG - 1) / T)");
    v.field("target_samples", target_samples, int_range(1, 100000),
            "rollout target: belief draws per window");
    v.field("target_horizon", target_horizon, int_range(1, 1000),
            "rollout target: simulated measurements per draw");
    v.field("target_k", target_k, int_range(0, 100000),
            "rollout target: 0 = independent cells, k = exactly k targets per draw");
    v.field("target_centre", target_centre, any_bool(),
            "search targets: subtract each window's mean over its first-action variants");
    v.field("target_episodes", target_episodes, int64_range(0, std::int64_t(1) << 40),
            "search targets: episodes of the file used (its first ones); 0 = all");
    v.field("return_loss", return_loss, one_of({"mse", "listwise"}),
            "return model loss: mse, or listwise over each window's variants (needs target_alternatives)");
    v.field("rank_temperature", rank_temperature, real_range(1e-3, 1e3),
            "listwise loss: softmax temperature in units of the targets' standard deviation");
    v.field("init", init, Constraint<std::string>{[](const std::string&) { return true; }, "a checkpoint, run folder or bundle path, or empty"},
            "checkpoint, run folder or bundle to fine-tune; empty = random weights");
    v.field("dist_timeout_s", dist_timeout_s, real_range(1.0, 86400.0),
            "seconds a data-parallel rank waits for the others");
  }
};

struct TrainLayerConfig : virtual ModelLayerConfig {
  TrainLayerConfig() = default;
  TrainLayerConfig(const TrainLayerConfig&) = default;  // copied, never moved (see CoreLayerConfig)
  TrainLayerConfig& operator=(const TrainLayerConfig&) = default;
  TrainConfig train;
};

}  // namespace cdas
