// IQL (Kostrikov et al. 2021) on the EIG episodes, discrete actions. Transitions come from
// windows of length 2: (s_t, a_t, r_t, s_{t+1}) with r_t the per-step reward label; the last
// step of an episode has no successor in the file and is left out (episodes end by a step
// budget, not by termination, so no transition is terminal). One training step runs the
// official update order (learner.py), each loss on its own parameter group:
//   V:      expectile loss  L_tau(min(Q1', Q2')(s, a) - V(s)),  tau = iql.expectile
//   actor:  -mean(min(exp(beta (min Q'(s, a) - V(s))), max_weight) * log pi(a | s))  (new V)
//   critic: sum_i mean((Q_i(s, a) - (r + gamma V(s')))^2)  (new V)
//   targets: Q' <- polyak Q + (1 - polyak) Q'.
// The logged loss is the sum of the three. The actor follows the learning-rate schedule; V and
// the critics keep train.lr (constant, as in the original).
#include <spdlog/spdlog.h>

#include "models/iql.h"
#include "trainers/family.h"
#include "trainers/train_config.h"

namespace cdas {

torch::Tensor iql_expectile_loss(const torch::Tensor& u, double tau) {
  auto w = torch::where(u > 0, torch::full_like(u, tau), torch::full_like(u, 1.0 - tau));
  return (w * u * u).mean();
}

torch::Tensor iql_advantage_weights(const torch::Tensor& advantage, double beta, double cap) {
  return torch::exp(beta * advantage).clamp_max(cap);
}

namespace {

IqlNetworksImpl& nets(PlanModel& m) {
  auto* n = dynamic_cast<IqlNetworksImpl*>(m.module.get());
  if (n == nullptr) throw std::invalid_argument("train.model iql: the model is not an IQL network");
  return *n;
}

// Drops the gradients of every parameter so that the next step() moves only the group whose
// loss is backpropagated next (Adam skips parameters without a gradient).
void drop_grads(torch::optim::Optimizer& optimizer) {
  for (auto& group : optimizer.param_groups())
    for (auto& p : group.params()) p.mutable_grad() = torch::Tensor();
}

class IqlFamily final : public ModelFamily {
 public:
  explicit IqlFamily(const TrainLayerConfig& c) : c_(c.iql), gamma_(c.windows.gamma), base_lr_(c.train.lr) {}

  bool with_states() const override { return true; }

  std::vector<torch::optim::OptimizerParamGroup> param_groups(PlanModel& model) const override {
    auto& n = nets(model);
    auto critics = n.q1->parameters();
    for (const auto& p : n.q2->parameters()) critics.push_back(p);
    return {torch::optim::OptimizerParamGroup(n.v->parameters()),
            torch::optim::OptimizerParamGroup(n.actor->parameters()), torch::optim::OptimizerParamGroup(critics)};
  }

  torch::Tensor expectile_loss(const torch::Tensor& u) const { return iql_expectile_loss(u, c_.expectile); }

  torch::Tensor value_loss(IqlNetworksImpl& n, const torch::Tensor& f, const torch::Tensor& a) const {
    torch::Tensor tq;
    {
      torch::NoGradGuard g;
      auto [t1, t2] = n.q(f, /*target=*/true);
      tq = torch::min(t1, t2).gather(1, a).squeeze(1);
    }
    return expectile_loss(tq - n.value(f));
  }

  torch::Tensor actor_loss(IqlNetworksImpl& n, const torch::Tensor& f, const torch::Tensor& a) const {
    torch::Tensor w;
    {
      torch::NoGradGuard g;
      auto [t1, t2] = n.q(f, /*target=*/true);
      auto adv = torch::min(t1, t2).gather(1, a).squeeze(1) - n.value(f);
      w = iql_advantage_weights(adv, c_.temperature, c_.max_weight);
    }
    auto logp = torch::log_softmax(n.actor->forward(f), 1).gather(1, a).squeeze(1);
    return -(w * logp).mean();
  }

  torch::Tensor critic_loss(IqlNetworksImpl& n, const torch::Tensor& f, const torch::Tensor& a, const torch::Tensor& r,
                            const torch::Tensor& f_next) const {
    torch::Tensor target;
    {
      torch::NoGradGuard g;
      target = r + gamma_ * n.value(f_next);
    }
    auto [q1, q2] = n.q(f, /*target=*/false);
    return torch::mse_loss(q1.gather(1, a).squeeze(1), target) + torch::mse_loss(q2.gather(1, a).squeeze(1), target);
  }

  struct Inputs {
    torch::Tensor f, a, r, f_next;
  };
  Inputs inputs(IqlNetworksImpl& n, const PlanWindow& b) const {
    return {n.features(b.state), b.actions.select(1, 0).unsqueeze(1), b.rewards.select(1, 0),
            n.features(b.states.select(1, 1))};
  }

  torch::Tensor loss(PlanModel& model, const PlanWindow& b, at::Generator&) const override {
    auto& n = nets(model);
    const Inputs x = inputs(n, b);
    return value_loss(n, x.f, x.a) + actor_loss(n, x.f, x.a) + critic_loss(n, x.f, x.a, x.r, x.f_next);
  }

  torch::Tensor train_step(PlanModel& model, const PlanWindow& b, at::Generator&, torch::optim::Optimizer& optimizer,
                           double /*grad_clip*/, const GradientSync& sync) const override {
    auto& n = nets(model);
    static_cast<torch::optim::AdamWOptions&>(optimizer.param_groups()[0].options()).lr(base_lr_);
    static_cast<torch::optim::AdamWOptions&>(optimizer.param_groups()[2].options()).lr(base_lr_);
    const Inputs x = inputs(n, b);
    drop_grads(optimizer);
    auto lv = value_loss(n, x.f, x.a);
    lv.backward();
    if (sync) sync(optimizer);
    optimizer.step();
    drop_grads(optimizer);
    auto la = actor_loss(n, x.f, x.a);
    la.backward();
    if (sync) sync(optimizer);
    optimizer.step();
    drop_grads(optimizer);
    auto lq = critic_loss(n, x.f, x.a, x.r, x.f_next);
    lq.backward();
    if (sync) sync(optimizer);
    optimizer.step();
    drop_grads(optimizer);
    n.update_targets(c_.polyak);
    return (lv + la + lq).detach();
  }

 private:
  IqlConfig c_;
  double gamma_, base_lr_;
};

}  // namespace

std::unique_ptr<ModelFamily> make_iql_family(const TrainLayerConfig& c) {
  if (c.windows.horizon < 2)
    throw ConfigError(c.source + ": key 'windows.horizon': train.model iql needs windows of length 2 (s_t, s_t+1), got " +
                      std::to_string(c.windows.horizon));
  if (c.train.grad_clip > 0) spdlog::info("train.model iql: train.grad_clip is not used (the original clips nothing)");
  return std::make_unique<IqlFamily>(c);
}

}  // namespace cdas
