#include "core/limits.h"

#include <atomic>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/config_fields.h"

namespace cdas {

namespace {
std::atomic<std::int64_t> budget_mb{kDefaultMaxMemoryMb};
}

void set_max_memory_mb(std::int64_t mb) { budget_mb = mb; }
std::int64_t max_memory_mb() { return budget_mb; }

void check_memory(double bytes, const std::string& what, const std::string& hint) {
  const double mb = bytes / (1024.0 * 1024.0);
  if (!(mb <= static_cast<double>(budget_mb.load())))
    throw ConfigError(what + " needs about " + std::to_string(static_cast<long long>(std::ceil(mb))) +
                      " MB, over limits.max_memory_mb = " + std::to_string(budget_mb.load()) +
                      (hint.empty() ? std::string() : " (" + hint + ")") +
                      "; raise the limit with --set limits.max_memory_mb=N if the machine has the memory");
}

void reset_peak_memory() {
  std::ofstream f("/proc/self/clear_refs");  // "5" resets VmHWM to the current resident size
  if (f) f << "5";
}

double peak_memory_mb() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream in(line.substr(6));
      double kb = -1;
      in >> kb;
      return kb < 0 ? -1.0 : kb / 1024.0;
    }
  return -1.0;
}

}  // namespace cdas
