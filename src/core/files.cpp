#include "core/files.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "core/errors.h"

namespace cdas {
namespace fs = std::filesystem;

void make_dirs(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw std::runtime_error("cannot create directory '" + path + "': " + ec.message());
}

namespace {
bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// Whether `name` is "<prefix><pid>" for a process other than this one that no longer runs.
bool left_by_dead_process(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  const std::string pid = name.substr(prefix.size());
  if (pid.find_first_not_of("0123456789") != std::string::npos) return false;
  const long value = std::strtol(pid.c_str(), nullptr, 10);
  return value != static_cast<long>(::getpid()) && !process_alive(value);
}
}  // namespace

int clean_stale_siblings(const std::string& path) {
  const fs::path target(path);
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string name = target.filename().string();
  std::error_code ec;
  if (name.empty() || !fs::is_directory(parent, ec)) return 0;
  int cleaned = 0;
  std::vector<fs::path> stale_tmp, stale_old;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string other = entry.path().filename().string();
    if (left_by_dead_process(other, name + ".tmp.")) stale_tmp.push_back(entry.path());
    if (left_by_dead_process(other, name + ".old.")) stale_old.push_back(entry.path());
  }
  for (const auto& p : stale_tmp) cleaned += fs::remove_all(p, ec) > 0;
  for (const auto& p : stale_old) {
    if (!fs::exists(target)) {
      fs::rename(p, target, ec);
      if (!ec) {
        ++cleaned;
        continue;
      }
    }
    cleaned += fs::remove_all(p, ec) > 0;
  }
  return cleaned;
}

int remove_stale_scratch(const std::string& folder, const std::string& prefix) {
  std::error_code ec;
  int removed = 0;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (left_by_dead_process(entry.path().filename().string(), prefix)) stale.push_back(entry.path());
  }
  for (const auto& p : stale) removed += fs::remove_all(p, ec) > 0;
  return removed;
}

AtomicPath::AtomicPath(std::string path) : target_(std::move(path)) {
  const fs::path parent = fs::path(target_).parent_path();
  if (!parent.empty()) make_dirs(parent.string());
  // A killed run's leftovers beside a target are cleared the first time this process writes it;
  // later writes (a checkpoint every few hundred steps) need not scan the folder again.
  static std::mutex mutex;
  static std::set<std::string> cleaned;
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(mutex);
    first = cleaned.insert(target_).second;
  }
  if (first) clean_stale_siblings(target_);
  tmp_ = target_ + ".tmp." + std::to_string(::getpid());
}

AtomicPath::~AtomicPath() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void AtomicPath::commit() {
  std::error_code ec;
  fs::rename(tmp_, target_, ec);
  if (ec) throw std::runtime_error("cannot rename '" + tmp_ + "' to '" + target_ + "': " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  AtomicPath out(path);
  // POSIX calls, for the errno of a failure: a full disk may show only at write or at close.
  const int fd = ::open(out.tmp().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw std::runtime_error("cannot write '" + path + "': " + std::strerror(error) + " (nothing was replaced)");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0)
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno) + " (nothing was replaced)");
  out.commit();
}

void require_regular_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw InputError(what + " '" + path + "': no such file");
  if (std::filesystem::is_regular_file(st)) return;
  const char* kind = std::filesystem::is_directory(st) ? "a folder"
                     : std::filesystem::is_fifo(st)    ? "a FIFO"
                     : std::filesystem::is_socket(st)  ? "a socket"
                                                       : "a device";
  throw InputError(what + " '" + path + "': is " + kind + ", not a regular file");
}

std::string read_file(const std::string& path) {
  require_regular_file(path, "file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot read '" + path + "': no such file or not readable");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace cdas
