#include "datasets/windows.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/parallel.h"
#include "core/rng.h"
#include "policies/gain_maps.h"
#include "policies/plan_gain.h"
#include "sim/actions.h"
#include "sim/grid.h"

namespace cdas {

ReturnTarget parse_return_target(const std::string& name) {
  if (name == "realised") return ReturnTarget::kRealised;
  if (name == "plan_gain") return ReturnTarget::kPlanGain;
  if (name == "rollout") return ReturnTarget::kRollout;
  throw std::invalid_argument("return target '" + name + "': expected realised, plan_gain or rollout");
}

AlternativeChoice parse_alternative_choice(const std::string& name) {
  if (name == "top_eig") return AlternativeChoice::kTopEig;
  if (name == "sampled") return AlternativeChoice::kSampled;
  throw std::invalid_argument("alternatives '" + name + "': expected top_eig or sampled");
}

EpisodeSplit split_episodes(std::int64_t episodes, double val_fraction, std::uint64_t seed) {
  std::vector<std::int64_t> order(static_cast<size_t>(episodes));
  std::iota(order.begin(), order.end(), 0);
  Rng rng(derive_seed(seed, {0x5B117}));
  shuffle(order, rng);
  std::int64_t n_val = static_cast<std::int64_t>(std::llround(val_fraction * static_cast<double>(episodes)));
  if (val_fraction > 0 && n_val == 0 && episodes > 1) n_val = 1;
  EpisodeSplit s;
  s.val.assign(order.begin(), order.begin() + n_val);
  s.train.assign(order.begin() + n_val, order.end());
  std::sort(s.val.begin(), s.val.end());
  std::sort(s.train.begin(), s.train.end());
  return s;
}

torch::Tensor episode_state(const EpisodeFile& file, std::int64_t e, int t) {
  const EpisodeShape& s = file.shape();
  const std::int64_t n = s.cells();
  const auto& all = file.all();
  const size_t off = (static_cast<size_t>(e) * static_cast<size_t>(s.steps + 1) + static_cast<size_t>(t)) * size_t(n);
  torch::Tensor out = torch::empty({2, s.rows, s.cols}, torch::kFloat32);
  float* p = out.data_ptr<float>();
  std::copy(all.mean.begin() + static_cast<std::ptrdiff_t>(off), all.mean.begin() + static_cast<std::ptrdiff_t>(off + size_t(n)), p);
  std::copy(all.var.begin() + static_cast<std::ptrdiff_t>(off), all.var.begin() + static_cast<std::ptrdiff_t>(off + size_t(n)), p + n);
  return out;
}

WindowIndex::WindowIndex(std::shared_ptr<const EpisodeFile> file, std::vector<std::int64_t> episodes, WindowOptions o)
    : file_(std::move(file)), opt_(o) {
  const EpisodeShape& s = file_->shape();
  if (o.horizon < 1 || o.horizon > s.steps)
    throw std::invalid_argument("windows.horizon = " + std::to_string(o.horizon) + " must be in [1, " +
                                std::to_string(s.steps) + "], the steps per episode of '" + file_->path() + "'");
  const ActionTable actions(Grid{s.rows, s.cols}, file_->info().fov_depth);
  for (int a = 0; a < actions.size(); ++a) {
    std::vector<float> m = actions.mask(a);
    for (float& x : m) x = 2.0f * x - 1.0f;
    masks_.push_back(std::move(m));
    action_cell_.push_back(actions.action(a).cell);
  }
  const int agents = std::max(1, file_->info().agents);
  for (std::int64_t e : episodes) {
    if (e < 0 || e >= file_->episodes()) throw std::out_of_range("episode index " + std::to_string(e));
    std::vector<StepList> per_agent(static_cast<size_t>(agents), StepList{e, {}});
    for (int t = 0; t < s.steps; ++t) {
      const int agent = agents == 1 ? 0 : file_->all().agent[static_cast<size_t>(e) * size_t(s.steps) + size_t(t)];
      per_agent[static_cast<size_t>(agent)].steps.push_back(t);
    }
    for (auto& list : per_agent) {
      const int count = static_cast<int>(list.steps.size());
      if (count < o.horizon) continue;
      lists_.push_back(std::move(list));
      for (int k = 0; k + o.horizon <= count; ++k) starts_.push_back({lists_.size() - 1, k});
    }
  }
  if (o.search.target != ReturnTarget::kRealised) compute_search_targets();
}

void WindowIndex::compute_search_targets() {
  const SearchTargetOptions& o = opt_.search;
  if (o.alternatives < 0) throw std::invalid_argument("search targets: alternatives must be >= 0");
  if (o.centre && o.alternatives == 0)
    throw std::invalid_argument("search targets: centring needs alternatives (with none every value is 0)");
  if (!(o.temperature > 0)) throw std::invalid_argument("search targets: the alternatives' temperature must be > 0");
  const EpisodeShape& s = file_->shape();
  const Grid grid{s.rows, s.cols};
  const double sigma = file_->info().sigma;
  const auto maps = GainMaps::shared(sigma, grid, file_->info().fov_depth);
  const ActionTable& table = maps->actions();
  const std::size_t V = variants(), n = static_cast<std::size_t>(s.cells());
  first_action_.assign(starts_.size() * V, -1);
  search_value_.assign(starts_.size() * V, 0.0f);
  const int threads = std::max(1, o.threads);
  const int H = opt_.horizon;
  const std::int64_t total = static_cast<std::int64_t>(starts_.size());
  // Each thread with its own rollout, plan scorer and working vectors; a window's numbers depend on
  // its own seed only, so not on the thread that computes them.
  struct Worker {
    RecoveryRollout rollout;
    PlanGain plan_gain;
    std::vector<double> action_gain, key;
    std::vector<int> order, plan;
  };
  const auto actions = static_cast<size_t>(table.size());
  const auto make_worker = [&] {
    return Worker{RecoveryRollout(table, sigma, o.rollout), PlanGain(EigForm::kBernoulli), {}, std::vector<double>(actions),
                  std::vector<int>(actions), std::vector<int>(static_cast<size_t>(H))};
  };
  parallel_for_each_with(0, total, threads, make_worker, [&](std::int64_t w, Worker& worker) {
    auto& [rollout, plan_gain, action_gain, key, order, plan] = worker;
    {
      const auto& start = starts_[static_cast<size_t>(w)];
      const StepList& list = lists_[start.first];
      const int t = list.steps[static_cast<size_t>(start.second)];
      const torch::Tensor state = episode_state(*file_, list.episode, t);
      const float* mean = state.data_ptr<float>();
      const float* var = mean + n;
      const KalmanBelief belief = maps->belief(mean, var);
      for (int h = 0; h < H; ++h) {
        const size_t step = static_cast<size_t>(list.episode) * size_t(s.steps) + size_t(list.steps[size_t(start.second + h)]);
        plan[static_cast<size_t>(h)] = file_->all().action[step * 4 + 3];
      }
      const int own = plan[0];
      std::vector<int> firsts{own};
      if (o.alternatives > 0) {
        maps->action_gains(mean, var, action_gain);
        const std::vector<double>* rank_by = &action_gain;
        if (o.choice == AlternativeChoice::kSampled) {
          // Gumbel top-k: the largest log weight + Gumbel noise, a draw without replacement.
          const double top = std::max(*std::max_element(action_gain.begin(), action_gain.end()), 1e-300);
          Rng pick(derive_seed(o.seed, {0xA17E4, static_cast<std::uint64_t>(list.episode), static_cast<std::uint64_t>(t)}));
          for (size_t a = 0; a < key.size(); ++a)
            key[a] = (action_gain[a] / top - 1.0) / o.temperature - std::log(-std::log1p(-pick.uniform()));
          rank_by = &key;
        }
        const std::vector<double>& score = *rank_by;
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[size_t(a)] > score[size_t(b)]; });
        for (int a : order) {
          if (static_cast<int>(firsts.size()) > o.alternatives) break;
          if (a != own) firsts.push_back(a);
        }
        while (static_cast<int>(firsts.size()) <= o.alternatives) firsts.push_back(own);  // fewer actions than asked
      }
      if (o.target == ReturnTarget::kRollout) {
        Rng rng(derive_seed(o.seed, {0x5EA7C4, static_cast<std::uint64_t>(list.episode), static_cast<std::uint64_t>(t)}));
        rollout.reset(belief, rng);
      } else {
        plan_gain.reset();
      }
      for (size_t v = 0; v < firsts.size(); ++v) {
        plan[0] = firsts[v];
        const double value = o.target == ReturnTarget::kRollout
                                 ? -rollout.expected_measurements(plan[0])
                                 : plan_gain(belief, table, plan.data(), H, opt_.gamma);
        first_action_[static_cast<size_t>(w) * V + v] = firsts[v];
        search_value_[static_cast<size_t>(w) * V + v] = static_cast<float>(value);
      }
      if (o.centre) {
        float* values = search_value_.data() + static_cast<size_t>(w) * V;
        double average = 0;
        for (size_t v = 0; v < V; ++v) average += values[v];
        average /= static_cast<double>(V);
        for (size_t v = 0; v < V; ++v) values[v] = static_cast<float>(values[v] - average);
      }
    }
  });
}

PlanWindow WindowIndex::window(std::size_t i, bool with_states) const {
  const EpisodeShape& s = file_->shape();
  if (i >= size()) throw std::out_of_range("window " + std::to_string(i) + " of " + std::to_string(size()));
  const std::size_t variant = i;
  i /= variants();
  const std::size_t list_index = starts_.at(i).first;
  const int offset = starts_.at(i).second;  // not a structured binding: C++17 lambdas cannot capture one
  const StepList& list = lists_[list_index];
  const std::int64_t e = list.episode;
  const int t = list.steps[static_cast<size_t>(offset)];
  auto step_at = [&](int h) { return list.steps[static_cast<size_t>(offset + h)]; };
  const int H = opt_.horizon;
  const std::int64_t n = s.cells();
  const Grid grid{s.rows, s.cols};
  const auto& all = file_->all();
  PlanWindow w;
  w.state = episode_state(*file_, e, t);
  w.plan = torch::empty({H, s.rows, s.cols}, torch::kFloat32);
  w.rewards = torch::empty({H}, torch::kFloat32);
  w.actions = torch::empty({H}, torch::kInt64);
  float* plan = w.plan.data_ptr<float>();
  float* rew = w.rewards.data_ptr<float>();
  std::int64_t* act = w.actions.data_ptr<std::int64_t>();
  double ret = 0, discount = 1, distance = 0;
  int prev_cell = -1;
  for (int h = 0; h < H; ++h) {
    const size_t step = static_cast<size_t>(e) * size_t(s.steps) + size_t(step_at(h));
    const int id = h == 0 && !first_action_.empty() ? first_action_[variant] : all.action[step * 4 + 3];
    const auto& m = masks_[static_cast<size_t>(id)];
    std::copy(m.begin(), m.end(), plan + h * n);
    rew[h] = all.reward[step];
    act[h] = id;
    ret += discount * all.reward[step];
    discount *= opt_.gamma;
    const int cell = action_cell_[static_cast<size_t>(id)];
    if (prev_cell >= 0) distance += grid.distance(prev_cell, cell);
    prev_cell = cell;
  }
  const int position = all.position[static_cast<size_t>(e) * size_t(s.steps + 1) + size_t(t)];
  const int first = action_cell_[static_cast<size_t>(act[0])];
  w.ret = torch::tensor(search_value_.empty() ? static_cast<float>(ret) : search_value_[variant]);
  w.distance = torch::tensor(static_cast<float>(distance));
  w.first_leg = torch::tensor(static_cast<float>(grid.distance(position, first)));
  w.position = torch::tensor(static_cast<std::int64_t>(position));
  if (with_states) {
    w.states = torch::empty({H, 2, s.rows, s.cols}, torch::kFloat32);
    for (int h = 0; h < H; ++h) w.states[h].copy_(episode_state(*file_, e, step_at(h)));
  }
  return w;
}

PlanWindow WindowIndex::batch(const std::vector<std::size_t>& indices, bool with_states) const {
  std::vector<torch::Tensor> state, plan, rewards, ret, distance, first_leg, position, actions, states;
  for (std::size_t i : indices) {
    PlanWindow w = window(i, with_states);
    state.push_back(w.state);
    plan.push_back(w.plan);
    rewards.push_back(w.rewards);
    ret.push_back(w.ret);
    distance.push_back(w.distance);
    first_leg.push_back(w.first_leg);
    position.push_back(w.position);
    actions.push_back(w.actions);
    if (with_states) states.push_back(w.states);
  }
  PlanWindow b;
  b.state = torch::stack(state);
  b.plan = torch::stack(plan);
  b.rewards = torch::stack(rewards);
  b.ret = torch::stack(ret);
  b.distance = torch::stack(distance);
  b.first_leg = torch::stack(first_leg);
  b.position = torch::stack(position);
  b.actions = torch::stack(actions);
  if (with_states) b.states = torch::stack(states);
  return b;
}

Transitions::Transitions(std::shared_ptr<const EpisodeFile> file, std::vector<std::int64_t> episodes)
    : file_(std::move(file)) {
  for (std::int64_t e : episodes) {
    if (e < 0 || e >= file_->episodes()) throw std::out_of_range("episode index " + std::to_string(e));
    for (int t = 0; t < file_->shape().steps; ++t) items_.push_back({e, t});
  }
}

Transition Transitions::get(size_t i) {
  const auto [e, t] = items_.at(i);
  const EpisodeShape& s = file_->shape();
  const size_t step = static_cast<size_t>(e) * size_t(s.steps) + size_t(t);
  Transition tr;
  tr.state = episode_state(*file_, e, t);
  tr.next_state = episode_state(*file_, e, t + 1);
  tr.action = torch::tensor(static_cast<std::int64_t>(file_->all().action[step * 4 + 3]));
  tr.reward = torch::tensor(file_->all().reward[step]);
  tr.done = torch::tensor(t + 1 == s.steps ? 1.0f : 0.0f);
  return tr;
}

Transition Transitions::batch(const std::vector<std::size_t>& indices) const {
  std::vector<torch::Tensor> s, a, r, n, d;
  for (std::size_t i : indices) {
    Transition t = const_cast<Transitions*>(this)->get(i);
    s.push_back(t.state);
    a.push_back(t.action);
    r.push_back(t.reward);
    n.push_back(t.next_state);
    d.push_back(t.done);
  }
  return {torch::stack(s), torch::stack(a), torch::stack(r), torch::stack(n), torch::stack(d)};
}

}  // namespace cdas
