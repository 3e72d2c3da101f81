// CAST: per decision, a Thompson sample beta~ of the agent's belief is the simulated truth, and a
// Monte Carlo tree of depth `depth` is grown with `rollouts` simulations. Inside the tree
// observations are drawn from beta~ and the belief is Kalman-updated in place (and undone after
// each simulation). Each edge returns the vector (reward, -cost) with the true travel + sensing
// cost; children are chosen by Pareto-UCB (unvisited first, uniform among non-dominated bounds);
// at the root an action is taken from the Pareto front of mean (reward, -cost).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "sim/policy.h"
#include "policies/ts.h"
#include "policies/policy_config.h"

namespace cdas {

struct PolicyLayerConfig;

struct CastOptions {
  int depth = 2;
  int rollouts = 5000;
  double exploration = 1.0;
  bool squared_error_reward = false;
  int rollout_depth = 0;
  bool weighted_root = false;
  double root_weight = 1.0;
  bool reuse_tree = false;
  TsSampler sampler = TsSampler::kBernoulli;
  TsCut cut = TsCut::kAbsolute;
  RecoveryRule rule = RecoveryRule::kProbability;
};

using Objectives = std::array<double, 2>;  // (reward, -cost), both maximised

// Indices of the non-dominated points (maximisation): a point is dropped when another is >= in
// both objectives and > in one. Identical points are all kept. O(m log m); `order` is scratch.
void pareto_front(const std::vector<Objectives>& points, std::vector<int>& front, std::vector<int>& order);

class CastPolicy final : public Policy {
 public:
  explicit CastPolicy(CastOptions options);
  int decide(const AgentView& view, Rng& rng) override;

  // Statistics of the root's children after the last decision (for tests and tools).
  struct ChildStats {
    int action;
    int visits;
    Objectives mean;
  };
  std::vector<ChildStats> root_children() const;
  // Decides with an explicit sample instead of drawing one (for tests).
  int decide_with_sample(const AgentView& view, const std::vector<double>& sample, Rng& rng);
  std::size_t tree_size() const { return nodes_.size(); }

 private:
  struct Node {
    int action = -1;
    int first_child = -1;
    int next_sibling = -1;
    int expanded = 0;          // children created so far
    std::uint32_t offset = 0;  // start in the shared action permutation for expansion order
    int visits = 0;
    Objectives sum{0.0, 0.0};
    Objectives mean{0.0, 0.0};  // sum / visits, kept with 1/sqrt(2 visits) so selection needs no division
    double inv_sqrt_2n = 0.0;
  };
  struct Saved {
    int cell;
    double mean, var, log_odds;
  };

  void prepare_belief(const AgentView& view);
  void simulate(const AgentView& view, Rng& rng);
  Objectives step(const AgentView& view, int action, int& position, Rng& rng);
  void observe(int cell, double y);
  void undo(std::size_t mark);
  int select_child(int node, Rng& rng);
  int new_node(int action, Rng& rng);
  int choose_root_action(Rng& rng);
  void reroot(int child);

  CastOptions opt_;
  TsPolicy sampler_;
  std::vector<Node> nodes_;
  std::vector<int> perm_;
  // Belief inside the tree, modified in place with a journal for undo.
  std::vector<double> mean_, var_, log_odds_, sample_, drawn_;
  std::vector<Saved> journal_;
  int mismatches_ = 0;    // cells where the estimated support differs from the sample
  double sq_error_ = 0;   // ||sample - mean||^2
  double sigma_ = 1, sigma2_ = 1;
  // Scratch buffers (no allocation per simulation).
  std::vector<int> path_;
  std::vector<Objectives> edges_, bounds_;
  std::vector<int> children_, front_, order_;
  int last_child_ = -1;
};

CastOptions cast_options_from_config(const PolicyLayerConfig& config);

}  // namespace cdas
