// Reading checkpoints: one file, checkpoints/<run>/checkpoint.pt (written by trainers/checkpoint.h),
// holding the model architecture (JSON), the weights, the EMA weights, the optimiser state, the
// step, the resolved config (JSON) and the identity of the training dataset. Loading checks the
// family and every parameter's shape and names what does not match. Everything that runs a
// trained model loads it from here; only the trainers write checkpoints.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>

#include "models/factory.h"

namespace cdas {

inline constexpr const char* kCheckpointFormat = "cdas.checkpoint/1";

struct CheckpointMeta {
  ModelSpec spec;
  std::string config_json;
  std::string dataset_json;
  std::int64_t step = 0;
  std::int64_t world = 1;  // processes of the data-parallel run that wrote it (stored when > 1)
  std::string provenance_json;  // the commit and build that wrote it (core/build_info.h); empty in older checkpoints
  // The training losses since the last metrics line (stored when there are any), so that a resumed
  // run logs the same train_loss as an uninterrupted one.
  double window_loss_sum = 0;
  std::int64_t window_loss_count = 0;
};

CheckpointMeta read_checkpoint_meta(const std::string& path);

// Loads weights into models built from a spec; `expected_family` empty = any. Throws
// std::runtime_error naming the file and the parameter when a family or a shape differs.
void load_checkpoint(const std::string& path, const std::string& expected_family, PlanModel& model, PlanModel* ema,
                     torch::optim::Optimizer* optimizer);

// Rebuilds the model a checkpoint holds and loads its EMA weights, frozen (requires_grad false),
// for sampling and evaluation.
// `path` is a checkpoint file, a run folder holding checkpoint.pt, or an exported bundle folder.
PlanModel load_model(const std::string& path, const std::string& expected_family);

std::string checkpoint_file(const std::string& path_or_dir);

// `cdas export`: the checkpoint's EMA model as an inference bundle (models/bundle.h) at `out`.
void export_bundle(const std::string& checkpoint, const std::string& out);

}  // namespace cdas
