#include "planner/catalog.h"

#include <stdexcept>

namespace cdas {

const std::vector<LearnedPolicyName>& learned_policy_names() {
  static const std::vector<LearnedPolicyName> names = {
      {"das", "diffusion active search: guided plans scored by nu (planner.*, lambda = 0)"},
      {"cdas", "cost-aware diffusion active search: guided plans, score nu - lambda * travel (planner.*)"},
      {"iql", "IQL's advantage-weighted softmax actor on the belief (iql.checkpoint, iql.sample)"},
      {"diffusion_policy",
       "Diffusion Policy: an unguided plan denoiser cloned from the data, first n_action_steps executed "
       "(diffusion_policy.*)"},
      {"diffuser", "Diffuser: joint state-action plans, belief inpainted, value-guided steps on x_t (diffuser.*)"},
  };
  return names;
}

const std::string& learned_policy_summary(const std::string& name) {
  for (const auto& p : learned_policy_names())
    if (p.name == name) return p.summary;
  throw std::logic_error("'" + name + "' is not a learned policy");
}

void name_learned_policies(PolicyRegistry& registry) {
  for (const auto& p : learned_policy_names()) registry.add(p.name, p.summary, PolicyFactory{});
}

}  // namespace cdas
