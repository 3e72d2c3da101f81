// Policies that need LibTorch (built into cdas_learn): das / cdas, the guided diffusion planner.
#pragma once

#include "policies/policy.h"

namespace cdas {
void register_learned_policies(PolicyRegistry& registry);
}  // namespace cdas
