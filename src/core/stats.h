// Summary statistics of repeated measurements (benchmark repetitions, evaluation trials).
#pragma once

#include <vector>

namespace cdas {

struct SampleStats {
  double mean = 0, stddev = 0, min = 0, median = 0;  // stddev: sample (n - 1), 0 when n < 2
  int count = 0;
  double se() const;  // standard error of the mean, stddev / sqrt(n)
};

SampleStats summarize(const std::vector<double>& values);

}  // namespace cdas
