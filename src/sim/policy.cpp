#include <stdexcept>

#include "sim/policy.h"

#include "core/errors.h"

namespace cdas {

int argmax_cell_sum(const ActionTable& actions, const double* cell_value, Rng& rng) {
  ArgmaxTies best(rng);
  for (int a = 0; a < actions.size(); ++a) {
    double s = 0;
    for (int c : actions.cells(a)) s += cell_value[c];
    best.offer(a, s);
  }
  return best.best();
}

void PolicyRegistry::add(const std::string& name, std::string summary, PolicyFactory factory) {
  if (entries_.count(name)) throw std::logic_error("policy '" + name + "' registered twice");
  entries_[name] = Entry{std::move(summary), std::move(factory)};
}

std::unique_ptr<Policy> PolicyRegistry::create(const std::string& name, const PolicyContext& ctx) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    throw std::invalid_argument("unknown policy '" + name + "'; known policies: " + names_joined());
  }
  if (!it->second.factory) throw std::logic_error("policy '" + name + "' is named here but not built into this program");
  return it->second.factory(ctx);
}

bool PolicyRegistry::runnable(const std::string& name) const {
  auto it = entries_.find(name);
  return it != entries_.end() && static_cast<bool>(it->second.factory);
}

std::vector<std::string> PolicyRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& kv : entries_) out.push_back(kv.first);
  return out;
}

std::string PolicyRegistry::names_joined() const {
  std::string out;
  for (const auto& kv : entries_) out += (out.empty() ? "" : ", ") + kv.first;
  return out;
}

void PolicyRegistry::require(const std::string& source, const std::string& key, const std::string& name) const {
  if (!contains(name))
    throw ConfigError(source + ": key '" + key + "': unknown policy '" + name + "'; known: " + names_joined());
}

const std::string& PolicyRegistry::summary(const std::string& name) const { return entries_.at(name).summary; }

}  // namespace cdas
