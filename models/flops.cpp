#include "models/flops.h"

#include <functional>

#include "models/gat.h"
#include "models/iql.h"
#include "models/layers.h"
#include "models/unet.h"

namespace cdas {

double shared_condition_flops(const PlanModel& model) {
  auto* unet = dynamic_cast<UNet2dImpl*>(model.module.get());
  if (!unet) return 0.0;
  double flops = 0;
  for (const auto& m : unet->modules(/*include_self=*/false)) {
    if (auto* film = dynamic_cast<const FiLMImpl*>(m.get())) flops += 2.0 * static_cast<double>(film->proj->weight.numel());
    if (m.get() == unet->time.get() || m.get() == unet->state_encoder.get())
      for (const auto& p : m->named_parameters(/*recurse=*/true))
        if (p.value().dim() == 2) flops += 2.0 * static_cast<double>(p.value().numel());
  }
  return flops;
}

double forward_flops_per_sample(const PlanModel& model) {
  // Analytic count from the parameter shapes: every weight of a convolution or linear layer is
  // used once per output position; attention adds its two n x n products per head.
  const ModelSpec& s = model.spec;
  const int64_t n = static_cast<int64_t>(s.rows) * s.cols;
  double flops = 0;
  std::function<void(const torch::nn::Module&, int64_t)> visit = [&](const torch::nn::Module& m, int64_t positions) {
    for (const auto& child : m.named_children()) {
      const auto& mod = *child.value();
      int64_t pos = positions;
      if (auto* conv = dynamic_cast<const torch::nn::Conv2dImpl*>(&mod)) {
        flops += 2.0 * static_cast<double>(conv->weight.numel()) * static_cast<double>(pos);
        continue;
      }
      if (auto* convt = dynamic_cast<const torch::nn::ConvTranspose2dImpl*>(&mod)) {
        flops += 2.0 * static_cast<double>(convt->weight.numel()) * static_cast<double>(pos);
        continue;
      }
      if (auto* lin = dynamic_cast<const torch::nn::LinearImpl*>(&mod)) {
        flops += 2.0 * static_cast<double>(lin->weight.numel()) * static_cast<double>(pos);
        continue;
      }
      if (auto* film = dynamic_cast<const FiLMImpl*>(&mod)) {  // once per sample, not per position
        flops += 2.0 * static_cast<double>(film->proj->weight.numel());
        continue;
      }
      if (auto* ga = dynamic_cast<const GraphAttentionImpl*>(&mod)) {
        flops += 2.0 * static_cast<double>(ga->proj->weight.numel()) * static_cast<double>(n);
        if (ga->residual) flops += 2.0 * static_cast<double>(ga->residual->weight.numel()) * static_cast<double>(n);
        flops += 2.0 * static_cast<double>(n) * s.attended_cells() * static_cast<double>(ga->options.out());
        continue;
      }
      visit(mod, pos);
    }
  };
  // Output positions per U-Net level: the full grid, then a quarter (a half in one-row grids) per level.
  if (auto* unet = dynamic_cast<UNet2dImpl*>(model.module.get())) {
    const double shrink = s.rows == 1 ? 2.0 : 4.0;
    const int64_t L = static_cast<int64_t>(s.unet.multipliers.size());
    auto level_pos = [&](int64_t level) { return static_cast<int64_t>(static_cast<double>(n) / std::pow(shrink, level)); };
    for (int64_t i = 0; i < L; ++i) {
      visit(*unet->down_blocks[size_t(2 * i)], level_pos(i));
      visit(*unet->down_blocks[size_t(2 * i + 1)], level_pos(i));
      if (i + 1 < L) {
        auto conv = unet->down_samples[size_t(i)]->as<torch::nn::Conv2d>();
        flops += 2.0 * static_cast<double>(conv->weight.numel()) * static_cast<double>(level_pos(i + 1));
      }
    }
    visit(*unet->mid[0], level_pos(L - 1));
    visit(*unet->mid[1], level_pos(L - 1));
    for (int64_t j = 0; j < L; ++j) {
      const int64_t i = L - 1 - j;
      visit(*unet->up_blocks[size_t(2 * j)], level_pos(i));
      visit(*unet->up_blocks[size_t(2 * j + 1)], level_pos(i));
      if (i > 0) {
        auto conv = unet->up_samples[size_t(j)]->as<torch::nn::ConvTranspose2d>();
        flops += 2.0 * static_cast<double>(conv->weight.numel()) * static_cast<double>(level_pos(i));  // per input position
      }
    }
    flops += 2.0 * static_cast<double>(unet->final_conv->weight.numel() + unet->out_conv->weight.numel()) *
             static_cast<double>(n);
    visit(*unet->time, 1);
    visit(*unet->state_encoder, 1);
    return flops;
  }
  if (auto* ret = dynamic_cast<UNetReturnImpl*>(model.module.get())) {
    const double shrink = s.rows == 1 ? 2.0 : 4.0;
    const int64_t L = static_cast<int64_t>(s.unet.multipliers.size());
    for (int64_t i = 0; i < L; ++i) {
      const auto pos = static_cast<int64_t>(static_cast<double>(n) / std::pow(shrink, i));
      visit(*ret->blocks[size_t(2 * i)], pos);
      visit(*ret->blocks[size_t(2 * i + 1)], pos);
    }
    visit(*ret->time, 1);
    visit(*ret->state_encoder, 1);
    flops += 2.0 * static_cast<double>(ret->head1->weight.numel() + ret->head2->weight.numel());
    return flops;
  }
  if (auto* gat = dynamic_cast<GatScorerImpl*>(model.module.get())) {
    flops += 2.0 * static_cast<double>(gat->input->weight.numel()) * static_cast<double>(n);
    visit(*gat->layers, n);
    flops += 2.0 * static_cast<double>(gat->head1->weight.numel() + gat->head2->weight.numel());
    return flops;
  }
  if (auto* iql = dynamic_cast<IqlNetworksImpl*>(model.module.get())) {
    visit(*iql->actor, 1);  // what a decision runs: the actor once per state
    return flops;
  }
  visit(*model.module, n);
  return flops;
}

std::int64_t parameter_count(const PlanModel& model) {
  std::int64_t n = 0;
  for (const auto& p : model.module->parameters()) n += p.numel();
  return n;
}

}  // namespace cdas
