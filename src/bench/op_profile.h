// Where the CPU time of a stretch of LibTorch work goes, by operator: ATen's RecordFunction
// observer on every thread, with each operator's self time (its own time less that of the
// operators it calls). Convolutions are told apart by their input and weight shapes. cdas's own
// fused kernels record themselves (cdas::group_norm_mish, cdas::graph_attention, ...).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cdas {

struct OpTime {
  std::string phase;  // "forward (inference)", "forward (autograd)", "backward" or "forward (no grad)"
  std::string op;     // operator name, shapes appended for convolutions
  int64_t calls = 0;
  double self_s = 0;  // summed over threads
};

// Records from construction to destruction (one at a time in a process).
class OpProfiler {
 public:
  OpProfiler();
  ~OpProfiler();
  OpProfiler(const OpProfiler&) = delete;
  OpProfiler& operator=(const OpProfiler&) = delete;
  // Every (phase, operator) seen so far, by self time, largest first.
  std::vector<OpTime> results() const;
};

}  // namespace cdas
