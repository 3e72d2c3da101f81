#include "process.h"

#include <spawn.h>
#include <sys/wait.h>

#include <spdlog/spdlog.h>

#include <cerrno>
#include <filesystem>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace cdas {

ProcessResult run_process(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("run_process: empty argument vector");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  ProcessResult r;
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0].c_str(), nullptr, nullptr, args.data(), environ);
  if (rc != 0) {
    r.error = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return r;
  }
  r.started = true;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.error = std::string("waitpid failed: ") + std::strerror(errno);
      return r;
    }
  }
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code != 0) r.error = argv[0] + " exited with status " + std::to_string(r.exit_code);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
    r.error = argv[0] + " was killed by signal " + std::to_string(r.signal);
  }
  return r;
}

std::string quoted_command_line(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    out += '\'';
    for (char c : a) {
      if (c == '\'') out += "'\\''";
      else out += c;
    }
    out += '\'';
  }
  return out;
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args, const std::string& what) {
  const std::string python = "/usr/bin/python3";
  if (!std::filesystem::exists(python) || !std::filesystem::exists(script)) {
    spdlog::warn("{} skipped: need {} and {}", what, python, script);
    return false;
  }
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult r = run_process(argv);
  if (!r.ok()) spdlog::warn("{} skipped: {} ({}; is python3-matplotlib installed?)", what, quoted_command_line(argv), r.error);
  return r.ok();
}

}  // namespace cdas
