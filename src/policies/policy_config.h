// The search policies' config sections (eig.*, ts.*, cast.*, rollout.*, lookahead.*).
#pragma once

#include <string>
#include <vector>

#include "sim/sim_config.h"

namespace cdas {

// The forms of the information gain (eig.form, eig.travel_form, planner.gain_form), named in the order of EigForm.
enum class EigForm { kGaussian, kBernoulli };
inline const std::vector<std::string> kEigFormNames{"gaussian", "bernoulli"};
inline EigForm parse_eig_form(const std::string& name, const std::string& key) {
  return static_cast<EigForm>(index_of_name(kEigFormNames, name, key));
}

struct EigConfig {
  std::string form = "gaussian";  // gaussian: sum of 1/2 log(1 + var/sigma^2); bernoulli: entropy drop of p_i
  double travel_weight = 0.1;     // eig_travel only: gain (nats) given up per second of travel to the action's cell
  std::string travel_form;        // eig_travel only: its gain's form; empty = eig.form
  template <class V>
  void visit(V& v) {
    v.field("form", form, one_of(kEigFormNames),
            "EIG score: gaussian (coverage) or bernoulli (expected entropy drop of the p_i)");
    v.field("travel_weight", travel_weight, real_range(0.0, 1e6),
            "eig_travel: nats of gain given up per second of travel");
    v.field("travel_form", travel_form, one_of_or_empty(kEigFormNames, "eig.form"),
            "eig_travel: the gain it trades against travel; empty = eig.form");
  }
};

struct TsConfig {
  std::string cut = "relative";       // relative: the NATS authors' cut at half the draw's maximum; absolute: at 1/2
  std::string sampler = "bernoulli";  // with cut absolute: bernoulli, per-cell Bernoulli(p_i); gaussian, posterior draw > 1/2
  template <class V>
  void visit(V& v) {
    v.field("cut", cut, one_of({"relative", "absolute"}),
            "where the Thompson draw is cut: relative (Gaussian posterior draw clipped at 0, cells above half its "
            "maximum: the NATS authors' rule) or absolute (at 1/2, by ts.sampler)");
    v.field("sampler", sampler, one_of({"bernoulli", "gaussian"}),
            "with ts.cut absolute, the Thompson draw: bernoulli (per-cell p_i) or gaussian (posterior draw binarised at 1/2)");
  }
};

struct CastConfig {
  int depth = 2;              // tree depth (actions per simulated plan inside the tree)
  int rollouts = 5000;        // simulations per decision (5000 in 1x16, 25000 in 8x8 in the paper)
  double exploration = 1.0;   // Pareto-UCB weight w
  std::string reward = "recovery";  // recovery: +-1 full-recovery indicator vs the sample; squared_error
  int rollout_depth = 0;      // random-policy steps past the tree depth
  std::string root = "uniform";     // uniform: random action on the root's Pareto front; weighted
  double root_weight = 1.0;   // weighted: maximise mean reward - root_weight * mean cost (per s)
  bool reuse_tree = false;    // keep the subtree of the action taken for the next decision
  std::string cut = "absolute";  // where CAST's Thompson draw is cut (ts.cut's values); its tables used absolute
  template <class V>
  void visit(V& v) {
    v.field("depth", depth, int_range(1, 16),
            "CAST: tree depth");
    v.field("rollouts", rollouts, int_range(1, 100000000),
            "CAST: simulations per decision");
    v.field("exploration", exploration, real_range(0.0, 1e6),
            "CAST: Pareto-UCB exploration weight");
    v.field("reward", reward, one_of({"recovery", "squared_error"}),
            "CAST: recovery (±1 indicator) or squared_error");
    v.field("rollout_depth", rollout_depth, int_range(0, 64),
            "CAST: random steps past the tree");
    v.field("root", root, one_of({"uniform", "weighted"}),
            "CAST: uniform on the Pareto front, or weighted reward - root_weight * cost");
    v.field("root_weight", root_weight, real_range(0.0, 1e9),
            "CAST: cost weight of the weighted root choice");
    v.field("cut", cut, one_of({"absolute", "relative"}),
            "CAST: where its Thompson draw is cut, as ts.cut (absolute at 1/2 by ts.sampler, or relative)");
    v.field("reuse_tree", reuse_tree, any_bool(),
            "CAST: keep the chosen child's subtree for the next decision");
  }
};

struct RolloutConfig {
  int samples = 64;     // belief draws per decision, shared by every candidate (see policies/rollout.h)
  int horizon = 20;     // simulated measurements per rollout; a draw not recovered by then counts horizon + 1
  int candidates = 16;  // eig_rollout: the actions of highest EIG that are rolled out
  // belief: cell i holds a target with probability p_i, independently; targets: exactly targets.k
  // targets, drawn in proportion to their odds (uses the number of targets, which EIG does not).
  std::string draws = "belief";
  // eig_rollout: a candidate replaces greedy EIG's action only where its paired advantage over the
  // same draws exceeds margin standard errors (0: the smallest expected value wins).
  double margin = 0.0;
  template <class V>
  void visit(V& v) {
    v.field("samples", samples, int_range(1, 100000),
            "eig_rollout and planner rollouts: truths drawn from the belief per decision");
    v.field("horizon", horizon, int_range(1, 1000),
            "rollouts: simulated greedy measurements after the first action");
    v.field("candidates", candidates, int_range(1, 1000000),
            "eig_rollout: highest-EIG actions rolled out");
    v.field("draws", draws, one_of({"belief", "targets"}),
            "rollouts: belief (independent cells) or targets (exactly targets.k)");
    v.field("margin", margin, real_range(0.0, 100.0),
            "eig_rollout: paired standard errors a candidate must win by");
  }
};

// eig_lookahead: a two-step search, slow by design (see policies/lookahead.h).
struct LookaheadConfig {
  int first = 8;      // highest-EIG first actions searched
  int outcomes = 16;  // truths drawn per decision; each first action's observation is simulated under each
  int second = 8;     // highest-EIG second actions rolled out after each simulated observation
  template <class V>
  void visit(V& v) {
    v.field("first", first, int_range(1, 100000), "eig_lookahead: highest-EIG first actions searched");
    v.field("outcomes", outcomes, int_range(1, 100000),
            "eig_lookahead: truths drawn per decision, each first action's observation simulated under each");
    v.field("second", second, int_range(1, 100000),
            "eig_lookahead: highest-EIG second actions rolled out (rollout.samples draws) after each observation");
  }
};

struct PolicyLayerConfig : virtual SimLayerConfig {
  PolicyLayerConfig() = default;
  PolicyLayerConfig(const PolicyLayerConfig&) = default;  // copied, never moved (see CoreLayerConfig)
  PolicyLayerConfig& operator=(const PolicyLayerConfig&) = default;
  EigConfig eig;
  TsConfig ts;
  CastConfig cast;
  RolloutConfig rollout;
  LookaheadConfig lookahead;
};

}  // namespace cdas
