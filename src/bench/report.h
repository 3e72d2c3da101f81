// Benchmark reports in the manner of llama-bench: timed repetitions summarised as mean +- stddev,
// one row per measured setting, rendered as a markdown table, CSV or JSON, with the machine
// (CPU, cores, libraries) in the header. No LibTorch here: the runners fill the rows.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/stats.h"

namespace cdas {


// Seconds per call of `fn`: `warmup` untimed calls, then `reps` timed repetitions. A repetition
// runs `fn` as many times as it takes to last `min_rep_s` (at least once; found from one extra
// untimed call) and reports the mean; with min_rep_s <= 0 a repetition is one call.
std::vector<double> time_calls(const std::function<void()>& fn, int warmup, int reps, double min_rep_s);

struct BenchReport {
  nlohmann::ordered_json machine;            // cpu, cores, libtorch, blas, build, ...
  std::vector<nlohmann::ordered_json> rows;  // one object per measured setting
  std::vector<nlohmann::ordered_json> profile;  // per-operator rows (cdas bench --profile), a table of their own
  nlohmann::ordered_json config;             // the resolved config of the run (JSON output only)
};

// The CPU model and logical core count from /proc/cpuinfo; the rest is filled by the caller.
nlohmann::ordered_json describe_cpu();

// "md" (a markdown table with the machine above it), "csv" (the machine as '#' comments) or
// "json" ({machine, rows}); the profile rows, when there are any, follow as a second table (md, csv:
// after an empty line) or as "profile" (json). Throws std::invalid_argument for another format.
std::string render_report(const BenchReport& report, const std::string& format);

}  // namespace cdas
