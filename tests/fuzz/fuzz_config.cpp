// Fuzzes the config reader: YAML text, then `--set` overrides, one per line after a line that is
// exactly "#--set". A clean rejection is a ConfigError; anything else escapes to libFuzzer.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "config/config.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [yaml, rest] = cdas::fuzz::split_input(data, size, "#--set");
  std::vector<std::string> sets;
  std::istringstream lines(rest);
  for (std::string line; std::getline(lines, line);) sets.push_back(line);
  try {
    const cdas::Config c = cdas::parse_config(yaml, "fuzz.yaml", sets);
    (void)c;
  } catch (const cdas::ConfigError&) {
  }
  return 0;
}
