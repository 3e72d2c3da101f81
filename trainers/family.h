// What differs between the model families in training: the loss on a batch of windows and the
// output normalisation. One file per family: trajectory.cpp, return.cpp, distance.cpp.
#pragma once

#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <memory>

#include "core/config.h"
#include "datasets/windows.h"
#include "models/factory.h"
#include "models/schedule.h"

namespace cdas {

class ModelFamily {
 public:
  virtual ~ModelFamily() = default;
  // Sets the output normalisation (scalar models) from the training windows.
  virtual void fit_targets(PlanModel& /*model*/, const WindowIndex& /*train*/) const {}
  // The training loss on a batch (already on the model's device); `gen` drives all randomness.
  virtual torch::Tensor loss(PlanModel& model, const PlanWindow& batch, at::Generator& gen) const = 0;
};

std::unique_ptr<ModelFamily> make_trajectory_family(const Config& config);
std::unique_ptr<ModelFamily> make_return_family(const Config& config);
std::unique_ptr<ModelFamily> make_distance_family(const Config& config);
std::unique_ptr<ModelFamily> make_family(const Config& config);

// Mean and standard deviation of a scalar target over (up to 20000 evenly spaced) windows.
std::pair<double, double> target_stats(const WindowIndex& windows, bool distance);
void set_target_normalisation(PlanModel& model, double mean, double std);

// Noised plans for a batch: t uniform over the schedule, x_t = q_sample(x0, t, noise).
std::pair<torch::Tensor, torch::Tensor> noised(const NoiseSchedule& schedule, const torch::Tensor& x0, at::Generator& gen);

}  // namespace cdas
