#include "models/factory.h"

#include <dlfcn.h>
#include <malloc.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/limits.h"
#include "models/gat.h"
#include "models/iql.h"
#include "models/unet.h"
#include "sim/actions.h"

namespace cdas {

std::string ModelSpec::to_json() const {
  nlohmann::ordered_json j;
  j["family"] = family;
  j["arch"] = arch;
  j["horizon"] = horizon;
  j["rows"] = rows;
  j["cols"] = cols;
  j["fov_depth"] = fov_depth;
  j["sigma"] = sigma;
  j["diffusion_steps"] = diffusion_steps;
  j["schedule"] = schedule;
  j["clip"] = clip;
  j["prediction"] = prediction;
  j["actions"] = actions;
  j["frame_channels"] = frame_channels;
  j["mlp"] = mlp;
  j["unet"] = {{"width", unet.width}, {"multipliers", unet.multipliers}, {"time_dim", unet.time_dim},
               {"state_dim", unet.state_dim}, {"groups", unet.groups}};
  j["gat"] = {{"dim", gat.dim}, {"heads", gat.heads}, {"layers", gat.layers}};
  return j.dump();
}

namespace {
// An integer field: a float or an out-of-range number is refused by name (nlohmann's own
// conversion of 4e51 to int is undefined behaviour; fuzz_bundle found it).
int spec_int(const nlohmann::json& v, const std::string& key) {
  if (!v.is_number_integer()) throw std::invalid_argument("spec key '" + key + "': expected an integer, got " + v.dump());
  const std::int64_t x = v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT32_MAX) ? std::int64_t(INT32_MAX) + 1
                                                                                                     : v.get<std::int64_t>();
  if (x < INT32_MIN || x > INT32_MAX) throw std::invalid_argument("spec key '" + key + "': " + v.dump() + " is out of range");
  return static_cast<int>(x);
}
std::vector<int> spec_ints(const nlohmann::json& v, const std::string& key) {
  if (!v.is_array()) throw std::invalid_argument("spec key '" + key + "': expected a list of integers, got " + v.dump());
  std::vector<int> out;
  for (const auto& x : v) out.push_back(spec_int(x, key));
  return out;
}
}  // namespace

ModelSpec ModelSpec::from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  ModelSpec s;
  s.family = j.at("family");
  s.arch = j.at("arch");
  s.horizon = spec_int(j.at("horizon"), "horizon");
  s.rows = spec_int(j.at("rows"), "rows");
  s.cols = spec_int(j.at("cols"), "cols");
  s.fov_depth = spec_int(j.at("fov_depth"), "fov_depth");
  s.sigma = j.at("sigma");
  s.diffusion_steps = spec_int(j.at("diffusion_steps"), "diffusion_steps");
  s.schedule = j.at("schedule");
  s.clip = j.at("clip");
  // Added with the learned baselines; older checkpoints predate them.
  s.prediction = j.value("prediction", std::string("x0"));
  s.actions = j.contains("actions") ? spec_int(j.at("actions"), "actions") : 0;
  s.frame_channels = j.contains("frame_channels") ? spec_int(j.at("frame_channels"), "frame_channels") : 1;
  s.mlp = j.contains("mlp") ? spec_ints(j.at("mlp"), "mlp") : std::vector<int>{};
  const auto& u = j.at("unet");
  s.unet.width = spec_int(u.at("width"), "unet.width");
  s.unet.multipliers = spec_ints(u.at("multipliers"), "unet.multipliers");
  s.unet.time_dim = spec_int(u.at("time_dim"), "unet.time_dim");
  s.unet.state_dim = spec_int(u.at("state_dim"), "unet.state_dim");
  s.unet.groups = spec_int(u.at("groups"), "unet.groups");
  const auto& g = j.at("gat");
  s.gat.dim = spec_int(g.at("dim"), "gat.dim");
  s.gat.heads = spec_int(g.at("heads"), "gat.heads");
  s.gat.layers = spec_int(g.at("layers"), "gat.layers");
  s.check();
  return s;
}

void ModelSpec::check() const {
  auto in = [](const std::string& key, long long v, long long lo, long long hi) {
    if (v < lo || v > hi)
      throw std::invalid_argument("spec key '" + key + "': expected an integer in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "], got " + std::to_string(v));
  };
  auto one_of = [](const std::string& key, const std::string& v, std::initializer_list<const char*> allowed) {
    std::string list;
    for (const char* a : allowed) {
      if (v == a) return;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    throw std::invalid_argument("spec key '" + key + "': expected one of " + list + ", got '" + v + "'");
  };
  one_of("family", family, {"trajectory", "return", "distance", "iql", "diffuser", "diffuser_value"});
  one_of("arch", arch, {"unet", "gat", "mlp"});
  one_of("prediction", prediction, {"x0", "epsilon"});
  one_of("schedule", schedule, {"cosine", "linear"});
  in("horizon", horizon, 1, 256);
  in("rows", rows, 1, 1024);
  in("cols", cols, 1, 1024);
  in("fov_depth", fov_depth, 1, 64);
  if (!(sigma >= 1e-4 && sigma <= 10.0))
    throw std::invalid_argument("spec key 'sigma': expected a number in [1e-04, 10.0], got " + std::to_string(sigma));
  in("diffusion_steps", diffusion_steps, 1, 100000);
  in("actions", actions, 0, 10000000);
  if (frame_channels != 1 && frame_channels != 3)
    throw std::invalid_argument("spec key 'frame_channels': expected 1 or 3, got " + std::to_string(frame_channels));
  in("mlp (layers)", static_cast<long long>(mlp.size()), 0, 16);
  for (int w : mlp) in("mlp", w, 1, 65536);
  in("unet.width", unet.width, 1, 4096);
  in("unet.multipliers (levels)", static_cast<long long>(unet.multipliers.size()), 1, 8);
  for (int m : unet.multipliers) in("unet.multipliers", m, 1, 64);
  in("unet.time_dim", unet.time_dim, 1, 4096);
  in("unet.state_dim", unet.state_dim, 1, 4096);
  in("unet.groups", unet.groups, 1, 4096);
  in("gat.dim", gat.dim, 1, 4096);
  in("gat.heads", gat.heads, 1, 64);
  in("gat.layers", gat.layers, 1, 64);
  if (gat.dim % gat.heads != 0)
    throw std::invalid_argument("spec key 'gat.dim' (" + std::to_string(gat.dim) + "): must be divisible by 'gat.heads' (" +
                                std::to_string(gat.heads) + ")");
}

double ModelSpec::min_parameters() const {
  const double n = static_cast<double>(rows) * cols;
  double p = 0;
  if (arch == "unet") {
    const double kk = rows == 1 ? 3 : 9;  // 1x3 kernels on one row, 3x3 otherwise
    p += 2 * n * 2 * unet.state_dim;      // the state encoder's first layer
    std::vector<double> ch;
    for (int m : unet.multipliers) ch.push_back(static_cast<double>(unet.width) * m);
    double in = static_cast<double>(horizon) * frame_channels;
    // Two residual blocks of two convolutions per level: down (in -> c, c -> c), middle (c -> c
    // twice) and up (2c -> c, c -> c).
    for (double c : ch) p += (in * c + 3 * c * c) * kk, in = c;
    if (family == "trajectory" || family == "diffuser") {
      p += 4 * ch.back() * ch.back() * kk;
      for (double c : ch) p += 5 * c * c * kk;
    }
  } else if (arch == "gat") {
    p += n * n;  // the Manhattan distance table
    p += static_cast<double>(gat.layers) * gat.dim * gat.dim;
  } else {  // mlp: IQL's six networks, 2n inputs
    double in = 2 * n;
    for (int w : mlp) p += 6 * in * w, in = w;
    p += 5 * in * std::max(1, actions) + in;  // Q1, Q2, their targets and the actor score actions; V is one number
  }
  return p;
}

ModelSpec spec_from_config(const Config& c, int rows, int cols, double sigma) {
  ModelSpec s;
  s.family = c.train.model;
  s.arch = c.train.model == "distance" ? "gat"
           : c.train.model == "iql"    ? "mlp"
           : c.train.model == "return" ? c.model.return_arch
                                       : "unet";  // trajectory, diffuser, diffuser_value
  s.horizon = c.windows.horizon;
  s.rows = rows;
  s.cols = cols;
  s.fov_depth = c.sensing.fov_depth;
  s.sigma = sigma;
  s.diffusion_steps = c.diffusion.steps;
  s.schedule = c.diffusion.schedule;
  s.clip = c.diffusion.clip;
  if (c.train.model == "trajectory") s.prediction = c.diffusion.prediction;
  if (c.train.model == "diffuser" || c.train.model == "diffuser_value") s.frame_channels = 3;
  if (c.train.model == "iql") {
    s.actions = ActionTable(Grid{rows, cols}, c.sensing.fov_depth).size();
    s.mlp = c.iql.hidden;
  }
  s.unet = c.model.unet;
  s.gat = c.model.gat;
  return s;
}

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
      .frame_channels(s.frame_channels);
}
GatOptions gat_options(const ModelSpec& s) {
  return GatOptions(s.horizon, s.rows, s.cols)
      .dim(s.gat.dim)
      .heads(s.gat.heads)
      .layers(s.gat.layers)
      .diffusion_steps(s.diffusion_steps)
      .sigma(s.sigma)
      .use_state(s.family != "distance");
}
}  // namespace

torch::Device resolve_device(const std::string& name) {
  if (name == "cuda") {
    if (!torch::cuda::is_available()) throw ConfigError("key 'device': cuda was asked for but CUDA is not available");
    return torch::kCUDA;
  }
  if (name == "auto" && torch::cuda::is_available()) return torch::kCUDA;
  return torch::kCPU;
}

void set_compute_threads(int threads) {
  // Keep freed tensor memory in the heap: with glibc's defaults every multi-megabyte activation is
  // mmap'd, page-faulted in zeroed and unmapped again on each call (measured: the 8x8 guidance
  // gradient for 100 plans took 179 ms this way and 25 ms with these settings).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
  torch::set_num_threads(threads);
  using SetThreads = void (*)(int);
  if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) f(threads);
}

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
  return m;
}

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
        flops += 2.0 * static_cast<double>(n) * static_cast<double>(n) * static_cast<double>(ga->options.out());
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

}  // namespace cdas
