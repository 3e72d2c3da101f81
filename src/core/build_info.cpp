#include "core/build_info.h"

#include <nlohmann/json.hpp>

#include "cdas_build_info_values.h"

namespace cdas {

const BuildInfo& build_info() {
  static const BuildInfo info{CDAS_GIT_COMMIT, CDAS_GIT_DIRTY, CDAS_BUILD_TYPE, CDAS_COMPILER, CDAS_TORCH_VERSION};
  return info;
}

std::string build_info_json() {
  const BuildInfo& b = build_info();
  nlohmann::ordered_json j;
  j["commit"] = b.commit;
  j["dirty"] = b.dirty == "true" ? nlohmann::ordered_json(true)
               : b.dirty == "false" ? nlohmann::ordered_json(false)
                                    : nlohmann::ordered_json(nullptr);
  j["build_type"] = b.build_type;
  j["compiler"] = b.compiler;
  j["libtorch"] = b.torch_version;
  return j.dump();
}

}  // namespace cdas
