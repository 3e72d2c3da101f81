// The simulator's config sections: the world (grid, sensing, targets), the team, costs and the
// recovery rule (key grid.*, sensing.*, ...). See core/config_fields.h for how layers compose.
#pragma once

#include <string>
#include <vector>

#include "core/config_fields.h"

namespace cdas {

struct GridConfig {
  int rows = 1;
  int cols = 16;
  template <class V>
  void visit(V& v) {
    v.field("rows", rows, int_range(1, 1024),
            "grid rows (1 for a 1-D area)");
    v.field("cols", cols, int_range(1, 1024),
            "grid columns");
  }
};

struct SensingConfig {
  double sigma = 0.0625;  // observation noise standard deviation
  int fov_depth = 3;      // wedge depth in cells (2, 4, 6 cells at depths 1, 2, 3)
  template <class V>
  void visit(V& v) {
    v.field("sigma", sigma, real_range(1e-4, 10.0),
            "observation noise standard deviation σ");  // below 1e-4 the belief's 1/sigma^2 terms lose all precision
    v.field("fov_depth", fov_depth, int_range(1, 64),
            "depth of the sensed 90° wedge, in cells");
  }
};

struct TargetsConfig {
  int k = 1;
  template <class V>
  void visit(V& v) {
    v.field("k", k, int_range(1, 1 << 20),
            "number of targets (unknown to the agents)");
  }
};

struct TeamConfig {
  int agents = 1;
  double p_drop = 0.0;   // probability that a teammate does not receive a broadcast
  double delay_s = 0.0;  // communication delay in simulated seconds
  template <class V>
  void visit(V& v) {
    v.field("agents", agents, int_range(1, 1024),
            "team size J");
    v.field("p_drop", p_drop, real_range(0.0, 1.0),
            "probability that a teammate misses a broadcast measurement");
    v.field("delay_s", delay_s, real_range(0.0, 1e9),
            "seconds before a broadcast measurement reaches a teammate");
  }
};

struct CostConfig {
  double speed_mps = 1.0;
  double cell_size_m = 1.0;
  double sensing_s = 0.0;
  template <class V>
  void visit(V& v) {
    v.field("speed_mps", speed_mps, real_range(0.0, 1e9, /*lo_open=*/true),
            "travel speed, metres per second");
    v.field("cell_size_m", cell_size_m, real_range(0.0, 1e9, /*lo_open=*/true),
            "side of a grid cell, metres");
    v.field("sensing_s", sensing_s, real_range(0.0, 1e9),
            "seconds one measurement takes (c_s)");
  }
};

struct RecoveryConfig {
  std::string rule = "probability";  // probability: p_i > 1/2; relative: mean > max(mean)/2
  template <class V>
  void visit(V& v) {
    v.field("rule", rule, one_of({"probability", "relative"}),
            "estimated support: probability (p_i > 1/2) or relative (mean > max(mean)/2)");
  }
};

struct SimLayerConfig : virtual CoreLayerConfig {
  SimLayerConfig() = default;
  SimLayerConfig(const SimLayerConfig&) = default;  // copied, never moved (see CoreLayerConfig)
  SimLayerConfig& operator=(const SimLayerConfig&) = default;
  GridConfig grid;
  SensingConfig sensing;
  TargetsConfig targets;
  TeamConfig team;
  CostConfig cost;
  RecoveryConfig recovery;

  // "rows x cols / fov_depth", for caches keyed by the world's shape.
  std::string grid_key() const {
    return std::to_string(grid.rows) + "x" + std::to_string(grid.cols) + "/" + std::to_string(sensing.fov_depth);
  }
  // At least two cells, and no more targets than cells; throws ConfigError naming the keys.
  void validate_sim() const;
};

}  // namespace cdas
