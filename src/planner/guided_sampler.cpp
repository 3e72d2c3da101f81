#include "planner/guided_sampler.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <chrono>
#include <future>
#include <cmath>
#include <stdexcept>

#include "planner/planner_config.h"

namespace cdas {

GuidanceMode parse_guidance(const std::string& name) {
  if (name == "posterior") return GuidanceMode::kPosterior;
  if (name == "diffuser") return GuidanceMode::kDiffuser;
  if (name == "none") return GuidanceMode::kNone;
  throw std::invalid_argument("planner.guidance: expected posterior, diffuser or none, got '" + name + "'");
}

SamplerKind parse_sampler(const std::string& name) {
  return static_cast<SamplerKind>(index_of_name(kSamplerNames, name, "planner.sampler"));
}

GuidedSampler::GuidedSampler(PlanModel trajectory, std::optional<PlanModel> value, std::optional<PlanModel> distance,
                             SamplerOptions options)
    : trajectory_(std::move(trajectory)),
      value_(std::move(value)),
      distance_(std::move(distance)),
      opt_(options),
      schedule_(NoiseSchedule(trajectory_.spec.diffusion_steps, parse_schedule(trajectory_.spec.schedule)).respaced(
          std::min(options.steps, trajectory_.spec.diffusion_steps))) {
  if (opt_.guidance != GuidanceMode::kNone && opt_.alpha > 0 && !value_)
    throw std::invalid_argument("guided sampling needs a return model (planner.return)");
}

torch::Tensor GuidedSampler::guidance_gradient(const torch::Tensor& states, const torch::Tensor& x, float t) const {
  torch::AutoGradMode enable(true);
  auto xi = x.detach().requires_grad_(true);
  auto zero = torch::zeros({x.size(0)}, x.options());
  auto step = t == 0 ? zero : torch::full({x.size(0)}, t, x.options());
  auto objective = value_->forward(states, xi, step).sum();
  if (distance_ && opt_.lambda > 0) objective = objective - opt_.lambda * distance_->forward(states, xi, zero).sum();
  return torch::autograd::grad({objective}, {xi})[0];
}

void GuidedSampler::for_slices(int64_t n, const std::function<void(int64_t, int64_t)>& fn_all) const {
  const auto fn = [&](int64_t b, int64_t e) {  // one worker's slice, in chunks of max_batch
    const int64_t chunk = opt_.max_batch > 0 ? opt_.max_batch : e - b;
    for (int64_t c = b; c < e; c += chunk) fn_all(c, std::min(e, c + chunk));
  };
  const int64_t W = std::clamp<int64_t>(opt_.workers, 1, n);
  if (W == 1) {
    fn(0, n);
    return;
  }
  const int64_t per = (n + W - 1) / W;
  std::vector<std::future<void>> rest;
  for (int64_t b = per; b < n; b += per)
    rest.push_back(std::async(std::launch::async, [&fn, b, e = std::min(n, b + per)] {
      at::init_num_threads();  // this thread's OpenMP team size = LibTorch's setting (one)
      torch::NoGradGuard no_grad;
      fn(b, e);
    }));
  fn(0, std::min(n, per));
  for (auto& f : rest) f.get();
}

torch::Tensor GuidedSampler::sample(const torch::Tensor& state, at::Generator& gen, SamplerTiming* timing,
                                    const SampleCondition& condition) const {
  using clock = std::chrono::steady_clock;
  torch::NoGradGuard no_grad;
  const auto& s = trajectory_.spec;
  const int64_t N = opt_.samples;
  const auto device = state.device();
  const auto t_begin = clock::now();
  // The belief and the step stay broadcast along the batch (stride 0), so that the trajectory
  // model computes their condition once per call instead of once per plan.
  const auto states = state.unsqueeze(0).expand({N, state.size(0), s.rows, s.cols});
  auto x = torch::randn({N, s.horizon * s.frame_channels, s.rows, s.cols}, gen,
                        torch::TensorOptions().dtype(torch::kFloat32))
               .to(device);
  if (condition) x = condition(x);
  const bool guided = opt_.guidance != GuidanceMode::kNone && opt_.alpha > 0 && value_;
  const bool epsilon = s.prediction == "epsilon";
  const bool ddim = opt_.sampler == SamplerKind::kDdim;
  double traj_s = 0, guide_s = 0;
  for (int i = schedule_.size() - 1; i >= 0; --i) {
    const double var = schedule_.posterior_variance[static_cast<size_t>(i)];
    const double abar = schedule_.alphas_cumprod[static_cast<size_t>(i)];
    const double abar_prev = schedule_.alphas_cumprod_prev[static_cast<size_t>(i)];
    const double noise_var = ddim ? opt_.eta * opt_.eta * var : var;
    const int t_model = schedule_.timesteps[static_cast<size_t>(i)];
    if (guided && opt_.guidance == GuidanceMode::kDiffuser && t_model >= opt_.t_stopgrad) {
      const auto g0 = clock::now();
      auto next = torch::empty_like(x);
      for_slices(N, [&](int64_t b, int64_t e) {
        auto xs = x.narrow(0, b, e - b), ss = states.narrow(0, b, e - b);
        const float tv = opt_.value_at_step ? static_cast<float>(t_model) : 0.0f;
        for (int k = 0; k < opt_.n_guide_steps; ++k) {
          xs = xs + opt_.alpha * var * guidance_gradient(ss, xs, tv);
          if (condition) xs = condition(xs);
        }
        next.narrow(0, b, e - b).copy_(xs);
      });
      x = next;
      guide_s += std::chrono::duration<double>(clock::now() - g0).count();
    }
    const auto t0 = clock::now();
    auto mean = torch::empty_like(x);
    const auto tt = torch::full({1}, static_cast<float>(t_model), x.options()).expand({N});
    for_slices(N, [&](int64_t b, int64_t e) {
      c10::InferenceMode inference;  // no autograd bookkeeping at all: x0 never needs a gradient
      auto xs = x.narrow(0, b, e - b);
      auto x0 = trajectory_.forward(states.narrow(0, b, e - b), xs, tt.narrow(0, b, e - b));
      if (epsilon)  // the network predicts the noise: x0 = (x_t - sqrt(1 - abar) eps) / sqrt(abar)
        x0 = (xs - std::sqrt(1.0 - abar) * x0) / std::sqrt(abar);
      if (opt_.clip) x0 = x0.clamp(-1.0, 1.0);
      if (ddim) {  // the noise that the (clipped) x0 implies, carried to the next step's level
        const auto eps = (xs - std::sqrt(abar) * x0) / std::sqrt(1.0 - abar);
        mean.narrow(0, b, e - b).copy_(std::sqrt(abar_prev) * x0 +
                                       std::sqrt(std::max(0.0, 1.0 - abar_prev - noise_var)) * eps);
      } else {
        mean.narrow(0, b, e - b).copy_(schedule_.posterior_mean(x0, xs, i));
      }
    });
    traj_s += std::chrono::duration<double>(clock::now() - t0).count();
    // The last step's posterior variance is 0: its gradient would be added times 0.
    if (guided && opt_.guidance == GuidanceMode::kPosterior && var > 0) {
      const auto g0 = clock::now();
      for_slices(N, [&](int64_t b, int64_t e) {
        auto ms = mean.narrow(0, b, e - b);
        const float tv = opt_.value_at_step ? static_cast<float>(t_model) : 0.0f;
        ms.add_(guidance_gradient(states.narrow(0, b, e - b), x.narrow(0, b, e - b), tv), opt_.alpha * var);
      });
      guide_s += std::chrono::duration<double>(clock::now() - g0).count();
    }
    if (i > 0 && noise_var > 0) {
      auto z = torch::randn(x.sizes(), gen, torch::TensorOptions().dtype(torch::kFloat32)).to(device);
      x = mean + std::sqrt(noise_var) * z;
    } else {
      x = mean;
    }
    if (condition) x = condition(x);
  }
  if (timing) {
    timing->trajectory_s += traj_s;
    timing->guidance_s += guide_s;
    timing->other_s += std::chrono::duration<double>(clock::now() - t_begin).count() - traj_s - guide_s;
    timing->steps += schedule_.size();
  }
  return x;
}

}  // namespace cdas
