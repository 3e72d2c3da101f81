// Summary statistics of repeated measurements (core/stats.h).
#include <gtest/gtest.h>

#include <cmath>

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
