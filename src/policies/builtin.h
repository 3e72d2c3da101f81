// Registration hooks of the simulator-only policies, one per file.
#pragma once

#include "policies/policy.h"

namespace cdas {
void register_random_policy(PolicyRegistry& registry);
void register_eig_policy(PolicyRegistry& registry);
void register_ts_policy(PolicyRegistry& registry);
void register_cast_policy(PolicyRegistry& registry);
}  // namespace cdas
