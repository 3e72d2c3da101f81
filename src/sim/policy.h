// The one interface every search policy implements, and the one the team simulator calls: given
// an agent's view (its own belief, position and clock), choose the next sensing action. To add a
// policy, write one file in src/policies (search policies, simulator only) or src/planner (policies
// that run a trained model) and register it there (policies/builtin.h, planner/learned.h).
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "sim/actions.h"
#include "sim/belief.h"
#include "sim/cost.h"
#include "sim/sim_config.h"

namespace cdas {

struct AgentView {
  const ActionTable& actions;
  const KalmanBelief& belief;  // this agent's belief: its own and the received measurements
  const CostModel& cost;
  int agent = 0;       // index in the team
  int team_size = 1;
  int position = 0;    // current cell
  double time_s = 0;   // simulated clock
  int step = 0;        // team measurements completed so far (T)
};

class Policy {
 public:
  virtual ~Policy() = default;
  // Returns a valid action id of view.actions. `rng` is this agent's own policy stream.
  virtual int decide(const AgentView& view, Rng& rng) = 0;
};

// What a factory may use to build a policy for one agent of one trial.
// `config` is the whole config of the run (a Config); a policy reads its own layer's sections
// through config_as<its layer's config>().
struct PolicyContext {
  const SimLayerConfig& config;
  const ActionTable& actions;
  int trial = -1;  // the trial (evaluate) or episode (generate) the policy runs, -1 elsewhere
  template <class LayerConfig>
  const LayerConfig& config_as() const {
    return dynamic_cast<const LayerConfig&>(config);
  }
};

using PolicyFactory = std::function<std::unique_ptr<Policy>(const PolicyContext&)>;

// Policies by name. Registration is explicit (no static initialisers): see register_*_policies.
class PolicyRegistry {
 public:
  // An empty factory names a policy that another part of the program runs: the LibTorch-free cdas
  // lists the learned policies this way, and hands a run that uses one to cdas-torch.
  void add(const std::string& name, std::string summary, PolicyFactory factory);
  void remove(const std::string& name) { entries_.erase(name); }
  bool contains(const std::string& name) const { return entries_.count(name) != 0; }
  bool runnable(const std::string& name) const;
  std::unique_ptr<Policy> create(const std::string& name, const PolicyContext& ctx) const;
  std::vector<std::string> names() const;
  std::string names_joined() const;  // "eig, random, ...", for the errors that name an unknown policy
  // A config key's policy name: throws ConfigError "<source>: key '<key>': unknown policy
  // '<name>'; known: ..." when it is not registered.
  void require(const std::string& source, const std::string& key, const std::string& name) const;
  const std::string& summary(const std::string& name) const;

 private:
  struct Entry {
    std::string summary;
    PolicyFactory factory;
  };
  std::map<std::string, Entry> entries_;
};

// Argmax over actions with uniform random tie-breaking (ties within a relative 1e-12), in one
// pass and without allocation: reservoir sampling over the maximisers.
class ArgmaxTies {
 public:
  explicit ArgmaxTies(Rng& rng) : rng_(rng) {}
  void offer(int id, double score) {
    const double tol = 1e-12 * (std::abs(best_score_) + 1e-300);
    if (best_ < 0 || score > best_score_ + tol) {
      best_ = id;
      best_score_ = score;
      ties_ = 1;
    } else if (score >= best_score_ - tol) {
      ++ties_;
      if (rng_.below(static_cast<std::uint64_t>(ties_)) == 0) best_ = id;
    }
  }
  int best() const { return best_; }
  double best_score() const { return best_score_; }

 private:
  Rng& rng_;
  int best_ = -1;
  double best_score_ = 0;
  int ties_ = 0;
};

// The action maximising the sum of per-cell values over its sensed cells (EIG and TS scores are
// of this form), with uniform random tie-breaking. One pass, no allocation.
int argmax_cell_sum(const ActionTable& actions, const double* cell_value, Rng& rng);

}  // namespace cdas
