// Runs the cdas binary for the command-line tests (CDAS_BIN is set by tests/CMakeLists.txt).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace cdas::test_util {

// `cdas ARGS`, stdout and stderr into `log`, run in `cwd` when one is given (a config's relative
// paths are read from there); returns the exit status (-1 if it did not exit).
inline int run_cli(const std::string& args, const std::filesystem::path& log, const std::filesystem::path& cwd = {}) {
#ifdef CDAS_BIN
  const std::string in = cwd.empty() ? "" : "cd '" + cwd.string() + "' && ";
  const std::string cmd = in + CDAS_BIN + " " + args + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
#else
  (void)args;
  (void)log;
  (void)cwd;
  return -1;
#endif
}

}  // namespace cdas::test_util
