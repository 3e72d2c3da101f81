// The search policies: they need only the simulator. One file each, each with its registration hook.
#pragma once

#include "sim/policy.h"

namespace cdas {

// random, eig, eig_bernoulli, ts, cast, eig_rollout, eig_lookahead.
void register_search_policies(PolicyRegistry& registry);

void register_random_policy(PolicyRegistry& registry);
void register_eig_policy(PolicyRegistry& registry);
void register_ts_policy(PolicyRegistry& registry);
void register_cast_policy(PolicyRegistry& registry);
void register_rollout_policy(PolicyRegistry& registry);
void register_lookahead_policy(PolicyRegistry& registry);
}  // namespace cdas
