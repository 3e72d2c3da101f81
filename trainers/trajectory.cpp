// rho_theta: predicts the clean plan from a noised one, ||tau - rho(s, tau_t, t)||^2, t uniform.
#include "trainers/family.h"

namespace cdas {

std::pair<torch::Tensor, torch::Tensor> noised(const NoiseSchedule& schedule, const torch::Tensor& x0, at::Generator& gen) {
  auto t = torch::randint(0, schedule.size(), {x0.size(0)}, gen, torch::TensorOptions().dtype(torch::kInt64));
  auto noise = torch::randn(x0.sizes(), gen, torch::TensorOptions().dtype(torch::kFloat32));
  t = t.to(x0.device());
  return {schedule.q_sample(x0, t, noise.to(x0.device())), t};
}

namespace {

class TrajectoryFamily final : public ModelFamily {
 public:
  explicit TrajectoryFamily(const Config& c)
      : schedule_(c.diffusion.steps, parse_schedule(c.diffusion.schedule)) {}
  torch::Tensor loss(PlanModel& model, const PlanWindow& b, at::Generator& gen) const override {
    auto [xt, t] = noised(schedule_, b.plan, gen);
    auto x0 = model.forward(b.state, xt, t.to(torch::kFloat32));
    return torch::mse_loss(x0, b.plan);
  }

 private:
  NoiseSchedule schedule_;
};

}  // namespace

std::unique_ptr<ModelFamily> make_trajectory_family(const Config& c) { return std::make_unique<TrajectoryFamily>(c); }

std::unique_ptr<ModelFamily> make_family(const Config& c) {
  if (c.train.model == "trajectory") return make_trajectory_family(c);
  if (c.train.model == "return") return make_return_family(c);
  return make_distance_family(c);
}

}  // namespace cdas
