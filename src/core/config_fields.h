// The pieces every layer's configuration is made of. A layer keeps its sections (plain structs
// with defaults and a `visit` template that lists their fields once) in a header of its own
// (sim/sim_config.h, policies/policy_config.h, ..., planner/planner_config.h), gathered in a
// `<Layer>LayerConfig` that derives from the layer configs below it; config/config.h composes
// them all into `Config`, the one the YAML files describe. The reader, the writers and the
// printer are ConfigVisitors defined once (core/config_fields.cpp), so a field added to a
// section is read, validated, written and printed everywhere, and a new key of one layer
// recompiles that layer and the ones above it only.
#pragma once

#include "core/errors.h"

#include <cstdint>
#include <climits>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cdas {

// A config problem: names the source (file or --set), the key path and what was expected.
// Command-line apps map it to exit status 2.
class ConfigError : public InputError {
 public:
  using InputError::InputError;
};

// Allowed values for a field, with the words used in error messages.
template <typename T>
struct Constraint {
  std::function<bool(const T&)> ok;
  std::string expected;
};

Constraint<int> int_range(int lo, int hi);
Constraint<std::int64_t> int64_range(std::int64_t lo, std::int64_t hi);
Constraint<double> real_range(double lo, double hi, bool lo_open = false);
Constraint<std::string> one_of(std::vector<std::string> choices);
// One of `choices`, or empty to take another key's value (the words name it: "empty (planner.sampler), a or b").
Constraint<std::string> one_of_or_empty(std::vector<std::string> choices, const std::string& empty_means);
// Where `name` stands in `names`: how a key checked with one_of(names) becomes the enum listed in the
// same order. A name not there is std::invalid_argument naming `key`, the names and the value.
size_t index_of_name(const std::vector<std::string>& names, const std::string& name, const std::string& key);
Constraint<bool> any_bool();
Constraint<std::vector<std::string>> nonempty_list();
Constraint<std::string> nonempty_string(const std::string& what);
Constraint<std::vector<int>> positive_int_list(int hi = 64, const std::string& example = "[1, 2]");

// What a section's `visit` calls for each of its fields and subsections. Every field gives its key,
// its value, its constraint and a one-line description (what `cdas config --describe` prints).
class ConfigVisitor {
 public:
  virtual ~ConfigVisitor() = default;
  virtual void field(const char* name, int& v, const Constraint<int>& c, const char* help) = 0;
  virtual void field(const char* name, std::int64_t& v, const Constraint<std::int64_t>& c, const char* help) = 0;
  virtual void field(const char* name, double& v, const Constraint<double>& c, const char* help) = 0;
  virtual void field(const char* name, bool& v, const Constraint<bool>& c, const char* help) = 0;
  virtual void field(const char* name, std::string& v, const Constraint<std::string>& c, const char* help) = 0;
  virtual void field(const char* name, std::vector<std::string>& v, const Constraint<std::vector<std::string>>& c, const char* help) = 0;
  virtual void field(const char* name, std::vector<int>& v, const Constraint<std::vector<int>>& c, const char* help) = 0;

  template <class S>
  void section(const char* name, S& s) {
    std::unique_ptr<ConfigVisitor> inner = open_section(name);
    if (!inner) return;
    s.visit(*inner);
    close_section(name, *inner);
  }

 protected:
  // The visitor of a section's fields, or null to skip it (a section the YAML does not have).
  virtual std::unique_ptr<ConfigVisitor> open_section(const char* name) = 0;
  virtual void close_section(const char* name, ConfigVisitor& inner) = 0;
};

// One section's keys and values as a JSON object (e.g. a default-constructed section's, for the
// defaults of keys an older file lacks), through the JSON writer that to_json uses.
std::unique_ptr<ConfigVisitor> make_json_visitor();
std::string json_of(const ConfigVisitor& json_visitor);
template <class S>
std::string section_to_json(S& s) {
  std::unique_ptr<ConfigVisitor> w = make_json_visitor();
  s.visit(*w);
  return json_of(*w);
}

struct LimitsConfig {
  std::int64_t max_memory_mb = 8192;  // core/limits.h: kDefaultMaxMemoryMb
  template <class V>
  void visit(V& v) {
    v.field("max_memory_mb", max_memory_mb, int64_range(16, std::int64_t(1) << 30),
            "memory budget in MB, checked before work that grows with the grid, the plans or a file");
  }
};

// The root of every layer's config: the top-level keys, the limits, and where the values came
// from. Reading and writing go through `visit`, which the full Config (config/config.h)
// overrides to list every layer's keys in file order.
struct CoreLayerConfig {
  // Copied, never moved: the layer configs are virtual bases of Config, and a defaulted move
  // would move a shared base once per path to it, the second time from a moved-from one.
  CoreLayerConfig() = default;
  CoreLayerConfig(const CoreLayerConfig&) = default;
  CoreLayerConfig& operator=(const CoreLayerConfig&) = default;
  virtual ~CoreLayerConfig() = default;

  std::int64_t seed = 0;
  int threads = 0;  // 0 = all cores
  std::string device = "cpu";  // cpu | cuda | auto (CUDA when present, else CPU)
  LimitsConfig limits;
  // Where the values came from, for error messages ("configs/x.yaml" or "defaults").
  std::string source = "defaults";

  // Every key, in file order; at this layer: seed, threads, device, limits.
  virtual void visit(ConfigVisitor& v) {
    visit_core_keys(v);
    visit_core_limits(v);
  }
  // Checks that involve several keys; throws ConfigError naming them.
  virtual void validate() const {}

  // Threads to use: `threads`, or all hardware threads when it is 0.
  int resolved_threads() const;
  // The resolved config as YAML that `--config` reads back to the same values.
  std::string to_yaml() const;
  // The resolved config as a JSON object (for results files).
  std::string to_json() const;
  // One line per key: "grid.rows = 1".
  std::string to_string() const;
  // One dotted key's value as to_string() prints it ("data.out" -> "datasets/x.h5"), or a
  // section's lines ("planner" -> "planner.samples = 100", ...). ConfigError for an unknown key,
  // listing the keys of the deepest section that exists.
  std::string value_of(const std::string& key) const;

 protected:
  void visit_core_keys(ConfigVisitor& v) {  // first in the file
    v.field("seed", seed, int64_range(0, INT64_MAX),
            "master seed; every random stream (trials, data, training) derives from it");
    v.field("threads", threads, int_range(0, 4096),
            "worker threads; 0 = all cores");
    v.field("device", device, one_of({"cpu", "cuda", "auto"}),
            "where LibTorch runs: cpu, cuda, or auto (CUDA when present)");
  }
  void visit_core_limits(ConfigVisitor& v) { v.section("limits", limits); }  // last
};

// Every key of `cfg` under `section` (all keys when empty) with its type, value (the default, for a
// default-constructed config), allowed range and description: a markdown table when `markdown`, else
// aligned text. ConfigError for a section that does not exist.
std::string describe_config(const CoreLayerConfig& cfg, const std::string& section, bool markdown);

// Reads YAML text into `cfg` (through its visit), applies `overrides` ("key.path=yaml-value"),
// validates. Throws ConfigError naming the source or the --set override, the key path and what
// was expected. config/config.h's parse_config and load_config call these for a Config.
void read_config_text(CoreLayerConfig& cfg, const std::string& yaml_text, const std::string& source_name,
                      const std::vector<std::string>& overrides);
// The text of a config file; ConfigError when it is a folder, not a regular file (a device, a
// pipe), over 16 MiB or unreadable.
std::string read_config_file(const std::string& path);

// Reads a whole config (every layer's keys) from YAML text. Layers below the one that composes
// the config (config/config.h: config_parser()) take one where they read the config stored with
// a file, to compare shards before merging them.
using ConfigParser =
    std::function<std::unique_ptr<CoreLayerConfig>(const std::string& yaml_text, const std::string& source)>;

}  // namespace cdas
