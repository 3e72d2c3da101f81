// The planner layer's policies by name and summary, without LibTorch: what `cdas policies` lists,
// and how the part of cdas that does not load LibTorch knows which policies it must hand on to
// the part that does (apps/README.md).
#pragma once

#include <string>
#include <vector>

#include "sim/policy.h"

namespace cdas {

struct LearnedPolicyName {
  std::string name, summary;
};

// das, cdas, iql, diffusion_policy, diffuser.
const std::vector<LearnedPolicyName>& learned_policy_names();
// Throws std::logic_error for a name that is not a learned policy.
const std::string& learned_policy_summary(const std::string& name);
// Adds each learned policy to `registry` without a factory (PolicyRegistry::runnable is false).
void name_learned_policies(PolicyRegistry& registry);
// Adds them with their factories. Defined in cdas_planner, which needs LibTorch (planner/learned.cpp);
// declared here so that a program can register them without including LibTorch.
void register_learned_policies(PolicyRegistry& registry);

}  // namespace cdas
