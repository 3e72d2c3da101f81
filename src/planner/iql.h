// `iql`: the actor of an IQL checkpoint (trainers/iql.cpp) on the agent's belief; the argmax
// over the action table (iql.sample: false) or a draw from the softmax (true).
#pragma once

#include <memory>

#include "models/factory.h"
#include "sim/policy.h"

namespace cdas {

class IqlPolicy final : public Policy {
 public:
  IqlPolicy(std::shared_ptr<const PlanModel> model, bool sample) : model_(std::move(model)), sample_(sample) {}
  int decide(const AgentView& view, Rng& rng) override;

 private:
  std::shared_ptr<const PlanModel> model_;
  bool sample_;
};

}  // namespace cdas
