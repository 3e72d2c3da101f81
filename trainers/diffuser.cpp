// Diffuser (Janner et al. 2022) on joint state-action plans (models/joint_frames.h):
//   diffuser:       x0-prediction loss ||tau - f(s, tau_t, t)||^2 over the whole joint plan, the
//                   current belief inpainted into frame 0 of the noised input and of the output
//                   (as in Diffuser's p_losses), t uniform;
//   diffuser_value: its value model, ||R - V(s, tau_t, t)||^2 on noised joint plans (Diffuser's
//                   ValueDiffusion), normalised by the return's variance.
#include "models/joint_frames.h"
#include "trainers/family.h"
#include "trainers/train_config.h"

namespace cdas {

namespace {

class DiffuserFamily final : public ModelFamily {
 public:
  DiffuserFamily(const TrainLayerConfig& c, bool value)
      : schedule_(c.diffusion.steps, parse_schedule(c.diffusion.schedule)), value_(value) {}
  bool with_states() const override { return true; }
  void fit_targets(PlanModel& model, const WindowIndex& train) const override {
    if (!value_) return;
    const auto [mean, std] = target_stats(train, false);
    set_target_normalisation(model, mean, std);
  }
  torch::Tensor loss(PlanModel& model, const PlanWindow& b, at::Generator& gen) const override {
    const double sigma = model.spec.sigma;
    const torch::Tensor x0 = joint_frames(b.states, b.plan, sigma);
    const Noised n = noised(schedule_, x0, gen, b.slice);
    const torch::Tensor s0 = normalised_state(b.state, sigma);  // frame 0's state channels
    const torch::Tensor xt = inpaint_normalised(n.xt.clone(), s0);
    const torch::Tensor t = n.t.to(torch::kFloat32);
    if (value_) {
      auto pred = model.forward(b.state, xt, t);
      return torch::mse_loss(pred / model.target_std, b.ret / model.target_std);
    }
    auto out = model.forward(b.state, xt, t);
    out = inpaint_normalised(out.clone(), s0);
    return torch::mse_loss(out, x0);
  }

 private:
  NoiseSchedule schedule_;
  bool value_;
};

}  // namespace

std::unique_ptr<ModelFamily> make_diffuser_family(const TrainLayerConfig& c, bool value) {
  return std::make_unique<DiffuserFamily>(c, value);
}

}  // namespace cdas
