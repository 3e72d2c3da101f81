#include "planner/iql.h"

#include <cmath>

#include "core/errors.h"
#include "planner/planner_config.h"
#include "planner/learned.h"
#include "models/compute.h"

namespace cdas {

int IqlPolicy::decide(const AgentView& view, Rng& rng) {
  c10::InferenceMode inference;
  auto state = belief_state(view.belief, view.actions.grid()).unsqueeze(0);
  const torch::Device device = model_->module->parameters().front().device();
  auto logits = model_->forward(state.to(device), torch::Tensor(), torch::Tensor()).squeeze(0).to(torch::kFloat64).cpu();
  if (logits.size(0) != view.actions.size())
    throw InputError("iql: the checkpoint scores " + std::to_string(logits.size(0)) + " actions, the grid has " +
                             std::to_string(view.actions.size()));
  const double* l = logits.contiguous().data_ptr<double>();
  const int A = view.actions.size();
  if (!sample_) {
    ArgmaxTies best(rng);
    for (int a = 0; a < A; ++a) best.offer(a, l[a]);
    return best.best();
  }
  double top = l[0];
  for (int a = 1; a < A; ++a) top = std::max(top, l[a]);
  double total = 0;
  for (int a = 0; a < A; ++a) total += std::exp(l[a] - top);
  double u = rng.uniform() * total;
  for (int a = 0; a < A; ++a) {
    u -= std::exp(l[a] - top);
    if (u <= 0) return a;
  }
  return A - 1;
}

void register_iql_policy(PolicyRegistry& registry) {
  auto store = std::make_shared<SharedModels>();
  registry.add("iql", learned_policy_summary("iql"),
               [store](const PolicyContext& ctx) -> std::unique_ptr<Policy> {
                 set_compute_threads(1);
                 auto model = store->get(ctx.config_as<PlannerLayerConfig>(), "iql.checkpoint", ctx.config_as<PlannerLayerConfig>().iql.checkpoint, "iql");
                 return std::make_unique<IqlPolicy>(model, ctx.config_as<PlannerLayerConfig>().iql.sample);
               });
}

}  // namespace cdas
