// The memory budget (config key limits.max_memory_mb) that work whose size grows with the grid,
// the number of plans or a file's size is checked against before it allocates: a model built from
// a spec, an episode file loaded into memory, a planner's decision.
#pragma once

#include <cstdint>
#include <string>

namespace cdas {

constexpr std::int64_t kDefaultMaxMemoryMb = 8192;

// Process-wide; a command sets it from its config before it starts work.
void set_max_memory_mb(std::int64_t mb);
std::int64_t max_memory_mb();

// Throws ConfigError "<what> needs about N MB, over limits.max_memory_mb = M (<hint>)" when
// `bytes` exceeds the budget. `hint` says which setting makes it smaller.
void check_memory(double bytes, const std::string& what, const std::string& hint = "");

// The process's peak resident memory (Linux VmHWM) in MB since the last reset_peak_memory(), or
// since the start when the kernel refuses the reset; -1 where /proc is not there.
void reset_peak_memory();
double peak_memory_mb();

}  // namespace cdas
