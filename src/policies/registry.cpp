#include "policies/builtin.h"

namespace cdas {

void register_search_policies(PolicyRegistry& registry) {
  register_random_policy(registry);
  register_eig_policy(registry);
  register_ts_policy(registry);
  register_cast_policy(registry);
  register_rollout_policy(registry);
  register_lookahead_policy(registry);
}

}  // namespace cdas
