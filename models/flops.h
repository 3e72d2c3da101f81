// Forward FLOPs of a built model, counted from its weight shapes (for `cdas bench`'s GFLOP/s).
#pragma once

#include "models/factory.h"

namespace cdas {

// Forward FLOPs per sample: 2 x the multiply-adds of convolutions, linear layers and attention
// products, from the weight shapes and the positions each layer runs at (element-wise operations
// such as GroupNorm and Mish are not counted).
double forward_flops_per_sample(const PlanModel& model);
// The part of forward_flops_per_sample that depends on the belief and the diffusion step only (the
// U-Net's time embedding, state encoder and FiLM projections): computed once per call, not once
// per sample, when those are broadcast along the batch as in the planner.
double shared_condition_flops(const PlanModel& model);
// Trainable and frozen parameters of the model (buffers not counted).
std::int64_t parameter_count(const PlanModel& model);

}  // namespace cdas
