#include "models/schedule.h"

#include <cmath>
#include <stdexcept>

namespace cdas {

ScheduleKind parse_schedule(const std::string& name) {
  if (name == "cosine") return ScheduleKind::kCosine;
  if (name == "linear") return ScheduleKind::kLinear;
  throw std::invalid_argument("diffusion.schedule: expected cosine or linear, got '" + name + "'");
}

NoiseSchedule::NoiseSchedule(int steps, ScheduleKind k) : kind(k), training_steps(steps) {
  if (steps < 1) throw std::invalid_argument("NoiseSchedule: steps must be at least 1");
  if (k == ScheduleKind::kCosine) {
    constexpr double s = 0.008;
    auto f = [&](double i) {
      const double c = std::cos(((i / steps) + s) / (1 + s) * M_PI / 2);
      return c * c;
    };
    for (int i = 0; i < steps; ++i) betas.push_back(std::min(0.999, std::max(0.0, 1.0 - f(i + 1) / f(i))));
  } else {
    const double b0 = 1e-4 * 1000.0 / std::max(steps, 1), b1 = 2e-2 * 1000.0 / std::max(steps, 1);
    for (int i = 0; i < steps; ++i)
      betas.push_back(std::min(0.999, steps == 1 ? b0 : b0 + (b1 - b0) * i / (steps - 1)));
  }
  for (int i = 0; i < steps; ++i) timesteps.push_back(i);
  derive();
}

void NoiseSchedule::derive() {
  const size_t T = betas.size();
  alphas_cumprod.resize(T);
  double prod = 1.0;
  for (size_t i = 0; i < T; ++i) alphas_cumprod[i] = prod *= (1.0 - betas[i]);
  alphas_cumprod_prev.assign(T, 1.0);
  for (size_t i = 1; i < T; ++i) alphas_cumprod_prev[i] = alphas_cumprod[i - 1];
  posterior_variance.resize(T);
  posterior_log_variance.resize(T);
  coef1.resize(T);
  coef2.resize(T);
  for (size_t i = 0; i < T; ++i) {
    const double ab = alphas_cumprod[i], abp = alphas_cumprod_prev[i];
    posterior_variance[i] = betas[i] * (1.0 - abp) / (1.0 - ab);
    posterior_log_variance[i] = std::log(std::max(posterior_variance[i], 1e-20));
    coef1[i] = betas[i] * std::sqrt(abp) / (1.0 - ab);
    coef2[i] = (1.0 - abp) * std::sqrt(1.0 - betas[i]) / (1.0 - ab);
  }
  // Forward-noising factors, built once (q_sample runs every training step).
  std::vector<float> a(T), b(T);
  for (size_t i = 0; i < T; ++i) {
    a[i] = static_cast<float>(std::sqrt(alphas_cumprod[i]));
    b[i] = static_cast<float>(std::sqrt(1.0 - alphas_cumprod[i]));
  }
  sqrt_alphas_cumprod_ = torch::tensor(a);
  sqrt_one_minus_alphas_cumprod_ = torch::tensor(b);
}

NoiseSchedule NoiseSchedule::respaced(int k) const {
  const int T = size();
  if (k < 1 || k > T)
    throw std::invalid_argument("sampling steps " + std::to_string(k) + " must be in [1, " + std::to_string(T) + "]");
  NoiseSchedule out;
  out.kind = kind;
  out.training_steps = training_steps;
  std::vector<int> keep;
  for (int i = 0; i < k; ++i) {
    const int step = k == 1 ? T - 1 : static_cast<int>(std::lround(static_cast<double>(i) * (T - 1) / (k - 1)));
    if (keep.empty() || step != keep.back()) keep.push_back(step);
  }
  double prev = 1.0;
  for (int step : keep) {
    const double ab = alphas_cumprod[static_cast<size_t>(step)];
    out.betas.push_back(1.0 - ab / prev);
    out.timesteps.push_back(timesteps[static_cast<size_t>(step)]);
    prev = ab;
  }
  out.derive();
  return out;
}

torch::Tensor NoiseSchedule::q_sample(const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise) const {
  auto ta = sqrt_alphas_cumprod_.to(x0.device()).index_select(0, t.to(x0.device()));
  auto tb = sqrt_one_minus_alphas_cumprod_.to(x0.device()).index_select(0, t.to(x0.device()));
  std::vector<int64_t> shape(static_cast<size_t>(x0.dim()), 1);
  shape[0] = x0.size(0);
  return ta.view(shape) * x0 + tb.view(shape) * noise;
}

}  // namespace cdas
