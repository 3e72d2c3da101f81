#include "models/spec.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/limits.h"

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
  if (state != "belief") j["state"] = state;  // written only when not the belief alone: older specs read as before
  j["mlp"] = mlp;
  j["unet"] = {{"width", unet.width}, {"multipliers", unet.multipliers}, {"time_dim", unet.time_dim},
               {"state_dim", unet.state_dim}, {"groups", unet.groups}};
  j["gat"] = {{"dim", gat.dim}, {"heads", gat.heads}, {"layers", gat.layers}};
  if (gat.radius > 0) j["gat"]["radius"] = gat.radius;  // written only when local: dense specs read as before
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
  s.state = j.value("state", std::string("belief"));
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
  s.gat.radius = g.contains("radius") ? spec_int(g.at("radius"), "gat.radius") : 0;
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
  one_of("state", state, {"belief", "belief_position", "belief_position_gain"});
  const bool trajectory_unet = family == "trajectory" && arch == "unet", return_gat = family == "return" && arch == "gat";
  if (state == "belief_position" && !trajectory_unet)
    throw std::invalid_argument("spec key 'state': belief_position is for trajectory U-Nets, this is a " + family + " " + arch);
  if (state == "belief_position_gain" && !trajectory_unet && !return_gat)
    throw std::invalid_argument("spec key 'state': belief_position_gain is for trajectory U-Nets and return GATs, this is a " +
                                family + " " + arch);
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
  in("gat.radius", gat.radius, 0, 2048);
  if (gat.dim % gat.heads != 0)
    throw std::invalid_argument("spec key 'gat.dim' (" + std::to_string(gat.dim) + "): must be divisible by 'gat.heads' (" +
                                std::to_string(gat.heads) + ")");
}

double ModelSpec::min_parameters() const {
  const double n = static_cast<double>(rows) * cols;
  double p = 0;
  if (arch == "unet") {
    const double kk = rows == 1 ? 3 : 9;  // 1x3 kernels on one row, 3x3 otherwise
    p += state_channels() * n * 2 * unet.state_dim;  // the state encoder's first layer
    std::vector<double> ch;
    for (int m : unet.multipliers) ch.push_back(static_cast<double>(unet.width) * m);
    double in = static_cast<double>(horizon) * frame_channels + (state_channels() - 2);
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

double ModelSpec::attended_cells() const {
  const double n = static_cast<double>(rows) * cols;
  if (gat.radius <= 0 || gat.radius >= rows + cols - 2) return n;
  const double r = gat.radius;
  return std::min(n, 2 * r * r + 2 * r + 1);  // the Manhattan ball of an interior cell
}

// Measured with /usr/bin/time on 8x8 (N = 1000 -> 2000, 4 steps): D-AS 0.155 MB a plan (this
// gives 0.17), CD-AS 0.19 MB (this gives 0.30).
double ModelSpec::floats_per_plan(bool with_gradient) const {
  const double n = static_cast<double>(rows) * cols;
  if (arch == "gat") {
    const double K = attended_cells();
    return gat.layers * (with_gradient ? 8.0 * n * gat.dim + 2.0 * gat.heads * n * K
                                       : 4.0 * n * gat.dim + 1.0 * gat.heads * n * K);
  }
  const double c0 = static_cast<double>(unet.width) * unet.multipliers.front();
  if (!with_gradient) return 6.0 * c0 * n;
  const bool full = family == "trajectory" || family == "diffuser";  // down, middle and up
  double a = 0, cells = n;
  for (int m : unet.multipliers) {
    a += (full ? 5 : 2) * 8.0 * static_cast<double>(unet.width) * m * cells;
    cells /= rows == 1 ? 2 : 4;
  }
  return a;
}

}  // namespace cdas
