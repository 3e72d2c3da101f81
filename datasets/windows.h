// Training datasets cut from an episode file (torch::data datasets). Every window of length H
// of every selected episode, t in {0 .. T-H}, along one agent's own actions: with J agents the
// team's measurements interleave, and a window follows the acting agent's next H actions (its
// belief, position and rewards are recorded per acting agent). With J = 1 that is steps t..t+H-1.
//   PlanWindows:        state s_t [2,R,C] (mean; var), plan [H,R,C] in {-1,+1} (the action masks),
//                       rewards [H], return R_t = sum_h gamma^h r_{t+h}, distance (cells travelled
//                       between consecutive plan actions), first_leg (from the agent's cell to
//                       the first action), position (the agent's cell at t), actions [H] (ids).
//   StateActionWindows: PlanWindows plus the states along the window [H,2,R,C] (for Diffuser).
//   Transitions:        (s_t, a_t, r_t, s_{t+1}, done) for IQL; done at the episode's last step.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "datasets/episodes.h"
#include "policies/rollout.h"

namespace cdas {

// What a window's return R holds. kRealised: the discounted sum of the rewards the data policy
// received (the paper's target). The search values are computed from the window's belief instead:
// kPlanGain, the plan's expected information gain with its h-th action's marginal gain discounted
// by gamma^h (policies/plan_gain.h); kRollout, minus the expected measurements to recovery when
// the plan's first action is taken and greedy EIG follows (policies/rollout.h).
enum class ReturnTarget { kRealised, kPlanGain, kRollout };
ReturnTarget parse_return_target(const std::string& name);

// Which actions a window's alternatives are. kTopEig: the highest-EIG ones, ties by action id.
// kSampled: drawn without replacement with weight exp((EIG / max EIG - 1) / temperature), so that
// they spread over the near-greedy actions a sampler proposes (many tie at the top in a team's
// early beliefs) instead of the lowest ids among them.
enum class AlternativeChoice { kTopEig, kSampled };
AlternativeChoice parse_alternative_choice(const std::string& name);

struct SearchTargetOptions {
  ReturnTarget target = ReturnTarget::kRealised;
  // Besides its own, each window is also given with its first action replaced by each of
  // `alternatives` other actions (`choice`; the data policy's own action excluded), with that
  // plan's search value: a ranker must tell these apart at decision time.
  // Only the plan's first frame, actions[0], distance, first_leg and the return change; the
  // rewards stay those the data policy received.
  int alternatives = 0;
  AlternativeChoice choice = AlternativeChoice::kTopEig;
  double temperature = 0.2;  // kSampled: in units of the belief's largest action EIG
  // Each window's values minus their mean over its variants: the model then learns how the plans
  // of one belief differ, which is all a ranker compares, and not how far along the search is.
  bool centre = false;
  RolloutOptions rollout;  // kRollout's draws
  std::uint64_t seed = 0;  // the rollout draws of a window depend on (seed, episode, step) only
  int threads = 1;
};

struct WindowOptions {
  WindowOptions(int horizon_ = 8, double gamma_ = 0.99, SearchTargetOptions search_ = {})
      : horizon(horizon_), gamma(gamma_), search(search_) {}
  int horizon;
  double gamma;
  SearchTargetOptions search;
};

// A seeded split of episode indices into training and validation parts (by episode, so no
// window of a validation episode is seen in training).
struct EpisodeSplit {
  std::vector<std::int64_t> train, val;
};
EpisodeSplit split_episodes(std::int64_t episodes, double val_fraction, std::uint64_t seed);

// Where a batch sits in the global batch of a data-parallel step: the noise of sample i is
// drawn for the whole global batch and sliced, so every world size trains on the same numbers.
struct BatchSlice {
  std::int64_t offset = 0;
  std::int64_t total = 0;  // 0: the batch is the whole batch
};

struct PlanWindow {
  torch::Tensor state, plan, rewards, ret, distance, first_leg, position, actions, states;
  BatchSlice slice;
};

// Shared cut of the episodes into windows; the datasets below are thin views of it.
class WindowIndex {
 public:
  WindowIndex(std::shared_ptr<const EpisodeFile> file, std::vector<std::int64_t> episodes, WindowOptions options);
  // With search targets and alternatives, window i is variant i % (1 + alternatives) of the
  // cut's window i / (1 + alternatives); variant 0 is the data policy's own plan.
  std::size_t size() const { return starts_.size() * variants(); }
  const EpisodeFile& file() const { return *file_; }
  const WindowOptions& options() const { return opt_; }
  std::int64_t episode_of(std::size_t i) const { return lists_[starts_[i / variants()].first].episode; }
  // The episode step of the window's first action.
  int step_of(std::size_t i) const {
    const auto& s = starts_[i / variants()];
    return lists_[s.first].steps[static_cast<size_t>(s.second)];
  }
  // Fills one window; `with_states` adds the states along the window.
  PlanWindow window(std::size_t i, bool with_states) const;
  // A batch of windows stacked along a new first dimension.
  PlanWindow batch(const std::vector<std::size_t>& indices, bool with_states) const;

 private:
  std::shared_ptr<const EpisodeFile> file_;
  WindowOptions opt_;
  // One list per (episode, agent): the episode steps of that agent's actions, in order.
  struct StepList {
    std::int64_t episode;
    std::vector<int> steps;
  };
  std::vector<StepList> lists_;
  std::vector<std::pair<std::size_t, int>> starts_;  // (list, position in the list)
  std::size_t variants() const {
    return opt_.search.target == ReturnTarget::kRealised ? 1 : static_cast<std::size_t>(1 + opt_.search.alternatives);
  }
  void compute_search_targets();
  std::vector<std::vector<float>> masks_;  // per action id, {-1,+1}
  std::vector<int> action_cell_;
  // Search targets, per window: its first action id and the search value of the plan.
  std::vector<int> first_action_;
  std::vector<float> search_value_;
};

class PlanWindows : public torch::data::datasets::Dataset<PlanWindows, PlanWindow> {
 public:
  explicit PlanWindows(std::shared_ptr<const WindowIndex> index) : index_(std::move(index)) {}
  PlanWindow get(size_t i) override { return index_->window(i, false); }
  torch::optional<size_t> size() const override { return index_->size(); }
  PlanWindow batch(const std::vector<std::size_t>& indices) const { return index_->batch(indices, false); }

 private:
  std::shared_ptr<const WindowIndex> index_;
};

class StateActionWindows : public torch::data::datasets::Dataset<StateActionWindows, PlanWindow> {
 public:
  explicit StateActionWindows(std::shared_ptr<const WindowIndex> index) : index_(std::move(index)) {}
  PlanWindow get(size_t i) override { return index_->window(i, true); }
  torch::optional<size_t> size() const override { return index_->size(); }
  PlanWindow batch(const std::vector<std::size_t>& indices) const { return index_->batch(indices, true); }

 private:
  std::shared_ptr<const WindowIndex> index_;
};

struct Transition {
  torch::Tensor state, action, reward, next_state, done;
};

class Transitions : public torch::data::datasets::Dataset<Transitions, Transition> {
 public:
  Transitions(std::shared_ptr<const EpisodeFile> file, std::vector<std::int64_t> episodes);
  Transition get(size_t i) override;
  torch::optional<size_t> size() const override { return items_.size(); }
  Transition batch(const std::vector<std::size_t>& indices) const;

 private:
  std::shared_ptr<const EpisodeFile> file_;
  std::vector<std::pair<std::int64_t, int>> items_;
};

// The belief at step t of episode e as the network state [2, R, C].
torch::Tensor episode_state(const EpisodeFile& file, std::int64_t episode, int t);

}  // namespace cdas
