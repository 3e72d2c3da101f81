// Helper programs run without a shell (core/process.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/process.h"
#include "temp_dir.h"

using namespace cdas;
namespace fs = std::filesystem;

// Every argument reaches the program as it is: quotes, $(...) and spaces are not interpreted.
TEST(Process, ArgumentsReachTheProgramUninterpreted) {
  const fs::path dir = test_util::temp_dir("process_args");
  const fs::path victim = dir / "victim.txt";
  std::ofstream(victim) << "keep";
  const fs::path odd = dir / "bob's runs q'$(rm -f victim.txt)'; rm -f victim.txt";
  const ProcessResult r = run_process({"/usr/bin/touch", odd.string()});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(fs::exists(odd));
  EXPECT_TRUE(fs::exists(victim));
  fs::remove_all(dir);
}

TEST(Process, ExitStatusSignalAndMissingProgramAreReported) {
  const ProcessResult fail = run_process({"/bin/false"});
  EXPECT_TRUE(fail.started);
  EXPECT_EQ(fail.exit_code, 1);
  EXPECT_FALSE(fail.ok());
  EXPECT_NE(fail.error.find("status 1"), std::string::npos) << fail.error;

  const ProcessResult killed = run_process({"/bin/sh", "-c", "kill -9 $$"});
  EXPECT_TRUE(killed.started);
  EXPECT_EQ(killed.signal, 9);
  EXPECT_FALSE(killed.ok());

  const ProcessResult missing = run_process({"/nonexistent/program", "x"});
  EXPECT_FALSE(missing.started);
  EXPECT_NE(missing.error.find("/nonexistent/program"), std::string::npos) << missing.error;
}

// The command line printed in a warning pastes back into a shell as the same arguments.
TEST(Process, QuotedCommandLineRoundTripsThroughAShell) {
  const fs::path dir = test_util::temp_dir("process_quote");
  const std::string odd = "it's $(echo no) `x` \"q\"";
  const fs::path out = dir / "out.txt";
  const std::string line = quoted_command_line({"/usr/bin/printf", "%s", odd}) + " > " +
                           quoted_command_line({out.string()});
  ASSERT_TRUE(run_process({"/bin/sh", "-c", line}).ok());
  std::ifstream in(out);
  const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(got, odd);
  fs::remove_all(dir);
}
