// Uniformly random action: the floor every policy should beat.
#include "policies/builtin.h"

namespace cdas {
namespace {

class RandomPolicy final : public Policy {
 public:
  int decide(const AgentView& view, Rng& rng) override {
    return static_cast<int>(rng.below(static_cast<std::uint64_t>(view.actions.size())));
  }
};

}  // namespace

void register_random_policy(PolicyRegistry& registry) {
  registry.add("random", "uniformly random valid action",
               [](const PolicyContext&) { return std::make_unique<RandomPolicy>(); });
}

}  // namespace cdas
