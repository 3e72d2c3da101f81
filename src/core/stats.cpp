#include "core/stats.h"

#include <algorithm>
#include <cmath>

namespace cdas {

double SampleStats::se() const { return count > 0 ? stddev / std::sqrt(static_cast<double>(count)) : 0.0; }

SampleStats summarize(const std::vector<double>& x) {
  SampleStats s;
  s.count = static_cast<int>(x.size());
  if (x.empty()) return s;
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.stddev = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  const size_t m = sorted.size() / 2;
  s.median = sorted.size() % 2 ? sorted[m] : 0.5 * (sorted[m - 1] + sorted[m]);
  return s;
}

}  // namespace cdas
