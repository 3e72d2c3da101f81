// A fresh, empty folder under the system's temp directory for one test, unique to this process.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace cdas::test_util {

inline std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("cdas_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace cdas::test_util
