#include "core/error_file.h"

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

namespace cdas {

void write_launcher_error_file(const std::string& message) {
  const char* path = std::getenv("TORCHELASTIC_ERROR_FILE");
  if (!path || !*path) return;
  try {
    const nlohmann::json j = {
        {"message",
         {{"message", "cdas: " + message},
          {"extraInfo", {{"py_callstack", message}, {"timestamp", std::to_string(std::time(nullptr))}}}}}};
    std::ofstream out(path, std::ios::trunc);
    out << j.dump(-1, ' ', false,
                  nlohmann::json::error_handler_t::replace);
  } catch (...) {
  }
}

}  // namespace cdas
