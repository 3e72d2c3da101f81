#include "models/bundle.h"

#include <unistd.h>

#include <ATen/CPUGeneratorImpl.h>
#include <filesystem>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "core/files.h"
#include "models/safetensors.h"
#include "models/schedule.h"
#include "sim/actions.h"

namespace cdas {

namespace fs = std::filesystem;

namespace {

std::string shape_string(c10::IntArrayRef s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

std::vector<std::pair<std::string, torch::Tensor>> named_state(const torch::nn::Module& m) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : m.named_parameters(true)) out.emplace_back(p.key(), p.value().detach());
  for (const auto& b : m.named_buffers(true)) out.emplace_back(b.key(), b.value().detach());
  return out;
}

std::vector<std::pair<std::string, torch::Tensor>> tables(const ModelSpec& s) {
  const ActionTable actions(Grid{s.rows, s.cols}, s.fov_depth);
  const int A = actions.size(), n = s.rows * s.cols;
  auto cell = torch::empty({A}, torch::kInt32), dir = torch::empty({A}, torch::kInt32);
  auto offsets = torch::empty({A + 1}, torch::kInt32), mask = torch::zeros({A, n});
  std::vector<int32_t> cells;
  offsets[0] = 0;
  for (int a = 0; a < A; ++a) {
    cell[a] = actions.action(a).cell;
    dir[a] = actions.action(a).dir;
    for (int c : actions.cells(a)) {
      cells.push_back(c);
      mask[a][c] = 1.0f;
    }
    offsets[a + 1] = static_cast<int32_t>(cells.size());
  }
  auto cells_t = torch::from_blob(cells.data(), {static_cast<int64_t>(cells.size())}, torch::kInt32).clone();
  const NoiseSchedule sched(s.diffusion_steps, parse_schedule(s.schedule));
  auto f64 = [](const std::vector<double>& v) {
    return torch::from_blob(const_cast<double*>(v.data()), {static_cast<int64_t>(v.size())}, torch::kFloat64).clone();
  };
  return {{"actions.cell", cell},       {"actions.dir", dir},   {"actions.offsets", offsets},
          {"actions.cells", cells_t},   {"actions.mask", mask}, {"schedule.betas", f64(sched.betas)},
          {"schedule.alphas_cumprod", f64(sched.alphas_cumprod)}};
}

struct Reference {
  torch::Tensor state, plan, step;
};

Reference reference_input(const ModelSpec& s, std::uint64_t seed) {
  at::Generator gen = at::detail::createCPUGenerator(seed);
  const int64_t B = 4;
  Reference r;
  r.state = torch::rand({B, 2, s.rows, s.cols}, gen, torch::TensorOptions().dtype(torch::kFloat32));
  r.state.select(1, 1).mul_(static_cast<float>(s.sigma * s.sigma));  // variances on the scale of sigma^2
  r.plan = torch::rand({B, s.horizon * s.frame_channels, s.rows, s.cols}, gen, torch::TensorOptions().dtype(torch::kFloat32)) * 2 - 1;
  r.step = torch::linspace(0, s.diffusion_steps - 1, B).round();
  return r;
}

torch::Tensor run(const PlanModel& m, const Reference& r) {
  torch::NoGradGuard g;
  return m.forward(r.state, r.plan, r.step).contiguous();
}

}  // namespace

// A bundle file as written by write_bundle: it must carry its data hash (which
// read_safetensors then checks), so a file whose hash was stripped is not taken on trust.
SafetensorsFile read_bundle_file(const std::string& dir, const std::string& name) {
  const std::string path = (fs::path(dir) / name).string();
  SafetensorsFile f = read_safetensors(path);
  if (!f.metadata.count("fnv1a64"))
    throw InputError("bundle '" + dir + "': " + name + " has no fnv1a64 hash in its metadata (not written by cdas export, or edited)");
  return f;
}

void check_spec_fits(const ModelSpec& spec, const std::string& weights_file, const std::string& what,
                     const std::string& holder) {
  std::error_code ec;
  const auto bytes = fs::file_size(weights_file, ec);
  if (!ec && 4.0 * spec.min_parameters() > static_cast<double>(bytes))
    throw InputError(what + " needs at least " + std::to_string(static_cast<long long>(spec.min_parameters())) +
                     " weights, but " + holder + " holds only " + std::to_string(bytes) +
                     " bytes (the spec and the weights do not belong together)");
}

PlanModel make_model_from(const ModelSpec& spec, const std::string& where) {
  try {
    return make_model(spec);
  } catch (const std::invalid_argument& e) {  // sizes the architecture cannot take (a grid it cannot halve)
    throw InputError(where + ": " + e.what());
  }
}

bool is_bundle(const std::string& path) {
  return fs::is_directory(path) && fs::exists(fs::path(path) / "model.json");
}

void check_bundle_target(const std::string& dir) {
  const fs::path target(dir);
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  if (!fs::is_directory(target, ec))
    throw InputError("export -o '" + dir + "': is a file, not a folder; give a new folder or an existing bundle");
  if (is_bundle(dir)) {  // an earlier export: replaced as a whole, unless it holds something else too
    static const std::set<std::string> bundle_files = {"model.json", "model.safetensors", "tables.safetensors",
                                                       "reference.safetensors"};
    for (const auto& e : fs::directory_iterator(target, ec))
      if (!bundle_files.count(e.path().filename().string()))
        throw InputError("export -o '" + dir + "': the bundle folder also holds '" + e.path().filename().string() +
                         "', which is not part of a bundle; nothing was written. Give a new folder, or move it out");
    return;
  }
  if (fs::is_empty(target, ec)) return;
  throw InputError("export -o '" + dir + "': the folder exists and is not a bundle (no model.json); "
                           "nothing was written. Give a new folder or an existing bundle");
}

void write_bundle(const std::string& dir, const PlanModel& model, const BundleSource& source, std::uint64_t seed) {
  const fs::path target(dir);
  check_bundle_target(dir);
  clean_stale_siblings(dir);
  const fs::path tmp = target.string() + ".tmp." + std::to_string(::getpid());
  fs::remove_all(tmp);
  make_dirs(tmp.string());
  try {
    const ModelSpec& s = model.spec;
    nlohmann::ordered_json j;
    j["format"] = kBundleFormat;
    j["family"] = s.family;
    j["spec"] = nlohmann::ordered_json::parse(s.to_json());
    if (model.target_mean.defined())
      j["normalisation"] = {{"target_mean", model.target_mean.item<double>()}, {"target_std", model.target_std.item<double>()},
                            {"applied", "output = network * target_std + target_mean (inside the model)"}};
    else
      j["normalisation"] = nullptr;
    const bool joint = s.frame_channels == 3;
    j["inputs"] = {{"state", "[B, 2, rows, cols] float32: belief mean, belief variance"},
                   {"plan", s.family == "iql" ? "unused"
                            : joint ? "[B, 3 * horizon, rows, cols] float32: per frame h, channels 3h..3h+2 = 2 mean - 1, "
                                      "2 var / sigma^2 - 1, action mask in [-1, 1]"
                                    : "[B, horizon, rows, cols] float32: action masks scaled to [-1, 1]"},
                   {"step", s.family == "iql" ? "unused" : "[B] float32: diffusion step (0 = clean)"}};
    if (s.family == "iql")
      j["output"] = "[B, actions]: actor logits over the action table";
    else if (s.family == "trajectory" || s.family == "diffuser")
      j["output"] = std::string(joint ? "[B, 3 * horizon, rows, cols]" : "[B, horizon, rows, cols]") +
                    (s.prediction == "epsilon" ? ": predicted noise epsilon" : ": predicted clean plan x0");
    else
      j["output"] = "[B]: scalar score";
    j["source"] = {{"checkpoint", source.checkpoint}, {"step", source.step},
                   {"dataset", nlohmann::json::parse(source.dataset_json.empty() ? "{}" : source.dataset_json)}};
    j["files"] = {{"weights", "model.safetensors"}, {"tables", "tables.safetensors"}, {"reference", "reference.safetensors"}};
    const std::map<std::string, std::string> meta{{"format", kBundleFormat}, {"family", s.family}};
    write_safetensors((tmp / "model.safetensors").string(), named_state(*model.module), meta);
    write_safetensors((tmp / "tables.safetensors").string(), tables(s), meta);
    const Reference r = reference_input(s, seed);
    write_safetensors((tmp / "reference.safetensors").string(),
                      {{"state", r.state}, {"plan", r.plan}, {"step", r.step}, {"output", run(model, r)}}, meta);
    write_file_atomic((tmp / "model.json").string(), j.dump(2) + "\n");
    // Swap in: the old bundle (if any) is moved aside first, removed only after the new one is in place.
    const fs::path old = target.string() + ".old." + std::to_string(::getpid());
    if (fs::exists(target)) {
      if (fs::is_empty(target)) fs::remove(target);
      else fs::rename(target, old);
    }
    fs::rename(tmp, target);
    fs::remove_all(old);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

PlanModel load_bundle(const std::string& dir, const std::string& expected_family) {
  const fs::path d(dir);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file((d / "model.json").string()));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("bundle '" + dir + "': model.json is not valid JSON (" + e.what() + ")");
  }
  const auto format = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || format == j.end() || !format->is_string() || format->get<std::string>() != kBundleFormat)
    throw InputError("bundle '" + dir + "': model.json is not a " + std::string(kBundleFormat) + " bundle");
  ModelSpec spec;
  try {
    spec = ModelSpec::from_json(j.at("spec").dump());
  } catch (const nlohmann::json::exception& e) {
    throw InputError("bundle '" + dir + "': model.json has no valid 'spec' (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    throw InputError("bundle '" + dir + "': model.json: " + e.what());
  }
  if (!expected_family.empty() && spec.family != expected_family)
    throw InputError("bundle '" + dir + "' holds a '" + spec.family + "' model, expected a '" + expected_family +
                             "' model");
  check_spec_fits(spec, (d / "model.safetensors").string(), "bundle '" + dir + "': model.json's spec",
                  "model.safetensors");
  PlanModel model = make_model_from(spec, "bundle '" + dir + "': model.json");
  const SafetensorsFile w = read_bundle_file(dir, "model.safetensors");
  {
    const SafetensorsFile t = read_bundle_file(dir, "tables.safetensors");
    for (const auto& [name, expected] : tables(spec)) {
      bool same = false;
      for (const auto& [other, got] : t.tensors)
        if (other == name) same = got.sizes() == expected.sizes() && got.scalar_type() == expected.scalar_type() && torch::equal(got, expected);
      if (!same)
        throw InputError("bundle '" + dir + "': tables.safetensors: '" + name +
                                 "' is missing or differs from the tables of the spec in model.json");
    }
  }
  std::map<std::string, const torch::Tensor*> by_name;
  for (const auto& [name, t] : w.tensors) by_name[name] = &t;
  torch::NoGradGuard g;
  for (auto& [name, target] : named_state(*model.module)) {
    auto it = by_name.find(name);
    if (it == by_name.end())
      throw InputError("bundle '" + dir + "': model.safetensors has no tensor '" + name + "' (another architecture)");
    if (it->second->sizes() != target.sizes())
      throw InputError("bundle '" + dir + "': tensor '" + name + "' has shape " + shape_string(it->second->sizes()) +
                               ", the model expects " + shape_string(target.sizes()));
    if (it->second->scalar_type() != target.scalar_type())
      throw InputError("bundle '" + dir + "': tensor '" + name + "' has dtype " +
                               std::string(c10::toString(it->second->scalar_type())) + ", the model expects " +
                               std::string(c10::toString(target.scalar_type())));
    if (it->second->is_floating_point() && !torch::isfinite(*it->second).all().item<bool>())
      throw InputError("bundle '" + dir + "': tensor '" + name + "' holds NaN or Inf");
    target.copy_(*it->second);
    by_name.erase(it);
  }
  if (!by_name.empty())
    throw InputError("bundle '" + dir + "': model.safetensors holds '" + by_name.begin()->first +
                             "', which the model does not have (another architecture)");
  model.module->eval();
  for (auto& p : model.module->parameters()) p.requires_grad_(false);
  return model;
}

double bundle_reference_error(const std::string& dir) {
  const PlanModel m = load_bundle(dir, "");
  const SafetensorsFile r = read_bundle_file(dir, "reference.safetensors");
  const Reference in{r.at("state"), r.at("plan"), r.at("step")};
  const auto out = run(m, in);
  const auto& expected = r.at("output");
  if (out.sizes() != expected.sizes())
    throw InputError("bundle '" + dir + "': reference output has shape " + shape_string(expected.sizes()) +
                             ", the model gives " + shape_string(out.sizes()));
  return (out - expected).abs().max().item<double>();
}

}  // namespace cdas
