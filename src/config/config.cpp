#include "config/config.h"

namespace cdas {

Config parse_config(const std::string& yaml_text, const std::string& source_name,
                    const std::vector<std::string>& overrides) {
  Config cfg;
  read_config_text(cfg, yaml_text, source_name, overrides);
  return cfg;
}

Config load_config(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return parse_config("", "defaults", overrides);
  return parse_config(read_config_file(path), path, overrides);
}

ConfigParser config_parser() {
  return [](const std::string& yaml_text, const std::string& source) -> std::unique_ptr<CoreLayerConfig> {
    return std::make_unique<Config>(parse_config(yaml_text, source));
  };
}

}  // namespace cdas
