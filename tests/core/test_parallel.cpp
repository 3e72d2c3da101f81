// The shared work-sharing loop: every index once, one state per thread, the first error rethrown.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "core/parallel.h"

using namespace cdas;

TEST(Parallel, EachIndexRunsOnceWithItsThreadsOwnState) {
  std::vector<int> seen(1000, 0);
  std::atomic<int> states{0};
  struct Counter {
    int bodies = 0;
  };
  parallel_for_each_with(
      0, 1000, 3, [&] { ++states; return Counter{}; },
      [&](std::int64_t i, Counter& c) {
        ++seen[static_cast<size_t>(i)];
        ++c.bodies;
      });
  for (int s : seen) EXPECT_EQ(s, 1);
  EXPECT_GE(states.load(), 1);
  EXPECT_LE(states.load(), 3);
  std::vector<int> once(10, 0);
  parallel_for(0, 10, 4, [&](std::int64_t i) { ++once[static_cast<size_t>(i)]; });
  for (int s : once) EXPECT_EQ(s, 1);
  parallel_for(5, 5, 4, [&](std::int64_t) { FAIL() << "an empty range runs nothing"; });
}

TEST(Parallel, TheFirstErrorIsRethrownAfterEveryThreadReturns) {
  std::atomic<int> running{0};
  EXPECT_THROW(parallel_for_each_with(
                   0, 100, 2, [] { return 0; },
                   [&](std::int64_t i, int&) {
                     ++running;
                     if (i == 7) throw std::runtime_error("index 7");
                     --running;
                   }),
               std::runtime_error);
  EXPECT_LE(running.load(), 1);  // only the failed body did not finish
}
