// Summary statistics of repeated measurements (core/stats.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

#include "core/limits.h"
#include "core/stats.h"

using namespace cdas;

TEST(Stats, SummaryStatisticsAgainstClosedForms) {
  const auto s = summarize({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-12);  // sample standard deviation
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(summarize({7.0}).stddev, 0.0);
}

// The bench's peak-memory column: a touched allocation raises the peak by its size, and the
// reset brings it back once the memory is freed.
TEST(Limits, PeakMemoryFollowsAnAllocationAndItsReset) {
  if (cdas::peak_memory_mb() < 0) GTEST_SKIP() << "no /proc/self/status";
  if (!std::ofstream("/proc/self/clear_refs")) GTEST_SKIP() << "/proc/self/clear_refs is not writable here";
  cdas::reset_peak_memory();
  const double base = cdas::peak_memory_mb();
  {
    std::vector<char> block(256u << 20);
    std::memset(block.data(), 1, block.size());
    EXPECT_GE(cdas::peak_memory_mb(), base + 200) << "base " << base;
  }
  cdas::reset_peak_memory();
  EXPECT_LT(cdas::peak_memory_mb(), base + 100) << "base " << base;
}
