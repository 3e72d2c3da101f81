#include "planner/learned.h"

#include <spdlog/spdlog.h>

#include <cmath>

#include "planner/planner_config.h"
#include "models/checkpoint.h"
#include "models/compute.h"

namespace cdas {

void register_learned_policies(PolicyRegistry& registry) {
  register_diffusion_planner_policies(registry);
  register_iql_policy(registry);
  register_diffusion_policy_policy(registry);
  register_diffuser_policy(registry);
}

torch::Tensor belief_state(const KalmanBelief& b, const Grid& g) {
  auto state = torch::empty({2, g.rows, g.cols});
  float* s = state.data_ptr<float>();
  for (int i = 0; i < g.cells(); ++i) {
    s[i] = static_cast<float>(b.mean()[i]);
    s[g.cells() + i] = static_cast<float>(b.var()[i]);
  }
  return state;
}

torch::Tensor agent_state(const KalmanBelief& b, const Grid& g, int position) {
  if (position < 0 || position >= g.cells())
    throw std::out_of_range("agent_state: cell " + std::to_string(position) + " is outside the " + std::to_string(g.rows) +
                            "x" + std::to_string(g.cols) + " grid");
  return append_position(belief_state(b, g).unsqueeze(0), torch::tensor({position})).squeeze(0);
}

torch::Tensor agent_state(const KalmanBelief& b, const ActionTable& actions, int position, int channels) {
  auto state = agent_state(b, actions.grid(), position);
  if (channels <= 3) return state;
  return append_gain_maps(state.unsqueeze(0), b.sigma(), actions.fov_depth()).squeeze(0);
}

void check_model_world(const PlannerLayerConfig& c, const PlanModel& m, const std::string& key, const std::string& path) {
  if (m.spec.rows != c.grid.rows || m.spec.cols != c.grid.cols)
    throw ConfigError(c.source + ": key '" + key + "': model '" + path + "' is for a " + std::to_string(m.spec.rows) +
                      "x" + std::to_string(m.spec.cols) + " grid, the config has " + std::to_string(c.grid.rows) +
                      "x" + std::to_string(c.grid.cols));
  if (m.spec.fov_depth != c.sensing.fov_depth)
    throw ConfigError(c.source + ": key '" + key + "': model '" + path + "' was trained with fov_depth " +
                      std::to_string(m.spec.fov_depth));
  if (std::abs(m.spec.sigma - c.sensing.sigma) > 1e-12)
    spdlog::warn("{}: checkpoint '{}' was trained at sigma {}, the config has sigma {}", key, path, m.spec.sigma,
                 c.sensing.sigma);
}

std::shared_ptr<const PlanModel> SharedModels::get(const PlannerLayerConfig& c, const std::string& key, const std::string& path,
                                                   const std::string& family) {
  const std::string id = path + "|" + family + "|" + c.grid_key() + "|" + c.device;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = loaded_.find(id);
  if (it == loaded_.end()) {
    auto m = std::make_shared<PlanModel>(load_model(path, family));
    check_model_world(c, *m, key, path);
    const torch::Device device = resolve_device(c.device);
    if (!device.is_cpu()) m->module->to(device);
    it = loaded_.emplace(id, std::move(m)).first;
  }
  return it->second;
}

}  // namespace cdas
