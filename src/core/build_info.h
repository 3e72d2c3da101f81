// What made an output: the git commit of the source (and whether the tree had uncommitted changes),
// the build type, the compiler and the LibTorch version. results.json, `cdas bench` output,
// checkpoints and episode files record it beside the resolved config.
#pragma once

#include <string>

namespace cdas {

struct BuildInfo {
  std::string commit;         // full hash, or "unknown" outside a git checkout
  std::string dirty;          // "true", "false" or "unknown"
  std::string build_type;     // CMAKE_BUILD_TYPE
  std::string compiler;       // id and version
  std::string torch_version;  // the LibTorch cdas was built against
};

const BuildInfo& build_info();
// {"commit": ..., "dirty": ..., "build_type": ..., "compiler": ..., "libtorch": ...} as a JSON object text.
std::string build_info_json();

}  // namespace cdas
