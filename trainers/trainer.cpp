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
#include "core/progress.h"
#include "core/rng.h"
#include "datasets/windows.h"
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

constexpr std::uint64_t kBatchStream = 0xBA7C4, kNoiseStream = 0x4015E, kValStream = 0x7A1, kInitStream = 0x1417;

std::string fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

PlanWindow to_device(PlanWindow b, torch::Device d) {
  for (torch::Tensor* t : {&b.state, &b.plan, &b.rewards, &b.ret, &b.distance, &b.first_leg, &b.position, &b.actions})
    *t = t->to(d);
  if (b.states.defined()) b.states = b.states.to(d);
  return b;
}

// The windows of step k: positions [k*B, (k+1)*B) of the endless sequence of seeded epoch
// permutations, so a resumed run sees the batches an uninterrupted one would.
class BatchOrder {
 public:
  BatchOrder(std::size_t size, std::uint64_t seed) : size_(size), seed_(seed) {}
  std::vector<std::size_t> batch(std::int64_t step, int B) {
    std::vector<std::size_t> out;
    for (std::int64_t pos = step * B; pos < (step + 1) * B; ++pos) {
      const std::int64_t epoch = pos / static_cast<std::int64_t>(size_);
      if (epoch != epoch_) shuffle(epoch);
      out.push_back(perm_[static_cast<std::size_t>(pos % static_cast<std::int64_t>(size_))]);
    }
    return out;
  }

 private:
  void shuffle(std::int64_t epoch) {
    perm_.resize(size_);
    std::iota(perm_.begin(), perm_.end(), 0);
    Rng rng(derive_seed(seed_, {kBatchStream, static_cast<std::uint64_t>(epoch)}));
    for (std::size_t i = size_ - 1; i > 0; --i) std::swap(perm_[i], perm_[rng.below(i + 1)]);
    epoch_ = epoch;
  }
  std::size_t size_;
  std::uint64_t seed_;
  std::int64_t epoch_ = -1;
  std::vector<std::size_t> perm_;
};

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

// --resume continues the same run: the keys that shape the batches, the schedule and the
// optimiser must be those the checkpoint was trained with.
void check_resume_config(const std::string& ckpt, const std::string& old_json, const TrainLayerConfig& c) {
  const auto old = nlohmann::json::parse(old_json, nullptr, false);
  const auto now = nlohmann::json::parse(c.to_json());
  if (old.is_discarded()) throw ConfigError("--resume: checkpoint '" + ckpt + "' holds no readable config");
  std::string changed;
  auto compare = [&](const std::string& section, const std::string& key) {
    const auto& a = section.empty() ? old.value(key, nlohmann::json()) : old.value(section, nlohmann::json::object()).value(key, nlohmann::json());
    const auto& b = section.empty() ? now.value(key, nlohmann::json()) : now.value(section, nlohmann::json::object()).value(key, nlohmann::json());
    if (a != b) changed += std::string(changed.empty() ? "" : ", ") + (section.empty() ? key : section + "." + key) + " " + a.dump() + " -> " + b.dump();
  };
  compare("", "seed");
  for (const char* key : {"model", "steps", "batch", "lr", "weight_decay", "warmup", "lr_min_ratio", "grad_clip",
                          "ema_decay", "beta1", "beta2", "noise_return", "val_windows"})
    compare("train", key);
  for (const char* key : {"horizon", "gamma", "val_fraction"}) compare("windows", key);
  if (!changed.empty())
    throw ConfigError("--resume: the config differs from the one checkpoint '" + ckpt + "' was trained with (" +
                      changed + "); resume with the same keys, or start again with --overwrite");
}

}  // namespace

TrainSummary train_model(const TrainLayerConfig& c, const TrainOptions& o) {
  {
    const std::string ckpt = (std::filesystem::path(c.train.out) / "checkpoint.pt").string();
    if (!o.resume && !o.overwrite && std::filesystem::exists(ckpt))
      throw ConfigError(c.source + ": key 'train.out': '" + c.train.out +
                        "' already holds a checkpoint; pass --resume to continue it or --overwrite to start again");
    if (o.resume && !std::filesystem::exists(ckpt))
      throw ConfigError("--resume: no checkpoint '" + ckpt + "' to continue (key 'train.out')");
  }
  set_compute_threads(c.resolved_threads());
  const DistributedEnv dist = DistributedEnv::from_environment();
  std::unique_ptr<ProcessGroup> group;
  if (dist.world > 1) {
    if (c.train.batch % dist.world != 0)
      throw ConfigError(c.source + ": key 'train.batch': " + std::to_string(c.train.batch) +
                        " is the global batch and must divide into WORLD_SIZE = " + std::to_string(dist.world) + " equal parts");
  }
  const torch::Device device = resolve_device(c.device);
  if (dist.world > 1) {
    group = std::make_unique<ProcessGroup>(dist, c.train.dist_timeout_s, device);
    spdlog::info("train: {} ({}, {}), global batch {} = {} x {}", dist.where(), dist.launcher,
                 device.is_cuda() && ProcessGroup::nccl_available() ? "nccl" : "gloo", c.train.batch, dist.world,
                 c.train.batch / dist.world);
  }
  const bool writer = dist.rank == 0;  // only rank 0 writes checkpoints, metrics and configs
  const auto seed = static_cast<std::uint64_t>(c.seed);
  auto file = std::make_shared<const EpisodeFile>(EpisodeFile::open(c.train.data));
  const EpisodeFileInfo& info = file->info();
  const EpisodeSplit split = split_episodes(file->episodes(), c.windows.val_fraction, seed);
  const WindowOptions wopt{c.windows.horizon, c.windows.gamma};
  auto train_windows = std::make_shared<const WindowIndex>(file, split.train, wopt);
  auto val_windows = std::make_shared<const WindowIndex>(file, split.val, wopt);
  if (train_windows->size() == 0) throw ConfigError(c.source + ": key 'train.data': no training windows in '" + c.train.data + "'");

  const ModelSpec spec = spec_from_config(c, info.shape.rows, info.shape.cols, info.sigma);
  torch::manual_seed(derive_seed(seed, {kInitStream}));  // initial weights depend on the seed alone
  PlanModel model = make_model(spec), ema = make_model(spec);
  auto family = make_family(c);
  model.module->to(device);
  ema.module->to(device);
  // Rebind the normalisation handles after the move.
  if (model.target_mean.defined()) {
    model.target_mean = model.module->named_buffers(true)["target_mean"];
    model.target_std = model.module->named_buffers(true)["target_std"];
    ema.target_mean = ema.module->named_buffers(true)["target_mean"];
    ema.target_std = ema.module->named_buffers(true)["target_std"];
  }
  family->fit_targets(model, *train_windows);
  if (group) {  // every rank starts from rank 0's weights (and normalisation buffers)
    std::vector<torch::Tensor> state;
    for (const auto& p : model.module->parameters()) state.push_back(p);
    for (const auto& b : model.module->buffers()) state.push_back(b);
    group->broadcast(state);
  }
  copy_weights(ema, model);

  torch::optim::AdamW optimizer(family->param_groups(model), torch::optim::AdamWOptions(c.train.lr)
                                                                 .weight_decay(c.train.weight_decay)
                                                                 .betas({c.train.beta1, c.train.beta2}));

  nlohmann::ordered_json dataset;
  dataset["path"] = c.train.data;
  dataset["episodes"] = file->episodes();
  dataset["steps"] = info.shape.steps;
  dataset["seed"] = info.seed;
  dataset["config_hash"] = fnv1a(info.config_yaml);
  CheckpointMeta meta{spec, c.to_json(), dataset.dump(), 0, dist.world};

  if (writer) make_dirs(c.train.out);
  const std::string ckpt = (std::filesystem::path(c.train.out) / "checkpoint.pt").string();
  const std::string metrics_path = (std::filesystem::path(c.train.out) / "metrics.jsonl").string();
  std::int64_t step = 0;
  if (o.resume) {
    const CheckpointMeta old = read_checkpoint_meta(ckpt);
    if (!(old.spec == spec))
      throw ConfigError("--resume: checkpoint '" + ckpt + "' has architecture " + old.spec.to_json() +
                        ", the config builds " + spec.to_json());
    check_resume_config(ckpt, old.config_json, c);
    if (dataset_identity(old.dataset_json) != dataset_identity(meta.dataset_json))
      throw ConfigError("--resume: checkpoint '" + ckpt + "' was trained on " + old.dataset_json + ", not on " +
                        meta.dataset_json);
    load_checkpoint(ckpt, spec.family, model, &ema, &optimizer);
    step = old.step;
    const std::int64_t old_world = old.world;
    if (writer) truncate_metrics(metrics_path, step);
    spdlog::info("resumed {} at step {}", ckpt, step);
    if (old_world != dist.world)
      spdlog::info("resume: the run was trained by {} process(es), it continues on {} with the same global batch {}",
                   old_world, dist.world, c.train.batch);
  } else if (writer && std::filesystem::exists(metrics_path)) {
    std::filesystem::remove(metrics_path);
  }
  if (writer) {
    write_file_atomic((std::filesystem::path(c.train.out) / "config.yaml").string(), c.to_yaml());
    write_file_atomic((std::filesystem::path(c.train.out) / "config.json").string(), c.to_json() + "\n");
  }

  TrainSummary summary;
  summary.checkpoint = ckpt;
  summary.start_step = step;
  summary.parameters = 0;
  for (const auto& p : model.module->parameters()) summary.parameters += p.numel();
  summary.flops_per_sample = forward_flops_per_sample(model);
  summary.train_windows = static_cast<std::int64_t>(train_windows->size());
  summary.val_windows = static_cast<std::int64_t>(val_windows->size());

  // A fixed, seeded validation subset with fixed noise: losses are comparable across steps.
  std::vector<std::size_t> val_subset(val_windows->size());
  std::iota(val_subset.begin(), val_subset.end(), 0);
  {
    Rng rng(derive_seed(seed, {kValStream}));
    for (std::size_t i = val_subset.size(); i > 1; --i) std::swap(val_subset[i - 1], val_subset[rng.below(i)]);
    if (val_subset.size() > static_cast<std::size_t>(c.train.val_windows)) val_subset.resize(static_cast<std::size_t>(c.train.val_windows));
  }
  auto validate = [&]() -> double {
    if (val_subset.empty()) return -1;
    torch::NoGradGuard g;
    ema.module->eval();
    double total = 0;
    std::size_t count = 0;
    for (std::size_t b0 = 0; b0 < val_subset.size(); b0 += static_cast<std::size_t>(c.train.batch)) {
      const std::size_t b1 = std::min(val_subset.size(), b0 + static_cast<std::size_t>(c.train.batch));
      std::vector<std::size_t> idx(val_subset.begin() + static_cast<std::ptrdiff_t>(b0), val_subset.begin() + static_cast<std::ptrdiff_t>(b1));
      at::Generator gen = at::detail::createCPUGenerator(derive_seed(seed, {kValStream, b0}));
      const PlanWindow batch = to_device(val_windows->batch(idx, family->with_states()), device);
      total += family->loss(ema, batch, gen).item<double>() * static_cast<double>(idx.size());
      count += idx.size();
    }
    ema.module->train();
    return total / static_cast<double>(count);
  };

  BatchOrder order(train_windows->size(), seed);
  const std::int64_t end = o.stop_after >= 0 ? std::min<std::int64_t>(o.stop_after, c.train.steps) : c.train.steps;
  Progress progress("train " + spec.family, std::max<std::int64_t>(0, end - step), "steps");
  std::ofstream metrics;
  if (writer) metrics.open(metrics_path, std::ios::app);
  double allreduce_s = 0;  // time in the gradient all-reduce since the last log line
  const ModelFamily::GradientSync sync = [&](torch::optim::Optimizer& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    average_gradients(group.get(), opt);
    allreduce_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const std::int64_t local_batch = c.train.batch / dist.world, local_offset = local_batch * dist.rank;
  double loss_sum = 0;
  int loss_count = 0;
  auto t_start = std::chrono::steady_clock::now(), t_log = t_start;
  std::int64_t samples_since_log = 0;
  model.module->train();
  while (step < end) {
    const double lr = learning_rate(c.train, step);
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
    // The global batch of step k depends only on the seed and k; each rank takes its part.
    std::vector<std::size_t> indices = order.batch(step, c.train.batch);
    if (group)
      indices = std::vector<std::size_t>(indices.begin() + local_offset, indices.begin() + local_offset + local_batch);
    PlanWindow batch = to_device(train_windows->batch(indices, family->with_states()), device);
    if (group) batch.slice = BatchSlice{local_offset, c.train.batch};
    at::Generator gen = at::detail::createCPUGenerator(derive_seed(seed, {kNoiseStream, static_cast<std::uint64_t>(step)}));
    const torch::Tensor loss =
        group ? family->train_step(model, batch, gen, optimizer, c.train.grad_clip, sync)
              : family->train_step(model, batch, gen, optimizer, c.train.grad_clip);
    ema_update(ema, model, ema_decay(c.train, step));
    ++step;
    loss_sum += group ? group->average(loss.item<double>()) : loss.item<double>();
    ++loss_count;
    samples_since_log += c.train.batch;
    if (o.progress) progress.advance();
    const bool last = step == end;
    const bool do_val = step % c.train.val_every == 0 || last;
    if (step % c.train.log_every == 0 || do_val || last) {
      const auto now = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(now - t_log).count();
      nlohmann::ordered_json line;
      line["step"] = step;
      line["train_loss"] = loss_sum / std::max(1, loss_count);
      const double vl = do_val && writer ? validate() : -1;
      line["val_loss"] = vl >= 0 ? nlohmann::json(vl) : nlohmann::json(nullptr);
      line["lr"] = lr;
      line["samples_per_s"] = dt > 0 ? static_cast<double>(samples_since_log) / dt : 0.0;
      if (group) {
        line["world"] = dist.world;
        line["allreduce_ms_per_step"] = 1e3 * allreduce_s / std::max<std::int64_t>(1, samples_since_log / c.train.batch);
        allreduce_s = 0;
      }
      if (writer) metrics << line.dump() << "\n" << std::flush;
      summary.train_loss = loss_sum / std::max(1, loss_count);
      if (vl >= 0) summary.val_loss = vl;
      spdlog::debug("step {} train {:.5f} val {} lr {:.2e}", step, summary.train_loss, vl, lr);
      loss_sum = 0;
      loss_count = 0;
      samples_since_log = 0;
      t_log = std::chrono::steady_clock::now();
    }
    if (step % c.train.checkpoint_every == 0 || last) {
      meta.step = step;
      if (writer) save_checkpoint(ckpt, meta, model, ema, optimizer);
      if (group) group->barrier();  // the others wait until the checkpoint is in place
    }
  }
  progress.finish();
  summary.steps = step;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  summary.samples_per_s =
      summary.seconds > 0 ? static_cast<double>((step - summary.start_step) * c.train.batch) / summary.seconds : 0;
  return summary;
}

}  // namespace cdas
