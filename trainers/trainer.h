// `cdas train`: one loop for every model family. AdamW with explicit weight decay, linear
// warm-up then cosine decay, gradient clipping, EMA weights, seeded shuffling (the batch at step
// k depends only on the seed and k, and so does its noise), a validation split by episode,
// metrics.jsonl, a progress bar, and atomic checkpoints that resume exactly.
#pragma once

#include <cstdint>
#include <string>

#include "trainers/train_config.h"

namespace cdas {

struct TrainOptions {
  bool resume = false;
  bool overwrite = false;        // start again over an existing checkpoint in train.out
  std::int64_t stop_after = -1;  // stop (with a checkpoint) at this step without changing the schedule
  bool progress = true;
};

struct TrainSummary {
  std::string checkpoint;
  std::int64_t start_step = 0, steps = 0;
  double seconds = 0, samples_per_s = 0;
  double train_loss = 0, val_loss = -1;  // val_loss -1 when there is no validation split
  std::int64_t parameters = 0;
  double flops_per_sample = 0;
  std::int64_t train_windows = 0, val_windows = 0;
};

TrainSummary train_model(const TrainLayerConfig& config, const TrainOptions& options = {});

// Learning rate at a step: linear warm-up, then cosine decay to lr * lr_min_ratio at train.steps.
double learning_rate(const TrainConfig& t, std::int64_t step);

// --resume continues the same run: the keys that shape the batches, the schedule and the optimiser
// must be those in `old_json`, the config the checkpoint `ckpt` was trained with; a ConfigError names
// each that differs. A key old_json lacks (written before the key existed) counts as its default.
void check_resume_config(const std::string& ckpt, const std::string& old_json, const TrainLayerConfig& c);

}  // namespace cdas
