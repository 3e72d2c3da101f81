// The worked example of docs/extending.md: a search policy that looks where the belief is least
// certain (the largest summed variance over the sensed cells), with seeded tie-breaking.
#pragma once

#include <memory>

#include "sim/policy.h"

namespace cdas {

class MaxVariancePolicy final : public Policy {
 public:
  int decide(const AgentView& view, Rng& rng) override {
    return argmax_cell_sum(view.actions, view.belief.var().data(), rng);
  }
};

inline void register_max_variance_policy(PolicyRegistry& registry) {
  registry.add("max_variance", "the action whose sensed cells have the largest summed belief variance",
               [](const PolicyContext&) { return std::make_unique<MaxVariancePolicy>(); });
}

}  // namespace cdas
