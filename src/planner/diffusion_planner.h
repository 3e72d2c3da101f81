// D-AS / CD-AS (Algorithm 1 and, per agent, Algorithm 2): sample N plans with the guided
// sampler from the agent's own belief, decode each frame to a valid action, score every decoded
// plan by nu(s, plan, 0) - lambda * (true travel in metres from the agent's cell), execute the
// best plan's first action, replan at the next decision. `das` is lambda = 0. Beyond the paper,
// the score can weigh in the plan's closed-form information gain under the belief (PlanGain).
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>

#include "planner/decode.h"
#include "policies/plan_gain.h"
#include "policies/rollout.h"
#include "planner/guided_sampler.h"
#include "sim/policy.h"
#include "planner/planner_config.h"

namespace cdas {

struct PlannerModels {
  PlanModel trajectory;
  PlanModel value;
  std::optional<PlanModel> distance;
  // The most state channels any of them reads (what the planner builds for all of them).
  int state_channels() const {
    return std::max({trajectory.spec.state_channels(), value.spec.state_channels(),
                     distance ? distance->spec.state_channels() : 0});
  }
};

// Loads the planner's checkpoints and checks them against the config's grid and horizon.
std::shared_ptr<const PlannerModels> load_planner_models(const PlannerLayerConfig& config, bool cost_aware);

// How the decoded plans are ranked: score = return_weight * nu + gain_weight * gain -
// rollout_weight * (expected measurements to recovery, RecoveryRollout) - lambda * travel, and which plan's first action is executed (vote_top, see select_by_vote). The
// defaults are Algorithm 1's.
struct PlanRanking {
  double return_weight = 1.0;
  double gain_weight = 0.0;
  EigForm gain_form = EigForm::kBernoulli;
  double gain_discount = 1.0;  // see PlanGain
  double rollout_weight = 0.0;
  RolloutOptions rollout;
  int vote_top = 0;
};

// What a plan's score is made of, for labels: "nu", "gain(discount 0.5)", "rollout(256 draws, horizon 40)",
// "nu + gain(...)"; the travel term of CD-AS is not included.
std::string describe_ranking(const PlanRanking& ranking);

class DiffusionPlannerPolicy final : public Policy {
 public:
  DiffusionPlannerPolicy(std::shared_ptr<const PlannerModels> models, const ActionTable& actions,
                         SamplerOptions options, double cell_size_m, PlanRanking ranking = {});
  int decide(const AgentView& view, Rng& rng) override;

  // The last decision's plans and scores (for tests and tools).
  struct Decision {
    std::vector<int> actions;  // [N * H]
    std::vector<double> travel_cells, scores;
    std::vector<double> gains;  // each plan's information gain (empty when gain_weight is 0)
    std::vector<double> rollout_measurements;  // each plan's rollout value (empty when rollout_weight is 0)
    int best = -1;  // the plan whose first action is executed
  };
  const Decision& last() const { return last_; }
  const SamplerTiming& timing() const { return timing_; }  // summed over decisions
  const GuidedSampler& sampler() const { return sampler_; }
  const PlannerModels& models() const { return *models_; }
  const PlanRanking& ranking() const { return ranking_; }

 private:
  std::shared_ptr<const PlannerModels> models_;
  ActionDecoder decoder_;
  GuidedSampler sampler_;
  double cell_size_m_;
  PlanRanking ranking_;
  PlanGain plan_gain_;
  std::unique_ptr<RecoveryRollout> rollout_;  // built at the first decision, for the belief's sigma
  Decision last_;
  SamplerTiming timing_;
};

// Picks the index of the best score (the first on ties).
int select_best(const std::vector<double>& scores);

// planner.vote_top: among the `top` best-scored plans (actions [N * H], plan p's first action at
// p * H), the first action most of them share; returns the best-scored plan that holds it.
// top <= 1 is select_best; top above N counts every plan.
int select_by_vote(const std::vector<double>& scores, const std::vector<int>& actions, int H, int top);

}  // namespace cdas
