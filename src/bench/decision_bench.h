// `cdas bench`: per-decision time of every policy at the paper's settings (or sweeps of grid,
// N_diff, sampling steps, CAST rollouts and threads), the planner's time split with the GFLOP/s
// of each part, and a matrix-multiply peak measured in the same run to compare them against.
#pragma once

#include <string>
#include <vector>

#include "bench/report.h"

namespace cdas {

struct Config;
class PolicyRegistry;

struct BenchOptions {
  std::vector<std::string> tests{"gemm", "decision"};  // gemm | decision | train
  std::vector<std::string> policies;                   // empty: every registered policy
  std::vector<std::string> grids{"1x16", "8x8"};       // "RxC"
  // Empty: the paper's setting of each grid (1x16: N 10000, CAST 5000 rollouts; 8x8: N 100,
  // CAST 25000; 32 sampling steps; other grids as 8x8).
  std::vector<int> samples, steps, rollouts;
  std::vector<int> threads;  // empty: all cores
  int reps = 5;
  int warmup = 1;
  double min_rep_s = 0.05;  // fast policies repeat a decision until a repetition lasts this long
  // Trained models are taken from <checkpoints>/<grid>_sigma<sigma>_{trajectory,return,distance};
  // grids without them get untrained models of the shipped sizes (timing only, marked so).
  std::string checkpoints = "checkpoints";
  // The attention radius of the untrained GAT models (return, distance) of grids without trained
  // ones: -1 keeps the shipped model's (dense), R > 0 attends within Manhattan distance R.
  int gat_radius = -1;
  // Time the config as `cdas evaluate` runs it: the planners' and learned baselines' models are the
  // config's keys (planner.trajectory, planner.return, ...), and N, steps and CAST's rollouts
  // default to the config's; every grid must be the config's.
  bool from_config = false;
  // Also split each timed decision (and training step) by operator, over `reps` more calls, into
  // BenchReport::profile.
  bool profile = false;
  // The train test: one optimiser step of the grid's trajectory U-Net (the same spec, fresh weights)
  // on a batch of this many synthetic windows.
  int train_batch = 128;
  // Operators below this share of a profiled call's operator time are summed into one row.
  double profile_min_share = 0.005;
};

BenchReport run_bench(const Config& base, const PolicyRegistry& registry, const BenchOptions& options);

// "8x8" -> 8, 8; throws std::invalid_argument naming the text otherwise.
void parse_grid(const std::string& text, int& rows, int& cols);

}  // namespace cdas
