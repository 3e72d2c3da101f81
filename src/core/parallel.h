// One shared work-sharing loop for the trial-level parallelism of evaluate and generate.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace cdas {

// Calls body(i, state) for every i in [begin, end) on up to `threads` threads (the caller's among
// them), each taking the next index in turn, with one State per thread made by make_state() on that
// thread (working memory that its bodies reuse). The first exception stops the hand-out of new
// indices and is rethrown once every thread has returned. The order of calls is not defined: bodies
// write only to their own index's slot.
template <class MakeState, class Body>
void parallel_for_each_with(std::int64_t begin, std::int64_t end, int threads, const MakeState& make_state,
                            const Body& body) {
  if (end <= begin) return;
  std::atomic<std::int64_t> next{begin};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    try {
      auto state = make_state();
      for (std::int64_t i = next++; i < end && !failed.load(); i = next++) body(i, state);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      failed = true;
    }
  };
  const std::int64_t workers = std::max<std::int64_t>(1, std::min<std::int64_t>(threads, end - begin));
  std::vector<std::thread> pool;
  for (std::int64_t t = 1; t < workers; ++t) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error& e) {  // the system's thread limit: stop, and say so
      failed = true;
      for (auto& started : pool) started.join();
      throw std::runtime_error("cannot start worker thread " + std::to_string(t + 1) + " of " +
                               std::to_string(workers) + " (" + e.what() + "); use fewer threads");
    }
  }
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

// parallel_for_each_with without per-thread state: body(i).
inline void parallel_for(std::int64_t begin, std::int64_t end, int threads,
                         const std::function<void(std::int64_t)>& body) {
  parallel_for_each_with(begin, end, threads, [] { return 0; }, [&](std::int64_t i, int&) { body(i); });
}

}  // namespace cdas
