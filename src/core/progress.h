// Progress reporting for long loops: a redrawn bar on stderr when it is a terminal, otherwise a
// plain log line every `log_every_s` seconds (so CI logs stay readable). Thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace cdas {

class Progress {
 public:
  Progress(std::string label, std::int64_t total, std::string unit = "it", double log_every_s = 10.0);
  ~Progress();
  void advance(std::int64_t n = 1);
  void finish();

 private:
  void draw(std::int64_t done, bool final);
  std::string label_;
  std::string unit_;
  std::int64_t total_;
  double log_every_s_;
  bool tty_;
  bool finished_ = false;
  std::atomic<std::int64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  // Read by every worker without the lock (to skip drawing cheaply), so atomic: ticks since start_.
  std::atomic<std::chrono::steady_clock::rep> last_draw_{0};
};

}  // namespace cdas
