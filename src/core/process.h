// Running a helper program without a shell: the program and its arguments are passed as a vector,
// so no character of a path or config value is ever interpreted.
#pragma once

#include <string>
#include <vector>

namespace cdas {

struct ProcessResult {
  bool started = false;  // false when the program could not be spawned (missing, not executable)
  int exit_code = -1;    // the exit status when it exited normally, else -1
  int signal = 0;        // the signal that ended it, else 0
  std::string error;     // why it did not start, or how it ended when not with exit 0
  bool ok() const { return started && exit_code == 0; }
};

// Runs argv[0] (an absolute path, not searched on PATH) with argv as its arguments and waits for it.
// Its stdout and stderr are the caller's.
ProcessResult run_process(const std::vector<std::string>& argv);

// The command line a user could paste into a shell to repeat the run (each argument single-quoted).
std::string quoted_command_line(const std::vector<std::string>& argv);

// Runs a plot script with Debian's /usr/bin/python3 (the one that sees python3-matplotlib): true
// when it exited 0. Otherwise warns "<what> skipped: ..." with the command line and the reason (a
// missing interpreter or script, or how it ended) and returns false.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, const std::string& what);

}  // namespace cdas
