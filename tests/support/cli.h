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

// `cdas ARGS` run in `dir` on a file system that fills up after `kb` more kibibytes
// (tests/support/full_disk.sh), stdout and stderr into `log`, which must lie outside `dir` (the
// script puts back only what the command left in it); returns the exit status (-1 if it did not
// exit).
inline int run_cli_on_full_disk(int kb, const std::filesystem::path& dir, const std::string& args,
                                const std::filesystem::path& log) {
#if defined(CDAS_BIN) && defined(CDAS_SOURCE_DIR)
  const std::string cmd = std::string(CDAS_SOURCE_DIR) + "/tests/support/full_disk.sh " + std::to_string(kb) + " '" +
                          dir.string() + "' " + CDAS_BIN + " " + args + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
#else
  (void)kb;
  (void)dir;
  (void)args;
  (void)log;
  return -1;
#endif
}

}  // namespace cdas::test_util
