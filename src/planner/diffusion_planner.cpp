#include "planner/diffusion_planner.h"

#include <ATen/CPUGeneratorImpl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "core/limits.h"
#include "core/parallel.h"
#include "planner/planner_config.h"
#include "planner/learned.h"
#include "models/checkpoint.h"
#include "models/compute.h"

namespace cdas {

int select_best(const std::vector<double>& scores) {
  int best = -1;
  for (size_t i = 0; i < scores.size(); ++i)
    if (best < 0 || scores[i] > scores[static_cast<size_t>(best)]) best = static_cast<int>(i);
  return best;
}

int select_by_vote(const std::vector<double>& scores, const std::vector<int>& actions, int H, int top) {
  if (top <= 1 || scores.size() <= 1) return select_best(scores);
  std::vector<int> order(scores.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  // Best first; equal scores keep their index order, as select_best does.
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return scores[static_cast<size_t>(a)] > scores[static_cast<size_t>(b)]; });
  const size_t K = std::min(order.size(), static_cast<size_t>(top));
  auto first = [&](int p) { return actions[static_cast<size_t>(p) * static_cast<size_t>(H)]; };
  std::map<int, int> votes;  // first action -> plans among the top K
  int most = 0;
  for (size_t r = 0; r < K; ++r) most = std::max(most, ++votes[first(order[r])]);
  // The best-scored plan whose first action has the most votes: ties go to the better plan.
  for (size_t r = 0; r < K; ++r)
    if (votes[first(order[r])] == most) return order[r];
  return order[0];
}

std::shared_ptr<const PlannerModels> load_planner_models(const PlannerLayerConfig& c, bool cost_aware) {
  auto models = std::make_shared<PlannerModels>();
  auto check = [&](const PlanModel& m, const std::string& key, const std::string& path) {
    check_model_world(c, m, key, path);
  };
  models->trajectory = load_model(c.planner.trajectory, "trajectory");
  check(models->trajectory, "planner.trajectory", c.planner.trajectory);
  if (c.planner.horizon != 0 && c.planner.horizon != models->trajectory.spec.horizon)
    throw ConfigError(c.source + ": key 'planner.horizon': " + std::to_string(c.planner.horizon) +
                      ", but checkpoint '" + c.planner.trajectory + "' plans " +
                      std::to_string(models->trajectory.spec.horizon) + " steps (use 0 to take it from the checkpoint)");
  models->value = load_model(c.planner.return_model, "return");
  check(models->value, "planner.return", c.planner.return_model);
  if (models->value.spec.horizon != models->trajectory.spec.horizon)
    throw ConfigError(c.source + ": key 'planner.return': checkpoint horizon " +
                      std::to_string(models->value.spec.horizon) + " differs from the trajectory model's " +
                      std::to_string(models->trajectory.spec.horizon));
  if (cost_aware && c.planner.lambda > 0 && c.planner.guidance != "none") {
    if (c.planner.distance.empty())
      throw ConfigError(c.source + ": key 'planner.distance': cdas with lambda > 0 needs a distance checkpoint");
    models->distance = load_model(c.planner.distance, "distance");
    check(*models->distance, "planner.distance", c.planner.distance);
  }
  // device: auto takes CUDA when present; the CPU is the fallback.
  const torch::Device device = resolve_device(c.device);
  if (!device.is_cpu()) {
    models->trajectory.module->to(device);
    models->value.module->to(device);
    if (models->distance) models->distance->module->to(device);
  }
  return models;
}

DiffusionPlannerPolicy::DiffusionPlannerPolicy(std::shared_ptr<const PlannerModels> models, const ActionTable& actions,
                                               SamplerOptions options, double cell_size_m, PlanRanking ranking)
    : models_(std::move(models)),
      decoder_(actions),
      sampler_(models_->trajectory, models_->value, models_->distance, options),
      cell_size_m_(cell_size_m),
      ranking_(ranking),
      plan_gain_(ranking.gain_form) {}

int DiffusionPlannerPolicy::decide(const AgentView& view, Rng& rng) {
  torch::NoGradGuard no_grad;
  const Grid& g = view.actions.grid();
  auto state = agent_state(view.belief, view.actions, view.position, models_->state_channels());
  // Noise always comes from a CPU generator (the same plans on any device, up to rounding).
  at::Generator gen = at::detail::createCPUGenerator(rng.next_u64());
  const torch::Device device = models_->trajectory.module->parameters().front().device();
  if (!device.is_cpu()) state = state.to(device);
  const torch::Tensor plans = sampler_.sample(state, gen, &timing_).cpu().contiguous();
  const int N = static_cast<int>(plans.size(0)), H = static_cast<int>(plans.size(1));
  decoder_.decode(plans, view.position, last_.actions, last_.travel_cells);
  const double lambda = sampler_.options().lambda;
  last_.scores.resize(static_cast<size_t>(N));
  for (int p = 0; p < N; ++p)
    last_.scores[static_cast<size_t>(p)] = -lambda * last_.travel_cells[static_cast<size_t>(p)] * cell_size_m_;
  if (ranking_.return_weight != 0.0) {
    auto frames = decoder_.frames_of(last_.actions, N, H).to(device);
    auto states = state.unsqueeze(0).expand({N, state.size(0), g.rows, g.cols});
    // Scored in the sampler's chunks, so this call stays within the same memory.
    const int64_t chunk = sampler_.options().max_batch > 0 ? sampler_.options().max_batch : N;
    auto value = torch::empty({N}, frames.options());
    for (int64_t b = 0; b < N; b += chunk) {
      const int64_t e = std::min<int64_t>(N, b + chunk);
      value.narrow(0, b, e - b).copy_(models_->value.forward(states.narrow(0, b, e - b).contiguous(),
                                                              frames.narrow(0, b, e - b),
                                                              torch::zeros({e - b}, frames.options())));
    }
    value = value.cpu().contiguous();
    const float* v = value.data_ptr<float>();
    for (int p = 0; p < N; ++p) last_.scores[static_cast<size_t>(p)] += ranking_.return_weight * v[p];
  }
  last_.gains.clear();
  if (ranking_.gain_weight != 0.0) {
    plan_gain_.reset();
    last_.gains.resize(static_cast<size_t>(N));
    for (int p = 0; p < N; ++p) {
      const size_t at = static_cast<size_t>(p);
      last_.gains[at] = plan_gain_(view.belief, view.actions, last_.actions.data() + at * static_cast<size_t>(H), H,
                                   ranking_.gain_discount);
      last_.scores[at] += ranking_.gain_weight * last_.gains[at];
    }
  }
  last_.rollout_measurements.clear();
  if (ranking_.rollout_weight != 0.0) {
    if (!rollout_) rollout_ = std::make_unique<RecoveryRollout>(view.actions, view.belief.sigma(), ranking_.rollout);
    rollout_->reset(view.belief, rng);
    // The rollout depends on the first action alone: one per distinct first action.
    std::map<int, size_t> slot_of_first;
    std::vector<int> firsts;
    for (int p = 0; p < N; ++p) {
      const int first = last_.actions[static_cast<size_t>(p) * static_cast<size_t>(H)];
      if (slot_of_first.emplace(first, firsts.size()).second) firsts.push_back(first);
    }
    // On the sampler's workers, in blocks of draws of one action taken in turn (rollouts differ in
    // length); the sum of the integer counts is the same in any order.
    const int64_t M = rollout_->options().samples, F = static_cast<int64_t>(firsts.size());
    constexpr int64_t kDrawsPerBlock = 8;
    const int64_t blocks_per_first = (M + kDrawsPerBlock - 1) / kDrawsPerBlock;
    std::vector<int> per_draw(static_cast<size_t>(F * M));
    parallel_for_each_with(
        0, F * blocks_per_first, sampler_.options().workers, [] { return RolloutScratch{}; },
        [&](int64_t block, RolloutScratch& scratch) {
          const int64_t f = block / blocks_per_first, m0 = (block % blocks_per_first) * kDrawsPerBlock;
          for (int64_t m = m0; m < std::min(M, m0 + kDrawsPerBlock); ++m)
            per_draw[static_cast<size_t>(f * M + m)] =
                rollout_->measurements_of_draw(firsts[static_cast<size_t>(f)], static_cast<int>(m), scratch);
        });
    std::vector<double> measurements(static_cast<size_t>(F));
    for (int64_t f = 0; f < F; ++f) {
      long total = 0;
      for (int64_t m = 0; m < M; ++m) total += per_draw[static_cast<size_t>(f * M + m)];
      measurements[static_cast<size_t>(f)] = static_cast<double>(total) / static_cast<double>(M);
    }
    last_.rollout_measurements.resize(static_cast<size_t>(N));
    for (int p = 0; p < N; ++p) {
      const size_t at = static_cast<size_t>(p);
      const double m = measurements[slot_of_first[last_.actions[at * static_cast<size_t>(H)]]];
      last_.rollout_measurements[at] = m;
      last_.scores[at] -= ranking_.rollout_weight * m;
    }
  }
  last_.best = select_by_vote(last_.scores, last_.actions, H, ranking_.vote_top);
  return last_.actions[static_cast<size_t>(last_.best) * static_cast<size_t>(H)];
}

std::string describe_ranking(const PlanRanking& r) {
  const auto number = [](double x) {
    std::ostringstream o;
    o << x;  // %g-like: 0.5, 2, 1e+09
    return o.str();
  };
  const auto weighted = [&](double w, const std::string& what) { return w == 1.0 ? what : number(w) + " " + what; };
  std::vector<std::string> parts;
  if (r.return_weight != 0.0) parts.push_back(weighted(r.return_weight, "nu"));
  if (r.gain_weight != 0.0)
    parts.push_back(weighted(r.gain_weight, r.gain_discount == 1.0 ? "gain" : "gain(discount " + number(r.gain_discount) + ")"));
  if (r.rollout_weight != 0.0)
    parts.push_back(weighted(r.rollout_weight, "rollout(" + std::to_string(r.rollout.samples) + " draws, horizon " +
                                                   std::to_string(r.rollout.horizon) + ")"));
  if (parts.empty()) return "travel only";
  std::string out = parts[0];
  for (size_t i = 1; i < parts.size(); ++i) out += " + " + parts[i];
  return out;
}

namespace {

SamplerOptions sampler_options(const PlannerLayerConfig& c, bool cost_aware, const PlanModel& trajectory) {
  SamplerOptions o;
  o.samples = c.planner.samples;
  o.steps = c.planner.steps_for(cost_aware);
  o.alpha = c.planner.alpha_for(cost_aware);
  o.lambda = cost_aware ? c.planner.lambda : 0.0;
  o.guidance = parse_guidance(c.planner.guidance);
  o.sampler = parse_sampler(c.planner.sampler_for(cost_aware));
  o.eta = c.planner.eta_for(cost_aware);
  o.n_guide_steps = c.planner.n_guide_steps;
  o.t_stopgrad = c.planner.t_stopgrad;
  o.clip = trajectory.spec.clip;
  o.workers = c.planner.workers;
  if (o.steps > trajectory.spec.diffusion_steps)
    throw ConfigError(c.source + ": key '" + c.planner.steps_key(cost_aware) + "': " + std::to_string(o.steps) +
                      " sampling steps, but the trajectory model was trained with " +
                      std::to_string(trajectory.spec.diffusion_steps));
  return o;
}

// The plans per model call that keep one decision within limits.max_memory_mb: 0 (all of them)
// when they fit, else the largest chunk that does. Throws naming planner.samples and the size
// needed when not even one plan at a time fits beside the N plans' own buffers.
int decision_max_batch(const PlannerLayerConfig& c, const PlannerModels& m, const std::string& name) {
  double per_plan = m.trajectory.spec.floats_per_plan(false) + m.value.spec.floats_per_plan(true);
  if (m.distance) per_plan += m.distance->spec.floats_per_plan(true);
  per_plan *= 4.0;
  const auto& s = m.trajectory.spec;
  const double N = c.planner.samples;
  const double buffers = 4.0 * N * s.horizon * s.frame_channels * s.rows * s.cols * 6;  // x, mean, noise, frames, ...
  const double budget = static_cast<double>(max_memory_mb()) * 1024 * 1024;
  const std::string what = "one " + name + " decision with planner.samples = " + std::to_string(c.planner.samples) +
                           " on a " + std::to_string(c.grid.rows) + "x" + std::to_string(c.grid.cols) + " grid";
  if (buffers + per_plan * N <= budget) return 0;
  const int workers = std::max(1, c.planner.workers);
  const double chunk = std::floor((budget - buffers) / (per_plan * workers));
  if (!(chunk >= 1)) check_memory(buffers + per_plan * workers, what + " (one plan per model call)", "fewer planner.samples");
  static std::once_flag said;
  std::call_once(said, [&] {
    spdlog::info("{}: all {} plans at once would need about {:.0f} MB, over limits.max_memory_mb = {}; the models "
                 "take {} plans a call", name, c.planner.samples, (buffers + per_plan * N) / (1024.0 * 1024.0),
                 max_memory_mb(), static_cast<long long>(chunk));
  });
  return static_cast<int>(std::min(chunk, N));
}

// Checkpoints are loaded once per registry and shared by every agent and trial.
struct ModelCache {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const PlannerModels>> loaded;
  std::shared_ptr<const PlannerModels> get(const PlannerLayerConfig& c, bool cost_aware) {
    const std::string key = c.planner.trajectory + "|" + c.planner.return_model + "|" +
                            (cost_aware ? c.planner.distance : std::string()) + "|" + c.grid_key();
    std::lock_guard<std::mutex> lock(mutex);
    auto it = loaded.find(key);
    if (it == loaded.end()) it = loaded.emplace(key, load_planner_models(c, cost_aware)).first;
    return it->second;
  }
};

}  // namespace

void register_diffusion_planner_policies(PolicyRegistry& registry) {
  auto cache = std::make_shared<ModelCache>();
  for (bool cost_aware : {false, true}) {
    registry.add(
        cost_aware ? "cdas" : "das", learned_policy_summary(cost_aware ? "cdas" : "das"),
        [cache, cost_aware](const PolicyContext& ctx) -> std::unique_ptr<Policy> {
          // One LibTorch thread per trial, trials in parallel on `threads` workers: the networks
          // are small, and on 2 cores two intra-op threads ran the U-Net 3.5x slower than one.
          set_compute_threads(1);
          const auto& c = ctx.config_as<PlannerLayerConfig>();
          auto models = cache->get(c, cost_aware);
          SamplerOptions options = sampler_options(c, cost_aware, models->trajectory);
          options.max_batch = decision_max_batch(c, *models, cost_aware ? "cdas" : "das");
          PlanRanking ranking;
          ranking.return_weight = c.planner.return_weight_for(cost_aware);
          ranking.gain_weight = c.planner.gain_weight_for(cost_aware);
          ranking.gain_form = parse_eig_form(c.planner.gain_form, "planner.gain_form");
          ranking.gain_discount = c.planner.gain_discount_for(cost_aware);
          ranking.vote_top = c.planner.vote_top;
          ranking.rollout_weight = c.planner.rollout_weight_for(cost_aware);
          if (ranking.rollout_weight != 0.0) ranking.rollout = rollout_options(c);
          return std::make_unique<DiffusionPlannerPolicy>(models, ctx.actions, options, c.cost.cell_size_m, ranking);
        });
  }
}

}  // namespace cdas
