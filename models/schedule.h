// Gaussian diffusion noise schedules (computed in double precision): cosine (s = 0.008, betas
// clipped to 0.999, as in Diffuser) or linear, with forward noising, the q-posterior and
// respacing to fewer sampling steps that keeps alpha-bar at the kept steps.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

namespace cdas {

enum class ScheduleKind { kCosine, kLinear };
ScheduleKind parse_schedule(const std::string& name);

class NoiseSchedule {
 public:
  NoiseSchedule(int steps, ScheduleKind kind);
  // `k` sampling steps evenly spread over the training steps (always keeping the first and last).
  NoiseSchedule respaced(int k) const;

  int size() const { return static_cast<int>(betas.size()); }
  // x_t = sqrt(abar_t) x0 + sqrt(1 - abar_t) noise; `t` holds indices into this schedule.
  torch::Tensor q_sample(const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise) const;
  // Mean of q(x_{t-1} | x_t, x0) for a scalar step index t.
  torch::Tensor posterior_mean(const torch::Tensor& x0, const torch::Tensor& xt, int t) const {
    return coef1[static_cast<size_t>(t)] * x0 + coef2[static_cast<size_t>(t)] * xt;
  }

  std::vector<double> betas, alphas_cumprod, alphas_cumprod_prev, posterior_variance, posterior_log_variance, coef1,
      coef2;
  std::vector<int> timesteps;  // the training step each index stands for (the model's t input)
  ScheduleKind kind;
  int training_steps;

 private:
  NoiseSchedule() = default;
  void derive();
  torch::Tensor sqrt_alphas_cumprod_, sqrt_one_minus_alphas_cumprod_;
};

}  // namespace cdas
