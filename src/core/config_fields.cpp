#include "core/config_fields.h"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "core/files.h"

namespace cdas {

namespace {

int yaml_documents(const std::string& text);  // below, with the reader of a whole file

std::string format_real(double x) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a float when read back
  return s;
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::string show(const YAML::Node& v) {
  if (v.IsNull()) return "null (no value)";
  if (v.IsScalar()) return "'" + v.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << v;
  return std::string(e.c_str());
}

template <typename T>
bool convert_node(const YAML::Node& v, T& out) {
  if (!v.IsScalar()) return false;
  try {
    out = v.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool convert_node(const YAML::Node& v, std::vector<std::string>& out) {
  if (!v.IsSequence()) return false;
  std::vector<std::string> items;
  for (const auto& item : v) {
    if (!item.IsScalar()) return false;
    items.push_back(item.Scalar());
  }
  out = std::move(items);
  return true;
}

bool convert_node(const YAML::Node& v, std::vector<int>& out) {
  if (!v.IsSequence()) return false;
  std::vector<int> items;
  for (const auto& item : v) {
    int x = 0;
    if (!convert_node(item, x)) return false;
    items.push_back(x);
  }
  out = std::move(items);
  return true;
}

// Reads fields from one YAML mapping, remembering which keys it knows so that the rest can be
// reported as unknown.
class Reader final : public ConfigVisitor {
 public:
  Reader(YAML::Node node, std::string prefix, const std::string& source)
      : node_(std::move(node)), prefix_(std::move(prefix)), source_(source) {}

  void field(const char* name, int& v, const Constraint<int>& c, const char*) override { read(name, v, c); }
  void field(const char* name, std::int64_t& v, const Constraint<std::int64_t>& c, const char*) override { read(name, v, c); }
  void field(const char* name, double& v, const Constraint<double>& c, const char*) override { read(name, v, c); }
  void field(const char* name, bool& v, const Constraint<bool>& c, const char*) override { read(name, v, c); }
  void field(const char* name, std::string& v, const Constraint<std::string>& c, const char*) override { read(name, v, c); }
  void field(const char* name, std::vector<std::string>& v, const Constraint<std::vector<std::string>>& c, const char*) override {
    read(name, v, c);
  }
  void field(const char* name, std::vector<int>& v, const Constraint<std::vector<int>>& c, const char*) override { read(name, v, c); }

  void check_unknown() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
        const std::string where =
            prefix_.empty() ? "at the top level" : "in '" + prefix_.substr(0, prefix_.size() - 1) + "'";
        throw ConfigError(source_ + ": unknown key '" + prefix_ + key + "'; known keys " + where + ": " +
                          join(known_, ", "));
      }
    }
  }

 protected:
  std::unique_ptr<ConfigVisitor> open_section(const char* name) override {
    known_.emplace_back(name);
    const YAML::Node& cnode = node_;
    const YAML::Node v = cnode[name];
    if (!v) return nullptr;
    if (!v.IsMap())
      throw ConfigError(source_ + ": key '" + prefix_ + name + "': expected a section (a mapping of keys), got " +
                        show(v));
    return std::make_unique<Reader>(v, prefix_ + name + ".", source_);
  }
  void close_section(const char*, ConfigVisitor& inner) override { static_cast<Reader&>(inner).check_unknown(); }

 private:
  template <typename T>
  void read(const char* name, T& member, const Constraint<T>& c) {
    known_.emplace_back(name);
    const YAML::Node& cnode = node_;
    const YAML::Node v = cnode[name];
    if (!v) return;
    T value{};
    if (!convert_node(v, value) || !c.ok(value))
      throw ConfigError(source_ + ": key '" + prefix_ + name + "': expected " + c.expected + ", got " + show(v));
    member = value;
  }

  YAML::Node node_;
  std::string prefix_;
  const std::string& source_;
  std::vector<std::string> known_;
};

// yaml-cpp keeps both entries of a repeated key and looks up the first; a config that says a
// key twice is refused instead.
void check_duplicate_keys(const YAML::Node& node, const std::string& prefix, const std::string& source) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : show(kv.first);
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (!seen.insert(key).second) throw ConfigError(source + ": key '" + path + "' is given twice");
      check_duplicate_keys(kv.second, path, source);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) check_duplicate_keys(item, prefix, source);
  }
}

void apply_yaml(CoreLayerConfig& cfg, const YAML::Node& root, const std::string& source) {
  if (!root || root.IsNull()) return;
  check_duplicate_keys(root, "", source);
  if (!root.IsMap()) throw ConfigError(source + ": expected a mapping of keys at the top level, got " + show(root));
  Reader reader(root, "", source);
  cfg.visit(reader);
  reader.check_unknown();
}

void apply_override(CoreLayerConfig& cfg, const std::string& text) {
  const std::string source = "--set " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(source + ": expected key=value, for example --set grid.rows=8");
  const std::string key = text.substr(0, eq);
  YAML::Node value;
  const int docs = yaml_documents(text.substr(eq + 1));
  if (docs > 1)
    throw ConfigError(source + ": the value holds " + std::to_string(docs) +
                      " YAML documents (a '---' or '...' line inside it); expected one value");
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": the value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError(source + ": key '" + key + "' has an empty component");
    parts.push_back(part);
  }
  // Wrap the value in fresh maps from the innermost key outwards (no node is reassigned, which
  // avoids yaml-cpp's reference semantics on assignment).
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node wrapper(YAML::NodeType::Map);
    wrapper[*it] = value;
    value = wrapper;
  }
  apply_yaml(cfg, value, source);
}

class YamlWriter final : public ConfigVisitor {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  void field(const char* name, int& v, const Constraint<int>&, const char*) override { out_ << YAML::Key << name << YAML::Value << v; }
  void field(const char* name, std::int64_t& v, const Constraint<std::int64_t>&, const char*) override {
    out_ << YAML::Key << name << YAML::Value << v;
  }
  void field(const char* name, double& v, const Constraint<double>&, const char*) override {
    out_ << YAML::Key << name << YAML::Value << format_real(v);
  }
  void field(const char* name, bool& v, const Constraint<bool>&, const char*) override {
    out_ << YAML::Key << name << YAML::Value << (v ? "true" : "false");
  }
  void field(const char* name, std::string& v, const Constraint<std::string>&, const char*) override {
    out_ << YAML::Key << name << YAML::Value << YAML::DoubleQuoted << v;
  }
  void field(const char* name, std::vector<std::string>& v, const Constraint<std::vector<std::string>>&, const char*) override {
    out_ << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& s : v) out_ << s;
    out_ << YAML::EndSeq;
  }
  void field(const char* name, std::vector<int>& v, const Constraint<std::vector<int>>&, const char*) override {
    out_ << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int x : v) out_ << x;
    out_ << YAML::EndSeq;
  }

 protected:
  std::unique_ptr<ConfigVisitor> open_section(const char* name) override {
    out_ << YAML::Key << name << YAML::Value << YAML::BeginMap;
    return std::make_unique<YamlWriter>(out_);
  }
  void close_section(const char*, ConfigVisitor&) override { out_ << YAML::EndMap; }

 private:
  YAML::Emitter& out_;
};

class JsonWriter final : public ConfigVisitor {
 public:
  JsonWriter() : out_(nlohmann::json::object()) {}
  const nlohmann::json& json() const { return out_; }
  void field(const char* name, int& v, const Constraint<int>&, const char*) override { out_[name] = v; }
  void field(const char* name, std::int64_t& v, const Constraint<std::int64_t>&, const char*) override { out_[name] = v; }
  void field(const char* name, double& v, const Constraint<double>&, const char*) override { out_[name] = v; }
  void field(const char* name, bool& v, const Constraint<bool>&, const char*) override { out_[name] = v; }
  void field(const char* name, std::string& v, const Constraint<std::string>&, const char*) override { out_[name] = v; }
  void field(const char* name, std::vector<std::string>& v, const Constraint<std::vector<std::string>>&, const char*) override {
    out_[name] = v;
  }
  void field(const char* name, std::vector<int>& v, const Constraint<std::vector<int>>&, const char*) override { out_[name] = v; }

 protected:
  std::unique_ptr<ConfigVisitor> open_section(const char*) override { return std::make_unique<JsonWriter>(); }
  void close_section(const char* name, ConfigVisitor& inner) override {
    out_[name] = static_cast<JsonWriter&>(inner).out_;
  }

 private:
  nlohmann::json out_;
};

// A value as `cdas config` prints it (LinePrinter) and `--describe` shows it.
std::string text_of(int v) { return std::to_string(v); }
std::string text_of(std::int64_t v) { return std::to_string(v); }
std::string text_of(double v) { return format_real(v); }
std::string text_of(bool v) { return v ? "true" : "false"; }
const std::string& text_of(const std::string& v) { return v; }
std::string text_of(const std::vector<std::string>& v) { return "[" + join(v, ", ") + "]"; }
std::string text_of(const std::vector<int>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

class LinePrinter final : public ConfigVisitor {
 public:
  LinePrinter(std::ostringstream& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void field(const char* name, int& v, const Constraint<int>&, const char*) override { line(name, text_of(v)); }
  void field(const char* name, std::int64_t& v, const Constraint<std::int64_t>&, const char*) override { line(name, text_of(v)); }
  void field(const char* name, double& v, const Constraint<double>&, const char*) override { line(name, text_of(v)); }
  void field(const char* name, bool& v, const Constraint<bool>&, const char*) override { line(name, text_of(v)); }
  void field(const char* name, std::string& v, const Constraint<std::string>&, const char*) override { line(name, v); }
  void field(const char* name, std::vector<std::string>& v, const Constraint<std::vector<std::string>>&, const char*) override {
    line(name, text_of(v));
  }
  void field(const char* name, std::vector<int>& v, const Constraint<std::vector<int>>&, const char*) override {
    line(name, text_of(v));
  }

 protected:
  std::unique_ptr<ConfigVisitor> open_section(const char* name) override {
    return std::make_unique<LinePrinter>(out_, prefix_ + name + ".");
  }
  void close_section(const char*, ConfigVisitor&) override {}

 private:
  void line(const char* name, const std::string& value) { out_ << prefix_ << name << " = " << value << "\n"; }
  std::ostringstream& out_;
  std::string prefix_;
};


// One row per key for `cdas config --describe`.
struct KeyDescription {
  std::string key, type, value, range, help;
};

class Describer final : public ConfigVisitor {
 public:
  Describer(std::vector<KeyDescription>& rows, std::string prefix) : rows_(rows), prefix_(std::move(prefix)) {}
  void field(const char* name, int& v, const Constraint<int>& c, const char* help) override { add(name, "int", v, c, help); }
  void field(const char* name, std::int64_t& v, const Constraint<std::int64_t>& c, const char* help) override {
    add(name, "int", v, c, help);
  }
  void field(const char* name, double& v, const Constraint<double>& c, const char* help) override { add(name, "real", v, c, help); }
  void field(const char* name, bool& v, const Constraint<bool>& c, const char* help) override { add(name, "bool", v, c, help); }
  void field(const char* name, std::string& v, const Constraint<std::string>& c, const char* help) override {
    add(name, "string", v, c, help);
  }
  void field(const char* name, std::vector<std::string>& v, const Constraint<std::vector<std::string>>& c,
             const char* help) override {
    add(name, "list of strings", v, c, help);
  }
  void field(const char* name, std::vector<int>& v, const Constraint<std::vector<int>>& c, const char* help) override {
    add(name, "list of ints", v, c, help);
  }

 protected:
  std::unique_ptr<ConfigVisitor> open_section(const char* name) override {
    return std::make_unique<Describer>(rows_, prefix_ + name + ".");
  }
  void close_section(const char*, ConfigVisitor&) override {}

 private:
  template <class T>
  void add(const char* name, const char* type, const T& v, const Constraint<T>& c, const char* help) {
    std::string value = text_of(v);
    rows_.push_back({prefix_ + name, type, value.empty() ? "\"\"" : value, c.expected, help ? help : ""});
  }
  std::vector<KeyDescription>& rows_;
  std::string prefix_;
};

}  // namespace

Constraint<int> int_range(int lo, int hi) {
  return {[lo, hi](const int& x) { return x >= lo && x <= hi; },
          "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
}

Constraint<std::int64_t> int64_range(std::int64_t lo, std::int64_t hi) {
  return {[lo, hi](const std::int64_t& x) { return x >= lo && x <= hi; },
          "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
}

Constraint<double> real_range(double lo, double hi, bool lo_open) {
  return {[lo, hi, lo_open](const double& x) { return (lo_open ? x > lo : x >= lo) && x <= hi; },
          std::string("a number in ") + (lo_open ? "(" : "[") + format_real(lo) + ", " + format_real(hi) + "]"};
}

Constraint<std::string> one_of(std::vector<std::string> choices) {
  const std::string words = "one of " + join(choices, ", ");
  return {[choices = std::move(choices)](const std::string& s) {
            return std::find(choices.begin(), choices.end(), s) != choices.end();
          },
          words};
}

Constraint<std::string> one_of_or_empty(std::vector<std::string> choices, const std::string& empty_means) {
  std::string words = "empty (" + empty_means + ")";
  for (size_t i = 0; i < choices.size(); ++i) words += (i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return {[choices = std::move(choices)](const std::string& s) {
            return s.empty() || std::find(choices.begin(), choices.end(), s) != choices.end();
          },
          words};
}

size_t index_of_name(const std::vector<std::string>& names, const std::string& name, const std::string& key) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument(key + ": expected one of " + join(names, ", ") + ", got '" + name + "'");
  return static_cast<size_t>(it - names.begin());
}

Constraint<bool> any_bool() {
  return {[](const bool&) { return true; }, "true or false"};
}

Constraint<std::vector<std::string>> nonempty_list() {
  return {[](const std::vector<std::string>& v) { return !v.empty(); }, "a non-empty list of names, e.g. [eig, ts]"};
}

Constraint<std::vector<int>> positive_int_list(int hi, const std::string& example) {
  return {[hi](const std::vector<int>& v) {
            return !v.empty() && std::all_of(v.begin(), v.end(), [hi](int x) { return x >= 1 && x <= hi; });
          },
          "a non-empty list of integers in [1, " + std::to_string(hi) + "], e.g. " + example};
}

Constraint<std::string> nonempty_string(const std::string& what) {
  return {[](const std::string& s) { return !s.empty(); }, what};
}

int CoreLayerConfig::resolved_threads() const {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

// The writers only read the fields; `visit` takes them by reference for the reader's sake.
std::string CoreLayerConfig::to_yaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlWriter w(out);
  const_cast<CoreLayerConfig&>(*this).visit(w);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

std::unique_ptr<ConfigVisitor> make_json_visitor() { return std::make_unique<JsonWriter>(); }
std::string json_of(const ConfigVisitor& json_visitor) { return dynamic_cast<const JsonWriter&>(json_visitor).json().dump(); }

std::string CoreLayerConfig::to_json() const {
  JsonWriter w;
  const_cast<CoreLayerConfig&>(*this).visit(w);
  return w.json().dump(2);
}

std::string CoreLayerConfig::to_string() const {
  std::ostringstream out;
  LinePrinter p(out, "");
  const_cast<CoreLayerConfig&>(*this).visit(p);
  return out.str();
}

std::string CoreLayerConfig::value_of(const std::string& key) const {
  std::vector<std::string> lines;
  std::istringstream text(to_string());
  for (std::string line; std::getline(text, line);) lines.push_back(line);
  std::string section;
  for (const auto& line : lines) {
    if (line.compare(0, key.size() + 3, key + " = ") == 0) return line.substr(key.size() + 3);
    if (line.compare(0, key.size() + 1, key + ".") == 0) section += (section.empty() ? "" : "\n") + line;
  }
  if (!section.empty()) return section;
  // Unknown: name the keys of the deepest section that exists.
  std::string parent = key;
  std::vector<std::string> children;
  while (children.empty()) {
    const size_t dot = parent.rfind('.');
    parent = dot == std::string::npos ? "" : parent.substr(0, dot);
    const std::string prefix = parent.empty() ? "" : parent + ".";
    for (const auto& line : lines) {
      if (line.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string rest = line.substr(prefix.size());
      const std::string child = rest.substr(0, std::min(rest.find('.'), rest.find(" = ")));
      if (std::find(children.begin(), children.end(), child) == children.end()) children.push_back(child);
    }
    if (parent.empty()) break;
  }
  throw ConfigError(source + ": no key '" + key + "' in the config; the keys " +
                    (parent.empty() ? std::string("at the top") : "of '" + parent + "'") + " are " + join(children, ", "));
}

namespace {
// Documents in a YAML stream: a line that starts with "---" opens one, content before the first
// such line is one more, and so is content after a "..." (end of document) line, which
// YAML::Load would drop. (yaml-cpp 0.7's LoadAll loops forever on some inputs, such as a
// leading ",", so the stream is not split by it; fuzz_config found this.)
int yaml_documents(const std::string& text) {
  auto is_marker = [](const std::string& line, const char* m) {
    return line.rfind(m, 0) == 0 && (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
  };
  int markers = 0, after_end = 0;
  bool content_before = false, ended = false;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (is_marker(line, "---")) {
      ++markers;
      ended = false;
      continue;
    }
    if (is_marker(line, "...")) {
      ended = true;
      continue;
    }
    const auto first = line.find_first_not_of(" \t\r");
    const bool content = first != std::string::npos && line[first] != '#' && line.rfind("%", 0) != 0;
    if (content && ended) {
      ++after_end;
      ended = false;
    }
    if (markers == 0 && content) content_before = true;
  }
  return markers + (content_before ? 1 : 0) + after_end;
}
}  // namespace

namespace {

YAML::Node load_one_document(const std::string& yaml_text, const std::string& source_name) {
  const int docs = yaml_documents(yaml_text);
  if (docs > 1)
    throw ConfigError(source_name + ": holds " + std::to_string(docs) + " YAML documents (separated by --- or ...); expected one");
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name + ": not valid YAML at line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

constexpr size_t kMaxBaseDepth = 16;

// A relative base path is taken from the working folder; where nothing is there, from the nearest
// folder above the including config that holds it, so that a shipped config read from anywhere
// (an absolute --config from the build folder) still finds configs/base/.
std::string locate_base(const std::string& path, const std::string& source) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::path(path).is_absolute() || fs::exists(path, ec)) return path;
  fs::path dir = fs::path(source).parent_path();
  while (!dir.empty()) {
    const fs::path candidate = dir / path;
    if (fs::exists(candidate, ec)) return candidate.string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return path;
}

// `base: PATH` reads the config at PATH first (and its own base before it), then this file's keys
// over it: values and lists replace, sections merge key by key. `chain` holds the files read so far.
void apply_with_bases(CoreLayerConfig& cfg, YAML::Node root, const std::string& source, std::vector<std::string>& chain) {
  if (root && root.IsMap() && root["base"]) {
    const YAML::Node base = root["base"];
    if (!base.IsScalar() || base.Scalar().empty())
      throw ConfigError(source + ": key 'base': expected the path of a config file to extend, got " + show(base));
    const std::string path = locate_base(base.Scalar(), source);
    std::string trail;
    for (const auto& c : chain) trail += c + " -> ";
    if (std::find(chain.begin(), chain.end(), path) != chain.end())
      throw ConfigError(source + ": key 'base': '" + path + "' extends itself (" + trail + path + ")");
    if (chain.size() >= kMaxBaseDepth)
      throw ConfigError(source + ": key 'base': more than " + std::to_string(kMaxBaseDepth) + " configs deep (" + trail + path + ")");
    std::string text;
    try {
      text = read_config_file(path);
    } catch (const ConfigError& e) {
      throw ConfigError(source + ": key 'base': " + e.what());
    }
    chain.push_back(path);
    apply_with_bases(cfg, load_one_document(text, path), path, chain);
    root.remove("base");
  }
  apply_yaml(cfg, root, source);
}

}  // namespace

void read_config_text(CoreLayerConfig& cfg, const std::string& yaml_text, const std::string& source_name,
                      const std::vector<std::string>& overrides) {
  cfg.source = source_name;
  std::vector<std::string> chain{source_name};
  apply_with_bases(cfg, load_one_document(yaml_text, source_name), source_name, chain);
  for (const auto& o : overrides) apply_override(cfg, o);
  // Checks across keys name the overrides too: the value at fault may come from either.
  if (!overrides.empty()) {
    std::string sets;
    for (const auto& o : overrides) sets += (sets.empty() ? "" : " ") + std::string("--set ") + o;
    cfg.source = source_name + " with " + sets;
  }
  cfg.validate();
  // More workers than this cannot help, and thousands of threads fail to start on a small machine.
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  if (cfg.threads > static_cast<int>(4 * hw))
    throw ConfigError(cfg.source + ": key 'threads': " + std::to_string(cfg.threads) + " is more than 4 x the " +
                      std::to_string(hw) + " hardware threads of this machine; 0 uses all of them");
  cfg.source = source_name;
}

std::string read_config_file(const std::string& path) {
  constexpr std::uintmax_t kMaxConfigBytes = std::uintmax_t(16) << 20;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path + ": is a folder; expected a YAML config file");
  // A config is a small regular file: reading a device, a pipe or a huge file would block or fill memory.
  const bool regular = std::filesystem::is_regular_file(path, ec);
  if (!regular && std::filesystem::exists(path, ec))
    throw ConfigError(path + ": not a regular file; expected a YAML config file");
  if (regular && std::filesystem::file_size(path, ec) > kMaxConfigBytes)
    throw ConfigError(path + ": over " + std::to_string(kMaxConfigBytes >> 20) + " MiB; expected a YAML config file");
  try {
    return read_file(path);
  } catch (const std::exception&) {
    throw ConfigError(path + ": config file not found or not readable");
  }
}

std::string describe_config(const CoreLayerConfig& cfg, const std::string& section, bool markdown) {
  std::vector<KeyDescription> all, rows;
  Describer d(all, "");
  const_cast<CoreLayerConfig&>(cfg).visit(d);
  for (auto& r : all)
    if (section.empty() || r.key.compare(0, section.size() + 1, section + ".") == 0 || r.key == section)
      rows.push_back(r);
  if (rows.empty()) {
    std::vector<std::string> sections;
    for (const auto& r : all) {
      const auto dot = r.key.find('.');
      const std::string top = dot == std::string::npos ? r.key : r.key.substr(0, dot);
      if (std::find(sections.begin(), sections.end(), top) == sections.end()) sections.push_back(top);
    }
    throw ConfigError("cdas config --describe: no section or key '" + section + "'; known: " + join(sections, ", "));
  }
  std::ostringstream out;
  if (markdown) {
    auto cell = [](std::string s) {
      std::string o;
      for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
      return o;
    };
    out << "| key | type | default | allowed | description |\n|---|---|---|---|---|\n";
    for (const auto& r : rows)
      out << "| `" << r.key << "` | " << r.type << " | `" << cell(r.value) << "` | " << cell(r.range) << " | "
          << cell(r.help) << " |\n";
    return out.str();
  }
  size_t w = 0;
  for (const auto& r : rows) w = std::max(w, r.key.size() + r.type.size() + r.value.size() + 5);
  for (const auto& r : rows) {
    std::string head = r.key + " (" + r.type + ") = " + r.value;
    out << head << std::string(w - head.size() + 2, ' ') << r.help << "\n"
        << std::string(w + 2, ' ') << "allowed: " << r.range << "\n";
  }
  return out.str();
}

}  // namespace cdas
