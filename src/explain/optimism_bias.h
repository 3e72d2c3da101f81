// `cdas explain optimism-bias`: one episode of the `diffuser` policy, recording at every
// decision the joint plan it kept (the belief means it generated for the next H frames and the
// actions it planned) beside what really happened when the actions were executed (the agent's
// belief after each measurement and the actions taken after replanning). Writes
// optimism_bias.json and, with /usr/bin/python3 + matplotlib, optimism_bias.png, like the
// paper's optimism-bias figure.
#pragma once

#include <string>
#include <vector>

#include "config/config.h"

namespace cdas {

struct OptimismBiasOptions {
  int trial = 0;       // which evaluation trial (its scenario and seed) to replay
  int decisions = 4;   // decisions drawn in the figure
  std::string out_dir; // empty = eval.out_dir
};

struct OptimismBiasSummary {
  std::string json, png;  // png empty when no plot was drawn
  int decisions = 0;
  // Over the drawn decisions and frames h >= 1: the generated mean at the true target, the real
  // mean there after the same executed steps, the generated plan's largest mean, the real one.
  double generated_target_mean = 0, real_target_mean = 0, generated_peak = 0, real_peak = 0;
  int frames = 0;
};

OptimismBiasSummary explain_optimism_bias(const Config& config, const OptimismBiasOptions& options,
                                          const std::string& scripts_dir);

}  // namespace cdas
