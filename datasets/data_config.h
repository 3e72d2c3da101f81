// The episode data's config sections: generation (data.*), reward labels (label.*) and the
// training windows cut from episodes (windows.*).
#pragma once

#include <string>
#include <vector>

#include "policies/policy_config.h"

namespace cdas {

struct DataConfig {
  int episodes = 1000;         // episodes of the behaviour policy
  int steps = 16;              // team measurements per episode
  std::string out = "datasets/episodes.h5";
  int label_samples = 64;      // Monte Carlo samples per reward label
  std::string policy = "eig";  // behaviour policy (a registered name)
  // Roll-in (DAgger-style): another policy acts for the first m team measurements of an episode,
  // m uniform in [0, rollin_steps] per episode, and only the `policy` measurements after it are
  // recorded, so the teacher's actions are learned in the states the roll-in policy reaches.
  std::string rollin_policy;  // empty: no roll-in
  int rollin_steps = 0;
  template <class V>
  void visit(V& v) {
    v.field("episodes", episodes, int_range(1, 100000000),
            "episodes of the behaviour policy");
    v.field("steps", steps, int_range(1, 100000),
            "team measurements per episode");
    v.field("out", out, nonempty_string("a non-empty path"),
            "episode file to write (HDF5)");
    v.field("label_samples", label_samples, int_range(1, 10000000),
            "Monte Carlo draws per reward label");
    v.field("policy", policy, nonempty_string("a policy name"),
            "behaviour policy whose episodes are recorded (a registered name)");
    v.field("rollin_policy", rollin_policy,
            Constraint<std::string>{[](const std::string&) { return true; }, "a policy name, or empty for none"},
            "roll-in policy acting for the first measurements; empty = none");
    v.field("rollin_steps", rollin_steps, int_range(0, 100000),
            "most measurements the roll-in policy takes (uniform in [0, rollin_steps])");
  }
};

struct LabelConfig {
  // The truth drawn for the reward label r_t: bernoulli = per-cell Bernoulli(p_i); gaussian = a
  // posterior draw binarised at 1/2 (paper-literal; almost never contains a target).
  std::string sampler = "bernoulli";
  template <class V>
  void visit(V& v) {
    v.field("sampler", sampler, one_of({"bernoulli", "gaussian"}),
            "draw of the reward label: bernoulli, or gaussian (the paper-literal)");
  }
};

struct WindowsConfig {
  int horizon = 8;            // H: actions per plan window
  double gamma = 0.99;        // discount of the window return R_t
  double val_fraction = 0.1;  // share of episodes held out for validation (split by episode)
  template <class V>
  void visit(V& v) {
    v.field("horizon", horizon, int_range(1, 1024),
            "plan length H of a training window");
    v.field("gamma", gamma, real_range(0.0, 1.0),
            "discount of the window return R_t");
    v.field("val_fraction", val_fraction, real_range(0.0, 0.9),
            "fraction of episodes held out for validation");
  }
};

struct DataLayerConfig : virtual PolicyLayerConfig {
  DataLayerConfig() = default;
  DataLayerConfig(const DataLayerConfig&) = default;  // copied, never moved (see CoreLayerConfig)
  DataLayerConfig& operator=(const DataLayerConfig&) = default;
  DataConfig data;
  LabelConfig label;
  WindowsConfig windows;
  // Checks between keys (Config::validate calls it): the roll-in keys go together.
  void validate_data() const {
    if (data.rollin_policy.empty() == (data.rollin_steps == 0)) return;
    throw ConfigError(source + ": keys 'data.rollin_policy' and 'data.rollin_steps' go together: " +
                      (data.rollin_policy.empty()
                           ? "data.rollin_steps = " + std::to_string(data.rollin_steps) + " needs a data.rollin_policy"
                           : "data.rollin_policy '" + data.rollin_policy + "' needs data.rollin_steps >= 1"));
  }
};

}  // namespace cdas
