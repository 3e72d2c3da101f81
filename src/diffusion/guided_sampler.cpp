#include "diffusion/guided_sampler.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace cdas {

GuidanceMode parse_guidance(const std::string& name) {
  if (name == "posterior") return GuidanceMode::kPosterior;
  if (name == "diffuser") return GuidanceMode::kDiffuser;
  if (name == "none") return GuidanceMode::kNone;
  throw std::invalid_argument("planner.guidance: expected posterior, diffuser or none, got '" + name + "'");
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

torch::Tensor GuidedSampler::guidance_gradient(const torch::Tensor& states, const torch::Tensor& x) const {
  torch::AutoGradMode enable(true);
  auto xi = x.detach().requires_grad_(true);
  auto zero = torch::zeros({x.size(0)}, x.options());
  auto objective = value_->forward(states, xi, zero).sum();
  if (distance_ && opt_.lambda > 0) objective = objective - opt_.lambda * distance_->forward(states, xi, zero).sum();
  return torch::autograd::grad({objective}, {xi})[0];
}

torch::Tensor GuidedSampler::sample(const torch::Tensor& state, at::Generator& gen, SamplerTiming* timing) const {
  using clock = std::chrono::steady_clock;
  torch::NoGradGuard no_grad;
  const auto& s = trajectory_.spec;
  const int64_t N = opt_.samples;
  const auto device = state.device();
  const auto t_begin = clock::now();
  auto states = state.unsqueeze(0).expand({N, 2, s.rows, s.cols}).contiguous();
  auto x = torch::randn({N, s.horizon, s.rows, s.cols}, gen, torch::TensorOptions().dtype(torch::kFloat32)).to(device);
  const bool guided = opt_.guidance != GuidanceMode::kNone && opt_.alpha > 0 && value_;
  double traj_s = 0, guide_s = 0;
  for (int i = schedule_.size() - 1; i >= 0; --i) {
    const double var = schedule_.posterior_variance[static_cast<size_t>(i)];
    const int t_model = schedule_.timesteps[static_cast<size_t>(i)];
    if (guided && opt_.guidance == GuidanceMode::kDiffuser && t_model >= opt_.t_stopgrad) {
      const auto g0 = clock::now();
      for (int k = 0; k < opt_.n_guide_steps; ++k) x = x + opt_.alpha * var * guidance_gradient(states, x);
      guide_s += std::chrono::duration<double>(clock::now() - g0).count();
    }
    const auto t0 = clock::now();
    auto tt = torch::full({N}, static_cast<float>(t_model), x.options());
    auto x0 = trajectory_.forward(states, x, tt);
    if (opt_.clip) x0 = x0.clamp(-1.0, 1.0);
    auto mean = schedule_.posterior_mean(x0, x, i);
    traj_s += std::chrono::duration<double>(clock::now() - t0).count();
    if (guided && opt_.guidance == GuidanceMode::kPosterior) {
      const auto g0 = clock::now();
      mean = mean + opt_.alpha * var * guidance_gradient(states, x);
      guide_s += std::chrono::duration<double>(clock::now() - g0).count();
    }
    if (i > 0) {
      auto z = torch::randn(x.sizes(), gen, torch::TensorOptions().dtype(torch::kFloat32)).to(device);
      x = mean + std::sqrt(var) * z;
    } else {
      x = mean;
    }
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
