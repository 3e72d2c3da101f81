#include "explain/optimism_bias.h"

#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/files.h"
#include "core/process.h"
#include "core/rng.h"
#include "eval/evaluate.h"
#include "planner/diffuser.h"
#include "planner/learned.h"
#include "sim/team.h"
#include "models/compute.h"

namespace cdas {

namespace {

struct Recorder final : TeamObserver {
  explicit Recorder(const DiffuserPolicy& p) : policy(p) {}
  void on_decision(const AgentView&, int action) override {
    const auto& d = policy.last();
    auto means = d.means.contiguous();
    std::vector<std::vector<float>> frames;
    for (int64_t h = 0; h < means.size(0); ++h) {
      auto f = means[h].flatten();
      frames.emplace_back(f.data_ptr<float>(), f.data_ptr<float>() + f.numel());
    }
    generated.push_back(std::move(frames));
    planned.push_back(d.actions);
    executed.push_back(action);
    values.push_back(d.value);
  }
  void on_measurement(const StepRecord& s) override {
    const auto& m = s.agent_belief->mean();
    real.emplace_back(m.data(), m.data() + m.size());
  }
  const DiffuserPolicy& policy;
  std::vector<std::vector<std::vector<float>>> generated;  // [decision][h][cell]
  std::vector<std::vector<int>> planned;
  std::vector<int> executed;
  std::vector<double> values;
  std::vector<std::vector<float>> real;  // [measurement][cell], after it
};

}  // namespace

OptimismBiasSummary explain_optimism_bias(const Config& c, const OptimismBiasOptions& o, const std::string& scripts_dir) {
  if (c.team.agents != 1)
    throw ConfigError(c.source + ": key 'team.agents': explain optimism-bias replays one agent, got " +
                      std::to_string(c.team.agents));
  if (o.trial < 0 || o.trial >= c.eval.trials)
    throw ConfigError("--trial: expected 0 .. eval.trials - 1 = " + std::to_string(c.eval.trials - 1) + ", got " +
                      std::to_string(o.trial));
  set_compute_threads(c.resolved_threads());
  const Grid grid{c.grid.rows, c.grid.cols};
  const ActionTable actions(grid, c.sensing.fov_depth);
  SharedModels store;
  auto [trajectory, value] = load_diffuser_models(c, store);
  DiffuserPolicy policy(trajectory, value, actions, diffuser_sampler_options(c, *trajectory));
  const TeamSimulator sim(actions, trial_settings(c));
  // The trial's scenario and seed, as `cdas evaluate` draws them.
  const auto seed = static_cast<std::uint64_t>(c.seed);
  const auto ut = static_cast<std::uint64_t>(o.trial);
  const Scenario scenario = indexed_scenario(grid, c.targets.k, 1, seed, ut);
  Recorder rec(policy);
  std::vector<Policy*> team{&policy};
  const EpisodeResult result = sim.run(scenario, team, c.eval.max_measurements, indexed_episode_seed(seed, ut), &rec);

  OptimismBiasSummary sum;
  nlohmann::ordered_json j;
  j["grid"] = {c.grid.rows, c.grid.cols};
  j["sigma"] = c.sensing.sigma;
  j["trial"] = o.trial;
  j["targets"] = scenario.targets;
  j["start"] = scenario.starts.front();
  j["first_recovery"] = result.first_recovery;
  std::vector<nlohmann::ordered_json> decisions;
  const int D = std::min<int>(o.decisions, static_cast<int>(rec.generated.size()));
  for (int d = 0; d < D; ++d) {
    nlohmann::ordered_json e;
    const auto& gen = rec.generated[static_cast<size_t>(d)];
    const int H = static_cast<int>(gen.size());
    e["t"] = d;
    e["value"] = rec.values[static_cast<size_t>(d)];
    e["planned_actions"] = rec.planned[static_cast<size_t>(d)];
    std::vector<std::array<int, 3>> planned_rcd, executed_rcd;
    for (int a : rec.planned[static_cast<size_t>(d)]) {
      const auto& s = actions.action(a);
      planned_rcd.push_back({grid.row(s.cell), grid.col(s.cell), s.dir});
    }
    e["planned"] = planned_rcd;
    // Frame h of the plan is the belief before its action h, i.e. after h of its actions: the
    // real counterpart is the belief after measurement d + h - 1 (frame 0 is the inpainted s_t).
    std::vector<std::vector<float>> real_frames;
    std::vector<int> exec;
    for (int h = 0; h < H; ++h) {
      if (h == 0) {
        real_frames.push_back(gen[0]);
      } else if (d + h - 1 < static_cast<int>(rec.real.size())) {
        real_frames.push_back(rec.real[static_cast<size_t>(d + h - 1)]);
      } else {
        break;
      }
      if (d + h < static_cast<int>(rec.executed.size())) exec.push_back(rec.executed[static_cast<size_t>(d + h)]);
    }
    for (int a : exec) {
      const auto& s = actions.action(a);
      executed_rcd.push_back({grid.row(s.cell), grid.col(s.cell), s.dir});
    }
    e["executed"] = executed_rcd;
    e["generated_means"] = gen;
    e["real_means"] = real_frames;
    for (int h = 1; h < static_cast<int>(real_frames.size()); ++h) {
      const auto& g = gen[static_cast<size_t>(h)];
      const auto& r = real_frames[static_cast<size_t>(h)];
      for (int target : scenario.targets) {
        sum.generated_target_mean += g[static_cast<size_t>(target)] / scenario.targets.size();
        sum.real_target_mean += r[static_cast<size_t>(target)] / scenario.targets.size();
      }
      sum.generated_peak += *std::max_element(g.begin(), g.end());
      sum.real_peak += *std::max_element(r.begin(), r.end());
      ++sum.frames;
    }
    decisions.push_back(std::move(e));
  }
  if (sum.frames > 0) {
    for (double* v : {&sum.generated_target_mean, &sum.real_target_mean, &sum.generated_peak, &sum.real_peak}) *v /= sum.frames;
  }
  sum.decisions = D;
  j["decisions"] = decisions;
  j["summary"] = {{"frames", sum.frames},
                  {"generated_mean_at_target", sum.generated_target_mean},
                  {"real_mean_at_target", sum.real_target_mean},
                  {"generated_peak_mean", sum.generated_peak},
                  {"real_peak_mean", sum.real_peak}};
  j["config"] = nlohmann::json::parse(c.to_json());
  const std::string dir = o.out_dir.empty() ? c.eval.out_dir : o.out_dir;
  make_dirs(dir);
  sum.json = (std::filesystem::path(dir) / "optimism_bias.json").string();
  write_file_atomic(sum.json, j.dump(1));
  const std::string png = (std::filesystem::path(dir) / "optimism_bias.png").string();
  if (run_plot_script(scripts_dir + "/plot_optimism_bias.py", {sum.json, png}, "plot")) sum.png = png;
  return sum;
}

}  // namespace cdas
