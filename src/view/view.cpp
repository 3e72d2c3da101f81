#include "view/view.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/files.h"
#include "eval/evaluate.h"
#include "viewer_html.h"

namespace cdas {

namespace {

constexpr const char* kGenerator = "<meta name=\"generator\" content=\"cdas view\">";

struct TraceTrial {
  nlohmann::json header;
  std::vector<nlohmann::json> lines;
};

struct Trace {
  std::string path, policy;
  std::map<int, TraceTrial> trials;
};

Trace read_trace(const std::string& path) {
  require_regular_file(path, "trace");
  std::ifstream in(path);
  if (!in) throw InputError("trace '" + path + "': cannot be read");
  Trace t;
  t.path = path;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.empty()) continue;
    const std::string where = "trace '" + path + "' line " + std::to_string(number);
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("trial") || !j["trial"].is_number_integer())
      throw InputError(where + ": not a line of cdas evaluate --trace");
    if (!j.contains("type"))
      throw InputError("trace '" + path + "': written before traces had trial headers (" + kTraceSchema +
                       "); regenerate it with cdas evaluate --trace");
    const int trial = j["trial"].get<int>();
    if (j["type"] == "trial") {
      if (j.value("schema", "") != kTraceSchema)
        throw InputError(where + ": trace schema '" + j.value("schema", "") + "', expected " + kTraceSchema);
      const std::string policy = j.value("policy", "");
      if (!t.policy.empty() && policy != t.policy)
        throw InputError(where + ": policy '" + policy + "' in a trace of '" + t.policy + "' (one policy a file)");
      t.policy = policy;
      if (t.trials.count(trial)) throw InputError(where + ": trial " + std::to_string(trial) + " twice");
      t.trials[trial].header = j;
    } else if (j["type"] == "measurement") {
      auto it = t.trials.find(trial);
      if (it == t.trials.end()) throw InputError(where + ": a measurement of trial " + std::to_string(trial) + " before its header");
      for (const char* key : {"agent", "time_s", "action", "cells", "y", "mean", "var", "recovered", "cost_s"})
        if (!j.contains(key)) throw InputError(where + ": no '" + std::string(key) + "'");
      it->second.lines.push_back(j);
    } else {
      throw InputError(where + ": unknown line type " + j["type"].dump());
    }
  }
  if (t.trials.empty()) throw InputError("trace '" + path + "': holds no trial");
  return t;
}

// One policy's trial for the page: the header, the measurements, and each agent's belief as the
// cells that changed since that agent's previous line (mean in 1e-4, variance in 1e-6 of sigma^2).
std::string payload(const TraceTrial& t) {
  const int rows = t.header["grid"]["rows"], cols = t.header["grid"]["cols"];
  const int n = rows * cols, agents = t.header["agents"];
  const double sigma = t.header["sensing"]["sigma"];
  const double s2 = sigma * sigma;
  nlohmann::json m = nlohmann::json::array(), b = nlohmann::json::array();
  const auto q_mean = [](double v) { return static_cast<long>(std::lround(v * 1e4)); };
  const auto q_var = [s2](double v) { return static_cast<long>(std::lround(v / s2 * 1e6)); };
  std::vector<std::vector<long>> last_mean(static_cast<size_t>(agents), std::vector<long>(static_cast<size_t>(n), q_mean(1.0 / n)));
  std::vector<std::vector<long>> last_var(static_cast<size_t>(agents), std::vector<long>(static_cast<size_t>(n), q_var(s2)));
  for (const auto& l : t.lines) {
    const int agent = l["agent"];
    if (agent < 0 || agent >= agents || l["mean"].size() != static_cast<size_t>(n) || l["var"].size() != static_cast<size_t>(n))
      throw InputError("trace of trial " + std::to_string(t.header["trial"].get<int>()) + ": a measurement that does not fit its header");
    nlohmann::json y = nlohmann::json::array();
    for (const auto& v : l["y"]) y.push_back(std::round(v.get<double>() * 1e4) / 1e4);
    m.push_back({agent, l["time_s"], l["action"]["row"], l["action"]["col"], l["action"]["dir"], l["cells"], y,
                 l["recovered"].get<bool>() ? 1 : 0, l["cost_s"]});
    nlohmann::json changes = nlohmann::json::array();
    auto& lm = last_mean[static_cast<size_t>(agent)];
    auto& lv = last_var[static_cast<size_t>(agent)];
    for (int c = 0; c < n; ++c) {
      const long qm = q_mean(l["mean"][static_cast<size_t>(c)].get<double>());
      const long qv = q_var(l["var"][static_cast<size_t>(c)].get<double>());
      if (qm == lm[static_cast<size_t>(c)] && qv == lv[static_cast<size_t>(c)]) continue;
      lm[static_cast<size_t>(c)] = qm;
      lv[static_cast<size_t>(c)] = qv;
      changes.push_back(c), changes.push_back(qm), changes.push_back(qv);
    }
    b.push_back(changes);
  }
  nlohmann::json header = t.header;
  return nlohmann::json{{"h", header}, {"m", m}, {"b", b}}.dump();
}

// What must agree between traces of the same trial.
nlohmann::json trial_identity(const nlohmann::json& h) {
  return {{"grid", h["grid"]}, {"agents", h["agents"]}, {"targets", h["targets"]}, {"starts", h["starts"]},
          {"seed", h["seed"]}, {"sensing", h["sensing"]}};
}

void check_view_output(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(out, ec);
  if (ec || !fs::exists(st)) return;
  if (!fs::is_regular_file(st)) throw InputError("view -o '" + out + "': exists and is not a regular file");
  std::ifstream in(out);
  std::string head(512, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (head.find(kGenerator) == std::string::npos)
    throw InputError("view -o '" + out + "': exists and is not a page of cdas view; choose a new file");
}

}  // namespace

ViewSummary write_view(const std::vector<std::string>& paths, const std::string& out) {
  if (paths.empty()) throw InputError("view: no trace given");
  for (const auto& p : paths)
    if (std::filesystem::weakly_canonical(p) == std::filesystem::weakly_canonical(out))
      throw InputError("view -o '" + out + "': is one of the traces");
  check_view_output(out);
  std::vector<Trace> traces;
  for (const auto& p : paths) traces.push_back(read_trace(p));
  for (size_t k = 1; k < traces.size(); ++k) {
    for (const auto& [id, trial] : traces[0].trials) {
      auto it = traces[k].trials.find(id);
      if (it == traces[k].trials.end())
        throw InputError("view: trace '" + traces[k].path + "' has no trial " + std::to_string(id) + ", which '" +
                         traces[0].path + "' has (traces of the same trials are shown side by side)");
      if (trial_identity(it->second.header) != trial_identity(trial.header))
        throw InputError("view: trial " + std::to_string(id) + " of '" + traces[k].path + "' is not the trial of '" +
                         traces[0].path + "' (its grid, targets, starts or seed differ)");
    }
    if (traces[k].trials.size() != traces[0].trials.size())
      throw InputError("view: '" + traces[k].path + "' holds trials that '" + traces[0].path + "' does not");
  }
  nlohmann::json data;
  data["schema"] = "cdas.view/1";
  ViewSummary summary;
  for (const auto& t : traces) summary.policies.push_back(t.policy);
  data["policies"] = summary.policies;
  nlohmann::json ids = nlohmann::json::array(), trials = nlohmann::json::object();
  for (const auto& [id, trial] : traces[0].trials) {
    ids.push_back(id);
    nlohmann::json per_policy = nlohmann::json::array();
    for (const auto& t : traces) per_policy.push_back(payload(t.trials.at(id)));  // parsed by the page when shown
    trials[std::to_string(id)] = per_policy;
  }
  data["trial_ids"] = ids;
  data["trials"] = trials;
  std::string text = data.dump();
  // Inside <script>: "</" would end the element; "<\/" is the same JSON string.
  for (size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 3)) text.replace(at, 2, "<\\/");
  std::string page = kViewerHtml;
  const std::string slot = "/*CDAS_VIEW_DATA*/";
  const size_t at = page.find(slot);
  if (at == std::string::npos) throw std::logic_error("viewer.html has no data slot");
  page.replace(at, slot.size(), text);
  write_file_atomic(out, page);
  summary.trials = static_cast<int>(ids.size());
  summary.bytes = page.size();
  return summary;
}

}  // namespace cdas
