#include "models/factory.h"

#include <stdexcept>

#include "core/limits.h"
#include "models/gat.h"
#include "models/iql.h"
#include "models/unet.h"
#include "policies/gain_maps.h"

namespace cdas {

namespace {
UNet2dOptions unet_options(const ModelSpec& s) {
  std::vector<int64_t> mult(s.unet.multipliers.begin(), s.unet.multipliers.end());
  return UNet2dOptions(s.horizon, s.rows, s.cols)
      .width(s.unet.width)
      .multipliers(mult)
      .time_dim(s.unet.time_dim)
      .state_dim(s.unet.state_dim)
      .groups(s.unet.groups)
      .sigma(s.sigma)
      .frame_channels(s.frame_channels)
      .extra_state_channels(s.state_channels() - 2);
}
GatOptions gat_options(const ModelSpec& s) {
  return GatOptions(s.horizon, s.rows, s.cols)
      .dim(s.gat.dim)
      .heads(s.gat.heads)
      .layers(s.gat.layers)
      .radius(s.gat.radius)
      .diffusion_steps(s.diffusion_steps)
      .sigma(s.sigma)
      .use_state(s.family != "distance")
      .extra_state_channels(s.family != "distance" ? s.state_channels() - 2 : 0);
}
}  // namespace

PlanModel make_model(const ModelSpec& spec) {
  PlanModel m;
  m.spec = spec;
  spec.check();
  check_memory(4.0 * spec.min_parameters(),
               "a " + spec.family + " model (" + spec.arch + ") on a " + std::to_string(spec.rows) + "x" +
                   std::to_string(spec.cols) + " grid",
               "a smaller model.unet.width / multipliers, model.gat.dim / layers, or grid");
  if (spec.family == "trajectory" || spec.family == "diffuser") {
    if (spec.arch != "unet") throw std::invalid_argument("trajectory model: arch must be unet, got '" + spec.arch + "'");
    UNet2d net(unet_options(spec));
    m.module = net.ptr();
    m.forward = [net](const torch::Tensor& s, const torch::Tensor& x, const torch::Tensor& t) mutable {
      return net->forward(s, x, t);
    };
  } else if (spec.arch == "unet" && (spec.family == "return" || spec.family == "diffuser_value")) {
    UNetReturn net(UNetReturnOptions(unet_options(spec)));
    m.module = net.ptr();
    m.target_mean = net->target_mean;
    m.target_std = net->target_std;
    m.forward = [net](const torch::Tensor& s, const torch::Tensor& x, const torch::Tensor& t) mutable {
      return net->forward(s, x, t);
    };
  } else if (spec.arch == "gat" && (spec.family == "return" || spec.family == "distance")) {
    if (spec.gat.dim % spec.gat.heads != 0)
      throw std::invalid_argument("model.gat.dim (" + std::to_string(spec.gat.dim) + ") must be divisible by model.gat.heads (" +
                                  std::to_string(spec.gat.heads) + ")");
    GatScorer net(gat_options(spec));
    m.module = net.ptr();
    m.target_mean = net->target_mean;
    m.target_std = net->target_std;
    m.forward = [net](const torch::Tensor& s, const torch::Tensor& x, const torch::Tensor& t) mutable {
      return net->forward(s, x, t);
    };
  } else if (spec.family == "iql" && spec.arch == "mlp") {
    std::vector<int64_t> hidden(spec.mlp.begin(), spec.mlp.end());
    IqlNetworks net(IqlNetworksOptions(static_cast<int64_t>(spec.rows) * spec.cols, spec.actions)
                        .hidden(hidden)
                        .sigma(spec.sigma));
    m.module = net.ptr();
    m.forward = [net](const torch::Tensor& s, const torch::Tensor&, const torch::Tensor&) mutable {
      return net->forward(s);
    };
  } else {
    throw std::invalid_argument("no model for family '" + spec.family + "' with arch '" + spec.arch + "'");
  }
  // A planner hands all its models one state; each reads the channels its spec names, so a
  // belief model skips the agent's cell that a belief_position model needs.
  const int64_t channels = spec.state_channels();
  m.forward = [inner = std::move(m.forward), channels, state = spec.state, family = spec.family](
                  const torch::Tensor& s, const torch::Tensor& x, const torch::Tensor& t) {
    if (s.dim() != 4 || s.size(1) == channels) return inner(s, x, t);
    if (s.size(1) < channels)
      throw std::invalid_argument("a " + family + " model with state '" + state + "' reads " + std::to_string(channels) +
                                  " state channels, got " + std::to_string(s.size(1)));
    return inner(s.narrow(1, 0, channels), x, t);
  };
  return m;
}

torch::Tensor append_gain_maps(const torch::Tensor& state, double sigma, int fov_depth) {
  const int64_t B = state.size(0), R = state.size(2), C = state.size(3), n = R * C;
  const auto maps = GainMaps::shared(sigma, Grid{static_cast<int>(R), static_cast<int>(C)}, fov_depth);
  const auto belief = state.narrow(1, 0, 2).to(torch::kCPU, torch::kFloat32).contiguous();
  auto gains = torch::empty({B, GainMaps::kChannels, R, C}, torch::kFloat32);
  const float* s = belief.data_ptr<float>();
  float* g = gains.data_ptr<float>();
  for (int64_t b = 0; b < B; ++b) maps->compute(s + b * 2 * n, s + b * 2 * n + n, g + b * GainMaps::kChannels * n);
  return torch::cat({state, gains.to(state.options())}, 1);
}

torch::Tensor model_state(const ModelSpec& spec, const torch::Tensor& belief, const torch::Tensor& position) {
  if (spec.state == "belief") return belief;
  const auto with_position = append_position(belief, position);
  if (spec.state == "belief_position") return with_position;
  return append_gain_maps(with_position, spec.sigma, spec.fov_depth);
}

torch::Tensor append_position(const torch::Tensor& belief, const torch::Tensor& position) {
  const int64_t B = belief.size(0), R = belief.size(2), C = belief.size(3);
  auto cell = torch::zeros({B, R * C}, belief.options());
  cell.scatter_(1, position.to(torch::kInt64).reshape({B, 1}).to(belief.device()), 1.0);
  return torch::cat({belief, cell.reshape({B, 1, R, C})}, 1);
}

}  // namespace cdas
