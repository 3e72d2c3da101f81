// A tiny 1x16 episode file and a training config on it, in a temporary folder (removed after).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "config/config.h"
#include "datasets/generate.h"
#include "sim/policy.h"
#include "models/checkpoint.h"
#include "trainers/trainer.h"
#include "policies/builtin.h"

namespace cdas::test_util {

namespace fs = std::filesystem;

// The validation losses a training run wrote to its metrics.jsonl, in order (null ones skipped).
inline std::vector<double> val_losses(const std::string& metrics) {
  std::vector<double> out;
  std::ifstream in(metrics);
  for (std::string line; std::getline(in, line);) {
    const auto p = line.find("\"val_loss\":");
    if (p == std::string::npos || line.compare(p + 11, 4, "null") == 0) continue;
    out.push_back(std::stod(line.substr(p + 11)));
  }
  return out;
}

struct TinyRun {
  fs::path dir;
  Config config;
  TinyRun(const std::string& name, const std::string& family) {
    dir = fs::temp_directory_path() / ("cdas_train_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    config = parse_config("grid: {rows: 1, cols: 16}\n", "t");
    config.data.episodes = 60;
    config.data.steps = 10;
    config.data.label_samples = 8;
    config.data.out = (dir / "d.h5").string();
    config.threads = 1;
    PolicyRegistry r;
    register_search_policies(r);
    GenerateOptions g;
    g.progress = false;
    generate_episodes(config, r, g);
    config.windows.horizon = 4;
    config.windows.val_fraction = 0.2;
    config.diffusion.steps = 16;
    config.model.unet.width = 8;
    config.model.unet.time_dim = 8;
    config.model.unet.state_dim = 8;
    config.model.unet.groups = 4;
    config.model.gat.dim = 8;
    config.model.gat.heads = 2;
    config.train.model = family;
    config.train.data = config.data.out;
    config.train.out = (dir / "run").string();
    config.train.steps = 60;
    config.train.batch = 16;
    config.train.lr = 3e-3;
    config.train.warmup = 5;
    config.train.val_every = 20;
    config.train.log_every = 10;
    config.train.checkpoint_every = 1000;
    config.train.ema_decay = 0.9;
  }
  ~TinyRun() { fs::remove_all(dir); }
  // Trains `config` without progress output; the validation losses it logged, in order.
  std::vector<double> train_for_val_losses() const {
    TrainOptions o;
    o.progress = false;
    train_model(config, o);
    return val_losses(config.train.out + "/metrics.jsonl");
  }
};

// A tiny IQL setting on the same episodes: transitions (H = 2), one hidden layer of 16, no
// clipping, EMA = the weights.
inline void make_tiny_iql(Config& c) {
  c.windows.horizon = 2;
  c.iql.hidden = {16};
  c.train.grad_clip = 0;
  c.train.ema_decay = 0;
}

// Trains `steps` steps in one go, then `stop` steps, stops and resumes to `steps`, and expects the
// two runs' parameters to be bitwise equal.
// The lines of a metrics.jsonl without their timings (samples_per_s, allreduce_ms_per_step).
inline std::vector<std::string> logged_metrics(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    j.erase("samples_per_s");
    j.erase("allreduce_ms_per_step");
    out.push_back(j.dump());
  }
  return out;
}

// A run stopped at `stop` and resumed ends with the weights and logs the metrics (losses, learning
// rates) of the run that was not interrupted.
inline void expect_resume_equals_uninterrupted(TinyRun& run, const std::string& family, int steps, int stop) {
  run.config.train.steps = steps;
  TrainOptions o;
  o.progress = false;
  train_model(run.config, o);
  const PlanModel whole = load_model(run.config.train.out, family);
  const std::vector<std::string> whole_metrics = logged_metrics(run.config.train.out + "/metrics.jsonl");
  TrainOptions first = o;
  first.stop_after = stop;
  first.overwrite = true;  // the same train.out as the whole run
  EXPECT_EQ(train_model(run.config, first).steps, stop);
  TrainOptions rest = o;
  rest.resume = true;
  const TrainSummary s = train_model(run.config, rest);
  EXPECT_EQ(s.start_step, stop);
  EXPECT_EQ(s.steps, steps);
  const PlanModel resumed = load_model(run.config.train.out, family);
  auto pw = whole.module->named_parameters(true), pr = resumed.module->named_parameters(true);
  ASSERT_EQ(pw.size(), pr.size());
  for (const auto& p : pw) EXPECT_TRUE(torch::equal(p.value(), pr[p.key()])) << "parameter " << p.key();
  EXPECT_EQ(logged_metrics(run.config.train.out + "/metrics.jsonl"), whole_metrics);
}

}  // namespace cdas::test_util
