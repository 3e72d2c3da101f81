#include "models/checkpoint.h"

#include <climits>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "core/files.h"
#include "core/zip_check.h"
#include "models/bundle.h"

namespace cdas {

namespace {

std::string shape_string(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes();
  return s.str();
}

// A sub-archive ("model", "ema", "optimizer") that must be there.
void read_part(torch::serialize::InputArchive& in, const std::string& key, torch::serialize::InputArchive& part,
               const std::string& path) {
  bool found = false;
  try {
    found = in.try_read(key, part);
  } catch (const c10::Error&) {
  }
  if (!found) throw InputError("checkpoint '" + path + "': missing '" + key + "' (not written by cdas train, or damaged)");
}

std::int64_t read_int(torch::serialize::InputArchive& in, const std::string& key, const std::string& path,
                      std::int64_t lo, std::int64_t hi) {
  c10::IValue v;
  if (!in.try_read(key, v)) throw InputError("checkpoint '" + path + "': missing '" + key + "'");
  if (!v.isInt() || v.toInt() < lo || v.toInt() > hi)
    throw InputError("checkpoint '" + path + "': '" + key + "' is not an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return v.toInt();
}

void read_state(torch::serialize::InputArchive& in, torch::nn::Module& m, const std::string& path,
                const std::string& what) {
  c10::IValue names_value;
  if (!in.try_read("names", names_value)) throw InputError("checkpoint '" + path + "': no " + what + " weights");
  if (!names_value.isString()) throw InputError("checkpoint '" + path + "': " + what + " 'names' is not a string");
  std::map<std::string, int64_t> index;
  std::istringstream names(names_value.toStringRef());
  int64_t i = 0;
  for (std::string line; std::getline(names, line);) index[line] = i++;
  torch::NoGradGuard no_grad;
  auto load = [&](const std::string& name, torch::Tensor& target, bool buffer) {
    auto it = index.find(name);
    if (it == index.end())
      throw InputError("checkpoint '" + path + "': " + what + " has no " + (buffer ? "buffer" : "parameter") +
                               " '" + name + "' (it holds another architecture)");
    torch::Tensor t;
    bool found = false;
    try {
      found = in.try_read("t" + std::to_string(it->second), t, buffer);
    } catch (const c10::Error&) {
    }
    if (!found || !t.defined())
      throw InputError("checkpoint '" + path + "': " + what + " " + (buffer ? "buffer" : "parameter") + " '" + name +
                       "' is listed but its tensor is missing (a damaged file)");
    if (t.scalar_type() != target.scalar_type())
      throw InputError("checkpoint '" + path + "': " + what + " " + (buffer ? "buffer" : "parameter") + " '" + name +
                       "' has dtype " + std::string(c10::toString(t.scalar_type())) + ", the model expects " +
                       std::string(c10::toString(target.scalar_type())));
    if (t.sizes() != target.sizes())
      throw InputError("checkpoint '" + path + "': " + what + " parameter '" + name + "' has shape " +
                               shape_string(t) + " in the checkpoint, the model expects " + shape_string(target));
    if (t.is_floating_point() && !torch::isfinite(t).all().item<bool>())
      throw InputError("checkpoint '" + path + "': " + what + " " + (buffer ? "buffer" : "parameter") + " '" +
                               name + "' holds NaN or Inf (a damaged file or a diverged run)");
    target.copy_(t);
    index.erase(it);
  };
  for (auto& p : m.named_parameters(true)) load(p.key(), p.value(), false);
  for (auto& b : m.named_buffers(true)) load(b.key(), b.value(), true);
  if (!index.empty())
    throw InputError("checkpoint '" + path + "': " + what + " holds '" + index.begin()->first +
                             "', which the model does not have (another architecture)");
}

std::string read_string(torch::serialize::InputArchive& in, const std::string& key, const std::string& path) {
  c10::IValue v;
  if (!in.try_read(key, v) || !v.isString()) throw InputError("checkpoint '" + path + "': missing '" + key + "'");
  return v.toStringRef();
}

void open_archive(torch::serialize::InputArchive& in, const std::string& path) {
  require_regular_file(path, "checkpoint");
  const std::string bytes = read_file(path);
  check_zip_stored_crcs(bytes, path, "checkpoint");
  try {
    in.load_from(bytes.data(), bytes.size());
  } catch (const c10::Error& e) {
    throw InputError("checkpoint '" + path + "': not a readable checkpoint (truncated or corrupt)");
  }
  c10::IValue format;
  if (!in.try_read("format", format) || !format.isString() || format.toStringRef() != kCheckpointFormat)
    throw InputError("checkpoint '" + path + "': not a cdas checkpoint (expected format " + kCheckpointFormat + ")");
}

}  // namespace

std::string checkpoint_file(const std::string& p) {
  return std::filesystem::is_directory(p) ? (std::filesystem::path(p) / "checkpoint.pt").string() : p;
}

namespace {
// The spec of a checkpoint, refused when the model it describes could not fit in the file (its
// weights are stored uncompressed), before that model is built.
ModelSpec spec_of(torch::serialize::InputArchive& in, const std::string& path) {
  try {
    ModelSpec spec = ModelSpec::from_json(read_string(in, "spec", path));
    check_spec_fits(spec, path, "checkpoint '" + path + "': its spec", "the file");
    return spec;
  } catch (const nlohmann::json::exception& e) {
    throw InputError("checkpoint '" + path + "': 'spec' is not a valid model spec (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    throw InputError("checkpoint '" + path + "': " + e.what());
  }
}
}  // namespace

namespace {
CheckpointMeta read_meta(torch::serialize::InputArchive& in, const std::string& path) {
  CheckpointMeta meta;
  meta.spec = spec_of(in, path);
  meta.config_json = read_string(in, "config", path);
  meta.dataset_json = read_string(in, "dataset", path);
  meta.step = read_int(in, "step", path, 0, INT64_MAX);
  c10::IValue world;
  if (in.try_read("world", world)) meta.world = read_int(in, "world", path, 1, 1 << 20);
  c10::IValue provenance;
  if (in.try_read("provenance", provenance)) meta.provenance_json = read_string(in, "provenance", path);
  c10::IValue window_sum;
  if (in.try_read("window_loss_sum", window_sum)) {
    if (!window_sum.isDouble() || !std::isfinite(window_sum.toDouble()))
      throw InputError("checkpoint '" + path + "': 'window_loss_sum' is not a finite number");
    meta.window_loss_sum = window_sum.toDouble();
    meta.window_loss_count = read_int(in, "window_loss_count", path, 1, INT64_MAX);
  }
  return meta;
}
}  // namespace

CheckpointMeta read_checkpoint_meta(const std::string& p) {
  const std::string path = checkpoint_file(p);
  torch::serialize::InputArchive in;
  open_archive(in, path);
  return read_meta(in, path);
}

void load_checkpoint(const std::string& p, const std::string& expected_family, PlanModel& model, PlanModel* ema,
                     torch::optim::Optimizer* optimizer) {
  const std::string path = checkpoint_file(p);
  torch::serialize::InputArchive in;
  open_archive(in, path);
  const ModelSpec spec = spec_of(in, path);
  if (!expected_family.empty() && spec.family != expected_family)
    throw InputError("checkpoint '" + path + "' holds a '" + spec.family + "' model (" + spec.arch +
                             "), expected a '" + expected_family + "' model");
  if (spec.family != model.spec.family)
    throw InputError("checkpoint '" + path + "' holds a '" + spec.family + "' model, the model is '" +
                             model.spec.family + "'");
  torch::serialize::InputArchive m;
  read_part(in, "model", m, path);
  read_state(m, *model.module, path, "model");
  if (ema) {
    torch::serialize::InputArchive e;
    read_part(in, "ema", e, path);
    read_state(e, *ema->module, path, "ema");
  }
  if (optimizer) {
    torch::serialize::InputArchive o;
    read_part(in, "optimizer", o, path);
    try {
      optimizer->load(o);
    } catch (const c10::Error& e) {
      const std::string why = e.what_without_backtrace();
      throw InputError("checkpoint '" + path + "': the optimizer state does not fit the model (" +
                       why.substr(0, why.find('\n')) + ")");
    }
  }
}

PlanModel load_model(const std::string& p, const std::string& expected_family) {
  if (is_bundle(p)) return load_bundle(p, expected_family);
  const std::string path = checkpoint_file(p);
  torch::serialize::InputArchive in;
  open_archive(in, path);
  const CheckpointMeta meta = read_meta(in, path);
  if (!expected_family.empty() && meta.spec.family != expected_family)
    throw InputError("checkpoint '" + path + "' holds a '" + meta.spec.family + "' model, expected a '" +
                             expected_family + "' model");
  PlanModel model = make_model_from(meta.spec, "checkpoint '" + path + "'");
  torch::serialize::InputArchive e;
  read_part(in, "ema", e, path);
  read_state(e, *model.module, path, "ema");
  model.module->eval();
  // Inference only: gradients flow to the plans (guidance), never to the weights.
  for (auto& p : model.module->parameters()) p.requires_grad_(false);
  return model;
}

void export_bundle(const std::string& checkpoint, const std::string& out) {
  check_bundle_target(out);
  const CheckpointMeta meta = read_checkpoint_meta(checkpoint);
  const PlanModel model = load_model(checkpoint, "");
  write_bundle(out, model, BundleSource{checkpoint_file(checkpoint), meta.step, meta.dataset_json});
}

}  // namespace cdas
