// What differs between the model families in training: the loss on a batch of windows, the
// output normalisation and, where a family needs it (IQL's three sequential updates), the
// optimiser step itself. One file per family: trajectory.cpp, return.cpp, distance.cpp, iql.cpp, diffuser.cpp.
#pragma once

#include <functional>

#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <memory>

#include "trainers/train_config.h"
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
  // Also the validation loss.
  virtual torch::Tensor loss(PlanModel& model, const PlanWindow& batch, at::Generator& gen) const = 0;
  // Whether batches need the states along each window (PlanWindow::states).
  virtual bool with_states() const { return false; }
  // The optimiser's parameter groups: by default one group of every trainable parameter.
  virtual std::vector<torch::optim::OptimizerParamGroup> param_groups(PlanModel& model) const;
  // One optimisation step at learning rate `lr` (already set on every group); returns the loss
  // for the log. Default: zero_grad, loss, backward, sync (averages the gradients over the ranks
  // of a data-parallel run; empty: one process), clip the global norm to `grad_clip` (0 = off), step.
  using GradientSync = std::function<void(torch::optim::Optimizer&)>;
  virtual torch::Tensor train_step(PlanModel& model, const PlanWindow& batch, at::Generator& gen,
                                   torch::optim::Optimizer& optimizer, double grad_clip,
                                   const GradientSync& sync = {}) const;
};

// The AdamW that `cdas train` steps: the family's parameter groups at train.lr, weight_decay, beta1, beta2.
torch::optim::AdamW make_optimizer(const ModelFamily& family, PlanModel& model, const TrainConfig& train);

std::unique_ptr<ModelFamily> make_trajectory_family(const TrainLayerConfig& config);
std::unique_ptr<ModelFamily> make_return_family(const TrainLayerConfig& config);
std::unique_ptr<ModelFamily> make_distance_family(const TrainLayerConfig& config);
std::unique_ptr<ModelFamily> make_iql_family(const TrainLayerConfig& config);
std::unique_ptr<ModelFamily> make_diffuser_family(const TrainLayerConfig& config, bool value);
std::unique_ptr<ModelFamily> make_family(const TrainLayerConfig& config);

// IQL's pieces (trainers/iql.cpp): the expectile loss mean(|tau - 1[u < 0]| u^2) and the
// advantage weights min(exp(beta * advantage), cap).
torch::Tensor iql_expectile_loss(const torch::Tensor& u, double tau);
torch::Tensor iql_advantage_weights(const torch::Tensor& advantage, double beta, double cap);

// The listwise loss of nu over groups of `group` consecutive windows (one window's variants):
// the mean over groups of KL(softmax(target / T) || softmax(pred / T)); T broadcasts (a scalar tensor).
torch::Tensor listwise_return_loss(const torch::Tensor& pred, const torch::Tensor& target, int64_t group,
                                   const torch::Tensor& temperature);
// The variants per window that the listwise loss compares (1 + train.target_alternatives); 0 for mse.
inline int64_t listwise_group(const TrainConfig& t) { return t.return_loss == "listwise" ? 1 + t.target_alternatives : 0; }

// Mean and standard deviation of a scalar target over (up to 20000 evenly spaced) windows.
std::pair<double, double> target_stats(const WindowIndex& windows, bool distance);
void set_target_normalisation(PlanModel& model, double mean, double std);

// Noised plans for a batch: t uniform over the schedule, x_t = q_sample(x0, t, noise).
struct Noised {
  torch::Tensor xt, t, noise;
};
// With a slice of a global batch, t and the noise are drawn for the global batch and sliced.
Noised noised(const NoiseSchedule& schedule, const torch::Tensor& x0, at::Generator& gen, const BatchSlice& slice = {});

}  // namespace cdas
