// Writing checkpoints (read by models/checkpoint.h): written atomically, so a killed run leaves
// the previous checkpoint in place.
#pragma once

#include <torch/torch.h>

#include <string>

#include "models/checkpoint.h"

namespace cdas {

void save_checkpoint(const std::string& path, const CheckpointMeta& meta, const PlanModel& model, const PlanModel& ema,
                     torch::optim::Optimizer& optimizer);

}  // namespace cdas
