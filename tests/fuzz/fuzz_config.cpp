// Fuzzes the config reader: YAML text, then `--set` overrides, one per line after a line that is
// exactly "#--set". A clean rejection is a ConfigError; anything else escapes to libFuzzer.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string mark = "\n#--set\n";
  const std::size_t at = text.find(mark);
  const std::string yaml = text.substr(0, at);
  std::vector<std::string> sets;
  if (at != std::string::npos) {
    std::istringstream lines(text.substr(at + mark.size()));
    for (std::string line; std::getline(lines, line);) sets.push_back(line);
  }
  try {
    const cdas::Config c = cdas::parse_config(yaml, "fuzz.yaml", sets);
    (void)c;
  } catch (const cdas::ConfigError&) {
  }
  return 0;
}
