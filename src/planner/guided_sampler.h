// Algorithm 1 of CD-AS: N plans denoised in one batch from N(0, I). At each (respaced) step the
// trajectory model predicts x0, the q-posterior gives the mean, guidance adds
// alpha * Sigma_t * grad(nu - lambda d) (one autograd call over the whole batch; nothing else
// records a graph), and noise with Sigma_t is added except at the last step. The `diffuser`
// mode instead takes n_guide_steps gradient steps on x_t before the mean (Janner et al.'s code).
// A trajectory model trained to predict the noise (diffusion.prediction: epsilon, Diffusion
// Policy) has its x0 recovered from x_t and the predicted noise; without guidance this is plain
// DDPM ancestral sampling. The `ddim` sampler (Song et al.) steps with
// sqrt(abar') x0 + sqrt(1 - abar' - s^2) eps + s z, s^2 = eta^2 Sigma_t: eta = 1 is the ancestral
// step, eta = 0 draws no noise after x_T. Guidance moves that mean by the same alpha * Sigma_t * grad,
// so alpha means the same with either sampler.
#pragma once

#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <functional>
#include <optional>

#include "models/factory.h"
#include "models/schedule.h"

namespace cdas {

enum class GuidanceMode { kPosterior, kDiffuser, kNone };
GuidanceMode parse_guidance(const std::string& name);
enum class SamplerKind { kAncestral, kDdim };  // named by kSamplerNames (planner_config.h), in this order
SamplerKind parse_sampler(const std::string& name);

struct SamplerOptions {
  int samples = 1000;
  int steps = 32;
  double alpha = 10.0;
  double lambda = 0.0;
  GuidanceMode guidance = GuidanceMode::kPosterior;
  SamplerKind sampler = SamplerKind::kAncestral;
  double eta = 0.0;  // ddim: the share of the ancestral noise kept (0 = deterministic after x_T)
  int n_guide_steps = 2;
  int t_stopgrad = 2;
  bool clip = true;
  int workers = 1;  // threads that each take a contiguous slice of the N plans (one LibTorch thread each)
  // Plans per model call within a worker's slice (0 = the whole slice). The activations, and so
  // the peak memory of a decision, grow with this rather than with N; the planner sets it from
  // limits.max_memory_mb when all N plans at once would not fit.
  int max_batch = 0;
  // The return model sees the plan's diffusion step (Diffuser's value model, trained on noised
  // plans) instead of step 0 (nu, trained on clean plans).
  bool value_at_step = false;
};

// Conditioning applied to the whole batch x after the initial draw and after every change of x
// (Diffuser's inpainting of the current state); returns the conditioned x.
using SampleCondition = std::function<torch::Tensor(torch::Tensor)>;

struct SamplerTiming {
  double trajectory_s = 0, guidance_s = 0, other_s = 0;
  int steps = 0;
};

// The guidance objective: nu(s, x, 0) - lambda * d(x, 0), summed over the batch.
class GuidedSampler {
 public:
  GuidedSampler(PlanModel trajectory, std::optional<PlanModel> value, std::optional<PlanModel> distance,
                SamplerOptions options);
  const SamplerOptions& options() const { return opt_; }
  const NoiseSchedule& schedule() const { return schedule_; }
  int horizon() const { return trajectory_.spec.horizon; }
  // state [2, R, C] ([3, R, C] with the agent's cell; each model reads its own channels) -> plans [N, H * F, R, C] (F = the trajectory model's frame channels)
  torch::Tensor sample(const torch::Tensor& state, at::Generator& gen, SamplerTiming* timing = nullptr,
                       const SampleCondition& condition = nullptr) const;
  // grad of the guidance objective at x (one autograd call), the return model at step `t`;
  // exposed for tests.
  torch::Tensor guidance_gradient(const torch::Tensor& states, const torch::Tensor& x, float t = 0) const;

 private:
  // Runs fn(begin, end) on `workers` contiguous slices of [0, n), each in chunks of at most
  // max_batch plans: the plans are independent, so slicing changes no result (up to rounding).
  void for_slices(int64_t n, const std::function<void(int64_t, int64_t)>& fn) const;
  PlanModel trajectory_;
  std::optional<PlanModel> value_, distance_;
  SamplerOptions opt_;
  NoiseSchedule schedule_;
};

}  // namespace cdas
