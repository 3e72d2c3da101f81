// The model spec `cdas train` builds from a config (train.model, model.*, diffusion.*, iql.*).
#pragma once

#include "models/spec.h"
#include "trainers/train_config.h"

namespace cdas {

// The spec `cdas train` builds for config.train.model on a dataset of this grid and noise.
ModelSpec spec_from_config(const TrainLayerConfig& config, int rows, int cols, double sigma);

}  // namespace cdas
