#include "trainers/trainer.h"

#include <ATen/CPUGeneratorImpl.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "core/files.h"
#include "core/limits.h"
#include "core/hash.h"
#include "core/progress.h"
#include "core/rng.h"
#include "datasets/windows.h"
#include "trainers/batch_order.h"
#include "trainers/checkpoint.h"
#include "trainers/distributed.h"
#include "trainers/family.h"
#include "models/compute.h"
#include "models/flops.h"
#include "trainers/model_spec.h"
#include "trainers/train_config.h"

namespace cdas {

double learning_rate(const TrainConfig& t, std::int64_t step) {
  if (t.warmup > 0 && step < t.warmup) return t.lr * static_cast<double>(step + 1) / t.warmup;
  const double span = std::max<double>(1.0, static_cast<double>(t.steps - t.warmup));
  const double progress = std::min(1.0, static_cast<double>(step - t.warmup) / span);
  const double lo = t.lr * t.lr_min_ratio;
  return lo + 0.5 * (t.lr - lo) * (1.0 + std::cos(M_PI * progress));
}

namespace {

constexpr std::uint64_t kNoiseStream = 0x4015E, kValStream = 0x7A1, kInitStream = 0x1417;

// The dataset identity stored in every shipped checkpoint (and checked by --resume) was first made
// with an offset basis that lacks the last digit of FNV-1a's; it stays so that they still resume.
std::string fnv1a(const std::string& s) { return fnv1a64_hex(s, 1469598103934665603ULL); }

PlanWindow to_device(PlanWindow b, torch::Device d) {
  for (torch::Tensor* t : {&b.state, &b.plan, &b.rewards, &b.ret, &b.distance, &b.first_leg, &b.position, &b.actions})
    *t = t->to(d);
  if (b.states.defined()) b.states = b.states.to(d);
  return b;
}

void copy_weights(PlanModel& to, const PlanModel& from) {
  torch::NoGradGuard g;
  auto tp = to.module->parameters(true), fp = from.module->parameters(true);
  for (size_t i = 0; i < tp.size(); ++i) tp[i].copy_(fp[i]);
  auto tb = to.module->buffers(true), fb = from.module->buffers(true);
  for (size_t i = 0; i < tb.size(); ++i) tb[i].copy_(fb[i]);
}

// The EMA decay after optimiser step `step` (0-based): fixed, or with train.ema_power > 0 Diffusion
// Policy's warm-up 1 - (1 + k)^-power, k = step - 1 (0 for the first two steps), capped at ema_decay.
double ema_decay(const TrainConfig& t, std::int64_t step) {
  if (t.ema_power <= 0) return t.ema_decay;
  const double k = static_cast<double>(std::max<std::int64_t>(0, step - 1));
  if (k <= 0) return 0.0;
  return std::clamp(1.0 - std::pow(1.0 + k, -t.ema_power), 0.0, t.ema_decay);
}

void ema_update(PlanModel& ema, const PlanModel& model, double decay) {
  torch::NoGradGuard g;
  auto ep = ema.module->parameters(true), mp = model.module->parameters(true);
  for (size_t i = 0; i < ep.size(); ++i) ep[i].mul_(decay).add_(mp[i], 1.0 - decay);
}

// Keeps metrics.jsonl lines up to `step` (a resumed run continues after its checkpoint).
void truncate_metrics(const std::string& path, std::int64_t step) {
  if (!std::filesystem::exists(path)) return;
  std::ifstream in(path);
  std::string kept;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.value("step", std::int64_t(0)) <= step) kept += line + "\n";
  }
  write_file_atomic(path, kept);
}

// The dataset record with its path made absolute, so "./h5/x.h5" and "h5/x.h5" are one file.
std::string dataset_identity(const std::string& dataset_json) {
  auto j = nlohmann::json::parse(dataset_json, nullptr, false);
  if (j.is_discarded() || !j.contains("path") || !j["path"].is_string()) return dataset_json;
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(j["path"].get<std::string>(), ec);
  if (!ec) j["path"] = p.string();
  return j.dump();
}

}  // namespace

void check_resume_config(const std::string& ckpt, const std::string& old_json, const TrainLayerConfig& c) {
  const auto old = nlohmann::json::parse(old_json, nullptr, false);
  const auto now = nlohmann::json::parse(c.to_json());
  if (old.is_discarded()) throw ConfigError("--resume: checkpoint '" + ckpt + "' holds no readable config");
  // A train key the checkpoint's config lacks was added after it was written, when it had its default.
  TrainConfig fresh;
  const auto defaults = nlohmann::json{{"train", nlohmann::json::parse(section_to_json(fresh))}};
  std::string changed;
  auto compare = [&](const std::string& section, const std::string& key) {
    auto in = [&](const nlohmann::json& j) { return section.empty() ? j.value(key, nlohmann::json()) : j.value(section, nlohmann::json::object()).value(key, nlohmann::json()); };
    const auto a = in(old).is_null() ? in(defaults) : in(old);
    const auto b = in(now);
    if (a != b) changed += std::string(changed.empty() ? "" : ", ") + (section.empty() ? key : section + "." + key) + " " + a.dump() + " -> " + b.dump();
  };
  compare("", "seed");
  for (const char* key : {"model", "steps", "batch", "lr", "weight_decay", "warmup", "lr_min_ratio", "grad_clip",
                          "ema_decay", "beta1", "beta2", "noise_return", "val_windows", "return_target",
                          "target_alternatives", "target_alternatives_from", "target_alternative_temperature", "target_samples", "target_horizon", "target_k", "target_centre", "target_episodes",
                          "return_loss", "rank_temperature"})
    compare("train", key);
  for (const char* key : {"horizon", "gamma", "val_fraction"}) compare("windows", key);
  if (!changed.empty())
    throw ConfigError("--resume: the config differs from the one checkpoint '" + ckpt + "' was trained with (" +
                      changed + "); resume with the same keys, or start again with --overwrite");
}

namespace {

// Refuses to replace a finished run without --overwrite, and --resume without a checkpoint.
void check_run_folder(const TrainLayerConfig& c, const TrainOptions& o, const std::string& ckpt) {
  if (!o.resume && !o.overwrite && std::filesystem::exists(ckpt))
    throw ConfigError(c.source + ": key 'train.out': '" + c.train.out +
                      "' already holds a checkpoint; pass --resume to continue it or --overwrite to start again");
  if (o.resume && !std::filesystem::exists(ckpt))
    throw ConfigError("--resume: no checkpoint '" + ckpt + "' to continue (key 'train.out')");
  // A folder with files but no trace of a cdas run (config.json is written first) is someone else's.
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path out(c.train.out);
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw ConfigError(c.source + ": key 'train.out': '" + c.train.out + "' is a file, not a folder");
  if (!o.overwrite && fs::is_directory(out, ec) && !fs::is_empty(out, ec) && !fs::exists(ckpt) &&
      !fs::exists(out / "config.json"))
    throw ConfigError(c.source + ": key 'train.out': '" + c.train.out +
                      "' holds files and no cdas run (no config.json or checkpoint); choose a new folder, or pass "
                      "--overwrite to train into it");
}

// The process group of a data-parallel run (null for one process).
std::unique_ptr<ProcessGroup> join_group(const TrainLayerConfig& c, const DistributedEnv& dist, torch::Device device) {
  if (dist.world <= 1) return nullptr;
  if (c.train.batch % dist.world != 0)
    throw ConfigError(c.source + ": key 'train.batch': " + std::to_string(c.train.batch) +
                      " is the global batch and must divide into WORLD_SIZE = " + std::to_string(dist.world) + " equal parts");
  auto group = std::make_unique<ProcessGroup>(dist, c.train.dist_timeout_s, device);
  spdlog::info("train: {} ({}, {}), global batch {} = {} x {}", dist.where(), dist.launcher,
               device.is_cuda() && ProcessGroup::nccl_available() ? "nccl" : "gloo", c.train.batch, dist.world,
               c.train.batch / dist.world);
  return group;
}

// The episode file and its training and validation windows (split by episode).
struct TrainingData {
  std::shared_ptr<const EpisodeFile> file;
  EpisodeSplit split;
  std::shared_ptr<const WindowIndex> train, val;
};

// The windows' options, the search targets' keys checked (train.model, train.target_centre).
WindowOptions window_options(const TrainLayerConfig& c, std::uint64_t seed) {
  WindowOptions wopt{c.windows.horizon, c.windows.gamma};
  wopt.search.target = parse_return_target(c.train.return_target);
  if (c.train.return_loss == "listwise" && c.train.model != "return")
    throw ConfigError(c.source + ": key 'train.return_loss': listwise is a loss of the return model; train.model is '" +
                      c.train.model + "'");
  if (wopt.search.target == ReturnTarget::kRealised && c.train.return_loss == "listwise")
    throw ConfigError(c.source + ": key 'train.return_loss': listwise needs a search target (train.return_target "
                      "plan_gain or rollout, with train.target_alternatives > 0); train.return_target is 'realised'");
  if (wopt.search.target == ReturnTarget::kRealised) return wopt;
  if (c.train.model != "return")
    throw ConfigError(c.source + ": key 'train.return_target': '" + c.train.return_target +
                      "' is a target of the return model; train.model is '" + c.train.model + "'");
  if (c.train.target_centre && c.train.target_alternatives == 0)
    throw ConfigError(c.source + ": key 'train.target_centre': true needs train.target_alternatives > 0 "
                      "(with no alternatives every centred value is 0)");
  if (c.train.return_loss == "listwise" && c.train.target_alternatives == 0)
    throw ConfigError(c.source + ": key 'train.return_loss': listwise needs train.target_alternatives > 0 "
                      "(it compares the variants of each window)");
  wopt.search.alternatives = c.train.target_alternatives;
  wopt.search.choice = parse_alternative_choice(c.train.target_alternatives_from);
  wopt.search.temperature = c.train.target_alternative_temperature;
  wopt.search.centre = c.train.target_centre;
  wopt.search.rollout.samples = c.train.target_samples;
  wopt.search.rollout.horizon = c.train.target_horizon;
  wopt.search.rollout.targets = c.train.target_k;
  wopt.search.seed = seed;
  wopt.search.threads = c.resolved_threads();
  return wopt;
}

// The run of consecutive windows a batch keeps whole: a window's variants under the listwise loss.
std::size_t batch_group(const TrainLayerConfig& c) {
  return static_cast<std::size_t>(std::max<int64_t>(1, listwise_group(c.train)));
}

// The episode file and its split; the windows come later (cut_windows), after every config check,
// since search targets take minutes to compute.
TrainingData open_training_data(const TrainLayerConfig& c, const WindowOptions& wopt, std::uint64_t seed) {
  TrainingData d;
  d.file = std::make_shared<const EpisodeFile>(EpisodeFile::open(c.train.data));
  std::int64_t episodes = d.file->episodes();
  if (wopt.search.target != ReturnTarget::kRealised && c.train.target_episodes > 0)
    episodes = std::min(episodes, c.train.target_episodes);
  d.split = split_episodes(episodes, c.windows.val_fraction, seed);
  return d;
}

void cut_windows(TrainingData& d, const TrainLayerConfig& c, const WindowOptions& wopt) {
  const auto started = std::chrono::steady_clock::now();
  d.train = std::make_shared<const WindowIndex>(d.file, d.split.train, wopt);
  d.val = std::make_shared<const WindowIndex>(d.file, d.split.val, wopt);
  if (wopt.search.target != ReturnTarget::kRealised)
    spdlog::info("train: {} targets of {} + {} windows ({} per window) in {:.1f} s", c.train.return_target,
                 d.train->size(), d.val->size(), 1 + wopt.search.alternatives,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  if (d.train->size() == 0) throw ConfigError(c.source + ": key 'train.data': no training windows in '" + c.train.data + "'");
}

// The identity of the training data stored in the checkpoint (and checked on --resume).
std::string dataset_json(const TrainLayerConfig& c, const EpisodeFile& file) {
  nlohmann::ordered_json dataset;
  dataset["path"] = c.train.data;
  dataset["episodes"] = file.episodes();
  dataset["steps"] = file.info().shape.steps;
  dataset["seed"] = file.info().seed;
  dataset["config_hash"] = fnv1a(file.info().config_yaml);
  return dataset.dump();
}

// The model and its EMA on `device`, seeded, with fitted output normalisation (or the weights and
// normalisation of `start`, when fine-tuning), and on every rank rank 0's weights.
void init_models(PlanModel& model, PlanModel& ema, ModelFamily& family, const WindowIndex& train, ProcessGroup* group,
                 torch::Device device, const PlanModel* start) {
  model.module->to(device);
  ema.module->to(device);
  // Rebind the normalisation handles after the move.
  if (model.target_mean.defined()) {
    model.target_mean = model.module->named_buffers(true)["target_mean"];
    model.target_std = model.module->named_buffers(true)["target_std"];
    ema.target_mean = ema.module->named_buffers(true)["target_mean"];
    ema.target_std = ema.module->named_buffers(true)["target_std"];
  }
  if (start)
    copy_weights(model, *start);
  else
    family.fit_targets(model, train);
  if (group) {  // every rank starts from rank 0's weights (and normalisation buffers)
    std::vector<torch::Tensor> state;
    for (const auto& p : model.module->parameters()) state.push_back(p);
    for (const auto& b : model.module->buffers()) state.push_back(b);
    group->broadcast(state);
  }
  copy_weights(ema, model);
}

// train.init: the checkpoint (file or run folder) or exported bundle to fine-tune, which must hold
// the architecture the config builds.
std::unique_ptr<PlanModel> starting_weights(const TrainLayerConfig& c, const ModelSpec& spec) {
  if (c.train.init.empty()) return nullptr;
  std::unique_ptr<PlanModel> start;
  try {
    start = std::make_unique<PlanModel>(load_model(c.train.init, spec.family));
  } catch (const std::runtime_error& e) {
    throw ConfigError(c.source + ": key 'train.init': " + e.what());
  }
  if (!(start->spec == spec))
    throw ConfigError(c.source + ": key 'train.init': '" + c.train.init + "' has architecture " +
                      start->spec.to_json() + ", the config builds " + spec.to_json());
  spdlog::info("train: starting from the weights of {}", c.train.init);
  return start;
}

// --resume: checks that the checkpoint is this run's (architecture, config, data) and loads it;
// returns what it stores (its step, the losses since its last metrics line). The metrics past that
// step are dropped (by the writer).
CheckpointMeta resume_run(const TrainLayerConfig& c, const std::string& ckpt, const CheckpointMeta& meta, PlanModel& model,
                        PlanModel& ema, torch::optim::Optimizer& optimizer, const DistributedEnv& dist,
                        const std::string& metrics_path) {
  const CheckpointMeta old = read_checkpoint_meta(ckpt);
  if (!(old.spec == meta.spec))
    throw ConfigError("--resume: checkpoint '" + ckpt + "' has architecture " + old.spec.to_json() +
                      ", the config builds " + meta.spec.to_json());
  check_resume_config(ckpt, old.config_json, c);
  if (dataset_identity(old.dataset_json) != dataset_identity(meta.dataset_json))
    throw ConfigError("--resume: checkpoint '" + ckpt + "' was trained on " + old.dataset_json + ", not on " +
                      meta.dataset_json);
  load_checkpoint(ckpt, meta.spec.family, model, &ema, &optimizer);
  if (dist.rank == 0) truncate_metrics(metrics_path, old.step);
  spdlog::info("resumed {} at step {}", ckpt, old.step);
  if (old.world != dist.world)
    spdlog::info("resume: the run was trained by {} process(es), it continues on {} with the same global batch {}",
                 old.world, dist.world, c.train.batch);
  return old;
}

// The validation loss of the EMA model on a fixed, seeded subset of the validation windows with
// fixed noise, so that losses are comparable across steps; -1 without validation windows.
class Validator {
 public:
  // With group > 1 the subset is of whole runs of `group` windows, at least one, and batches keep them whole.
  Validator(const TrainLayerConfig& c, std::shared_ptr<const WindowIndex> windows, std::uint64_t seed, torch::Device device,
            std::size_t group)
      : windows_(std::move(windows)), seed_(seed), batch_(static_cast<std::size_t>(c.train.batch)), device_(device) {
    std::vector<std::size_t> groups(windows_->size() / group);
    std::iota(groups.begin(), groups.end(), 0);
    Rng rng(derive_seed(seed, {kValStream}));
    shuffle(groups, rng);
    const std::size_t kept = std::max<std::size_t>(1, static_cast<std::size_t>(c.train.val_windows) / group);
    if (groups.size() > kept) groups.resize(kept);
    for (const std::size_t g : groups)
      for (std::size_t j = 0; j < group; ++j) subset_.push_back(g * group + j);
  }

  double loss(PlanModel& ema, ModelFamily& family) const {
    if (subset_.empty()) return -1;
    torch::NoGradGuard g;
    ema.module->eval();
    double total = 0;
    std::size_t count = 0;
    for (std::size_t b0 = 0; b0 < subset_.size(); b0 += batch_) {
      const std::size_t b1 = std::min(subset_.size(), b0 + batch_);
      std::vector<std::size_t> idx(subset_.begin() + static_cast<std::ptrdiff_t>(b0), subset_.begin() + static_cast<std::ptrdiff_t>(b1));
      at::Generator gen = at::detail::createCPUGenerator(derive_seed(seed_, {kValStream, b0}));
      const PlanWindow batch = to_device(windows_->batch(idx, family.with_states()), device_);
      total += family.loss(ema, batch, gen).item<double>() * static_cast<double>(idx.size());
      count += idx.size();
    }
    ema.module->train();
    return total / static_cast<double>(count);
  }

 private:
  std::shared_ptr<const WindowIndex> windows_;
  std::uint64_t seed_;
  std::size_t batch_;
  torch::Device device_;
  std::vector<std::size_t> subset_;
};

// The training-loss average, throughput and all-reduce time between two lines of metrics.jsonl.
struct MetricsWindow {
  double loss_sum = 0, allreduce_s = 0;
  int loss_count = 0;
  std::int64_t samples = 0;
  std::chrono::steady_clock::time_point since = std::chrono::steady_clock::now();

  double train_loss() const { return loss_sum / std::max(1, loss_count); }
  nlohmann::ordered_json line(std::int64_t step, double val_loss, double lr, const DistributedEnv& dist, bool parallel,
                              int global_batch) const {
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
    nlohmann::ordered_json j;
    j["step"] = step;
    j["train_loss"] = train_loss();
    j["val_loss"] = val_loss >= 0 ? nlohmann::json(val_loss) : nlohmann::json(nullptr);
    j["lr"] = lr;
    j["samples_per_s"] = dt > 0 ? static_cast<double>(samples) / dt : 0.0;
    if (parallel) {
      j["world"] = dist.world;
      j["allreduce_ms_per_step"] = 1e3 * allreduce_s / std::max<std::int64_t>(1, samples / global_batch);
    }
    return j;
  }
  void reset() { *this = MetricsWindow{}; }
};

TrainSummary start_summary(const std::string& ckpt, std::int64_t step, const PlanModel& model, const TrainingData& data) {
  TrainSummary summary;
  summary.checkpoint = ckpt;
  summary.start_step = step;
  summary.parameters = parameter_count(model);
  summary.flops_per_sample = forward_flops_per_sample(model);
  summary.train_windows = static_cast<std::int64_t>(data.train->size());
  summary.val_windows = static_cast<std::int64_t>(data.val->size());
  return summary;
}

// This rank's part of step k's global batch, which depends only on the seed and k.
PlanWindow rank_batch(BatchOrder& order, std::int64_t step, int global_batch, bool parallel, const DistributedEnv& dist,
                      const WindowIndex& windows, const ModelFamily& family, torch::Device device) {
  std::vector<std::size_t> indices = order.batch(step, global_batch);
  const std::int64_t local_batch = global_batch / dist.world, local_offset = local_batch * dist.rank;
  if (parallel) indices = std::vector<std::size_t>(indices.begin() + local_offset, indices.begin() + local_offset + local_batch);
  PlanWindow batch = to_device(windows.batch(indices, family.with_states()), device);
  if (parallel) batch.slice = BatchSlice{local_offset, global_batch};
  return batch;
}

}  // namespace

TrainSummary train_model(const TrainLayerConfig& c, const TrainOptions& o) {
  const std::filesystem::path out(c.train.out);
  const std::string ckpt = (out / "checkpoint.pt").string(), metrics_path = (out / "metrics.jsonl").string();
  check_run_folder(c, o, ckpt);
  set_compute_threads(c.resolved_threads());
  const DistributedEnv dist = DistributedEnv::from_environment();
  const torch::Device device = resolve_device(c.device);
  const std::unique_ptr<ProcessGroup> group = join_group(c, dist, device);
  const bool writer = dist.rank == 0;  // only rank 0 writes checkpoints, metrics and configs
  const auto seed = static_cast<std::uint64_t>(c.seed);
  const WindowOptions wopt = window_options(c, seed);
  const std::size_t variants = batch_group(c);  // checked before the search targets take their minutes
  if (variants > 1 && (c.train.batch / dist.world) % static_cast<int>(variants) != 0)
    throw ConfigError(c.source + ": key 'train.batch': " + std::to_string(c.train.batch / dist.world) +
                      " windows per process (" + std::to_string(dist.world) + " process(es)) is not a multiple of " +
                      "1 + train.target_alternatives = " + std::to_string(variants) +
                      " (the listwise loss takes each window's variants together)");
  TrainingData data = open_training_data(c, wopt, seed);
  const EpisodeFileInfo& info = data.file->info();

  const ModelSpec spec = spec_from_config(c, info.shape.rows, info.shape.cols, info.sigma);
  cut_windows(data, c, wopt);
  torch::manual_seed(derive_seed(seed, {kInitStream}));  // initial weights depend on the seed alone
  PlanModel model = make_model(spec), ema = make_model(spec);
  auto family = make_family(c);
  const std::unique_ptr<PlanModel> start = o.resume ? nullptr : starting_weights(c, spec);
  init_models(model, ema, *family, *data.train, group.get(), device, start.get());
  torch::optim::AdamW optimizer = make_optimizer(*family, model, c.train);
  CheckpointMeta meta{spec, c.to_json(), dataset_json(c, *data.file), 0, dist.world, {}};

  if (writer) make_dirs(c.train.out);
  std::int64_t step = 0;
  MetricsWindow window;
  if (o.resume) {
    const CheckpointMeta resumed = resume_run(c, ckpt, meta, model, ema, optimizer, dist, metrics_path);
    step = resumed.step;
    window.loss_sum = resumed.window_loss_sum;
    window.loss_count = static_cast<int>(resumed.window_loss_count);
  } else if (writer && std::filesystem::exists(metrics_path)) {
    std::filesystem::remove(metrics_path);
  }
  if (writer) {
    write_file_atomic((out / "config.yaml").string(), c.to_yaml());
    write_file_atomic((out / "config.json").string(), c.to_json() + "\n");
  }

  TrainSummary summary = start_summary(ckpt, step, model, data);
  const Validator validator(c, data.val, seed, device, variants);

  if (data.train->size() > 0) {  // a lower bound of a step's memory: the batch's tensors, and as much again for their gradients
    const PlanWindow one = data.train->window(0, family->with_states());
    double bytes = 0;
    for (const auto* t : {&one.state, &one.plan, &one.rewards, &one.ret, &one.distance, &one.first_leg, &one.position,
                          &one.actions, &one.states})
      if (t->defined()) bytes += static_cast<double>(t->nbytes());
    check_memory(2.0 * bytes * c.train.batch / dist.world,
                 "a training batch of train.batch = " + std::to_string(c.train.batch) + " windows", "a smaller train.batch");
  }
  BatchOrder order(data.train->size(), seed, variants);
  const std::int64_t end = o.stop_after >= 0 ? std::min<std::int64_t>(o.stop_after, c.train.steps) : c.train.steps;
  Progress progress("train " + spec.family, std::max<std::int64_t>(0, end - step), "steps");
  std::ofstream metrics;
  if (writer) metrics.open(metrics_path, std::ios::app);
  const ModelFamily::GradientSync sync = [&](torch::optim::Optimizer& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    average_gradients(group.get(), opt);
    window.allreduce_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const auto t_start = std::chrono::steady_clock::now();
  model.module->train();
  while (step < end) {
    const double lr = learning_rate(c.train, step);
    for (auto& g : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
    const PlanWindow batch = rank_batch(order, step, c.train.batch, group != nullptr, dist, *data.train, *family, device);
    at::Generator gen = at::detail::createCPUGenerator(derive_seed(seed, {kNoiseStream, static_cast<std::uint64_t>(step)}));
    const torch::Tensor loss =
        group ? family->train_step(model, batch, gen, optimizer, c.train.grad_clip, sync)
              : family->train_step(model, batch, gen, optimizer, c.train.grad_clip);
    ema_update(ema, model, ema_decay(c.train, step));
    ++step;
    window.loss_sum += group ? group->average(loss.item<double>()) : loss.item<double>();
    ++window.loss_count;
    window.samples += c.train.batch;
    if (o.progress) progress.advance();
    const bool last = step == end;
    // Metrics lines follow the schedule of train.steps: a run stopped early (--stop-after) writes
    // none off it, and its checkpoint keeps the losses since the last line, so that the resumed run
    // logs what an uninterrupted one does.
    const bool finished = step == c.train.steps;
    const bool do_val = step % c.train.val_every == 0 || finished;
    if (step % c.train.log_every == 0 || do_val) {
      const double vl = do_val && writer ? validator.loss(ema, *family) : -1;
      if (writer) metrics << window.line(step, vl, lr, dist, group != nullptr, c.train.batch).dump() << "\n" << std::flush;
      summary.train_loss = window.train_loss();
      if (vl >= 0) summary.val_loss = vl;
      spdlog::debug("step {} train {:.5f} val {} lr {:.2e}", step, summary.train_loss, vl, lr);
      window.reset();
    }
    if (step % c.train.checkpoint_every == 0 || last) {
      meta.step = step;
      meta.window_loss_sum = window.loss_sum;
      meta.window_loss_count = window.loss_count;
      if (writer) save_checkpoint(ckpt, meta, model, ema, optimizer);
      if (group) group->barrier();  // the others wait until the checkpoint is in place
    }
  }
  progress.finish();
  if (window.loss_count > 0) summary.train_loss = window.train_loss();  // stopped between two lines
  summary.steps = step;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  summary.samples_per_s =
      summary.seconds > 0 ? static_cast<double>((step - summary.start_step) * c.train.batch) / summary.seconds : 0;
  return summary;
}

}  // namespace cdas
