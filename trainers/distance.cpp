// d_phi: the travel distance (in cells) between consecutive actions of a plan, from the plan alone.
#include "trainers/family.h"
#include "trainers/train_config.h"

namespace cdas {
namespace {

class DistanceFamily final : public ModelFamily {
 public:
  void fit_targets(PlanModel& model, const WindowIndex& train) const override {
    const auto [mean, std] = target_stats(train, true);
    set_target_normalisation(model, mean, std);
  }
  torch::Tensor loss(PlanModel& model, const PlanWindow& b, at::Generator&) const override {
    auto pred = model.forward(b.state, b.plan, torch::zeros({b.plan.size(0)}, b.plan.options()));
    return torch::mse_loss(pred / model.target_std, b.distance / model.target_std);
  }
};

}  // namespace

std::unique_ptr<ModelFamily> make_distance_family(const TrainLayerConfig&) { return std::make_unique<DistanceFamily>(); }

}  // namespace cdas
