// nu_psi: the discounted return R_t of a plan, ||R - nu(s, tau, 0)||^2 on clean plans by default
// (train.noise_return: true trains on noised plans at their step, as in Diffuser's value model),
// or with train.return_loss: listwise the divergence between the rankings of each window's variants.
#include <cmath>

#include "trainers/family.h"
#include "trainers/train_config.h"

namespace cdas {

std::pair<double, double> target_stats(const WindowIndex& w, bool distance) {
  const size_t n = w.size();
  const size_t stride = std::max<size_t>(1, n / 20000);
  double sum = 0, sq = 0;
  size_t count = 0;
  for (size_t i = 0; i < n; i += stride) {
    const PlanWindow x = w.window(i, false);
    const double v = (distance ? x.distance : x.ret).item<float>();
    sum += v;
    sq += v * v;
    ++count;
  }
  const double mean = count ? sum / count : 0.0;
  const double var = count ? sq / count - mean * mean : 1.0;
  return {mean, std::sqrt(std::max(var, 1e-6))};
}

void set_target_normalisation(PlanModel& model, double mean, double std) {
  torch::NoGradGuard g;
  model.target_mean.fill_(mean);
  model.target_std.fill_(std);
}

torch::Tensor listwise_return_loss(const torch::Tensor& pred, const torch::Tensor& target, int64_t group,
                                   const torch::Tensor& temperature) {
  TORCH_CHECK(group > 0 && pred.numel() == target.numel() && pred.numel() % group == 0,
              "listwise_return_loss: ", pred.numel(), " predictions and ", target.numel(),
              " targets are not whole groups of ", group);
  const torch::Tensor p = torch::softmax(target.reshape({-1, group}) / temperature, 1);
  const torch::Tensor log_q = torch::log_softmax(pred.reshape({-1, group}) / temperature, 1);
  return (torch::xlogy(p, p) - p * log_q).sum(1).mean();
}

namespace {

class ReturnFamily final : public ModelFamily {
 public:
  explicit ReturnFamily(const TrainLayerConfig& c)
      : schedule_(c.diffusion.steps, parse_schedule(c.diffusion.schedule)),
        noise_(c.train.noise_return),
        group_(listwise_group(c.train)),
        temperature_(c.train.rank_temperature) {}
  void fit_targets(PlanModel& model, const WindowIndex& train) const override {
    const auto [mean, std] = target_stats(train, false);
    set_target_normalisation(model, mean, std);
  }
  torch::Tensor loss(PlanModel& model, const PlanWindow& b, at::Generator& gen) const override {
    torch::Tensor x = b.plan, t = torch::zeros({b.plan.size(0)}, b.plan.options());
    if (noise_) {
      const Noised n = noised(schedule_, b.plan, gen, b.slice);
      x = n.xt;
      t = n.t.to(torch::kFloat32);
    }
    auto pred = model.forward(model_state(model.spec, b.state, b.position), x, t);
    if (group_ > 0) return listwise_return_loss(pred, b.ret, group_, model.target_std * temperature_);
    return torch::mse_loss(pred / model.target_std, b.ret / model.target_std);
  }

 private:
  NoiseSchedule schedule_;
  bool noise_;
  int64_t group_;  // the variants per window of the listwise loss; 0: mse
  double temperature_;
};

}  // namespace

std::unique_ptr<ModelFamily> make_return_family(const TrainLayerConfig& c) { return std::make_unique<ReturnFamily>(c); }

}  // namespace cdas
