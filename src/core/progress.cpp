#include "core/progress.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace cdas {

namespace {
std::string format_seconds(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  char buf[32];
  const int t = static_cast<int>(s + 0.5);
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%dm%02ds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ds", t);
  return buf;
}
}  // namespace

Progress::Progress(std::string label, std::int64_t total, std::string unit, double log_every_s)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      log_every_s_(log_every_s),
      tty_(::isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::advance(std::int64_t n) {
  const std::int64_t done = done_.fetch_add(n) + n;
  const auto now = (std::chrono::steady_clock::now() - start_).count();
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::duration(now - last_draw_.load())).count();
  const double min_gap = tty_ ? 0.1 : log_every_s_;
  if (since < min_gap && done < total_) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  last_draw_ = now;
  if (done < total_) draw(done, false);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw(done_.load(), true);
}

void Progress::draw(std::int64_t done, bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : -1.0;
  const double frac = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%s [%s] %lld/%lld %3.0f%% %.1f %s/s ETA %s   ", label_.c_str(), bar.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total_), 100.0 * frac, rate, unit_.c_str(),
                 final ? format_seconds(0).c_str() : format_seconds(eta).c_str());
    if (final) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  } else if (!final || elapsed >= log_every_s_) {
    spdlog::info("{}: {}/{} ({:.0f}%) {:.1f} {}/s, {} {}", label_, done, total_, 100.0 * frac, rate, unit_,
                 final ? "done in" : "ETA", final ? format_seconds(elapsed) : format_seconds(eta));
  }
}

}  // namespace cdas
