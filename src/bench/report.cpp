#include "bench/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace cdas {

std::vector<double> time_calls(const std::function<void()>& fn, int warmup, int reps, double min_rep_s) {
  using clock = std::chrono::steady_clock;
  for (int i = 0; i < warmup; ++i) fn();
  // Calls per repetition: from one timed call, enough to last min_rep_s.
  long calls = 1;
  if (min_rep_s > 0) {
    const auto t0 = clock::now();
    fn();
    const double one = std::chrono::duration<double>(clock::now() - t0).count();
    if (one < min_rep_s) calls = std::max(1L, static_cast<long>(std::ceil(min_rep_s / std::max(one, 1e-9))));
  }
  std::vector<double> out;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = clock::now();
    for (long c = 0; c < calls; ++c) fn();
    out.push_back(std::chrono::duration<double>(clock::now() - t0).count() / static_cast<double>(calls));
  }
  return out;
}

nlohmann::ordered_json describe_cpu() {
  nlohmann::ordered_json j;
  std::string model = "unknown";
  std::ifstream f("/proc/cpuinfo");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  j["cpu"] = model;
  j["cores"] = std::thread::hardware_concurrency();
  return j;
}

namespace {

std::string fmt_g3(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", d);
  return buf;
}

std::string cell(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (d != 0 && std::abs(d) < 1) return fmt_g3(d);
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(std::abs(d) >= 100 ? 1 : 2);
    o << d;
    return o.str();
  }
  return v.dump();
}

std::vector<std::string> columns(const std::vector<nlohmann::ordered_json>& rows) {
  std::vector<std::string> cols;
  for (const auto& row : rows)
    for (auto it = row.begin(); it != row.end(); ++it)
      if (std::find(cols.begin(), cols.end(), it.key()) == cols.end()) cols.push_back(it.key());
  return cols;
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string value(const nlohmann::ordered_json& row, const std::string& c) {
  return row.contains(c) ? cell(row.at(c)) : std::string();
}

void csv_table(std::ostringstream& o, const std::vector<nlohmann::ordered_json>& rows) {
  const auto cols = columns(rows);
  for (size_t i = 0; i < cols.size(); ++i) o << (i ? "," : "") << csv_escape(cols[i]);
  o << "\n";
  for (const auto& row : rows) {
    for (size_t i = 0; i < cols.size(); ++i) o << (i ? "," : "") << csv_escape(value(row, cols[i]));
    o << "\n";
  }
}

// X_mean and X_std become one column "X" showing "mean ± std".
void md_table(std::ostringstream& o, const std::vector<nlohmann::ordered_json>& rows) {
  const auto cols = columns(rows);
  auto ends = [](const std::string& s, const std::string& suffix) {
    return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  std::vector<std::string> shown;
  for (const auto& c : cols) {
    if (ends(c, "_std") && std::find(cols.begin(), cols.end(), c.substr(0, c.size() - 4) + "_mean") != cols.end()) continue;
    shown.push_back(c);
  }
  o << "|";
  for (const auto& c : shown) o << " " << (ends(c, "_mean") ? c.substr(0, c.size() - 5) : c) << " |";
  o << "\n|";
  for (size_t i = 0; i < shown.size(); ++i) o << "---|";
  o << "\n";
  for (const auto& row : rows) {
    o << "|";
    for (const auto& c : shown) {
      std::string v = value(row, c);
      if (ends(c, "_mean") && !v.empty()) {
        const std::string sd = value(row, c.substr(0, c.size() - 5) + "_std");
        if (!sd.empty()) v += " ± " + sd;
      }
      o << " " << v << " |";
    }
    o << "\n";
  }
}

}  // namespace

std::string render_report(const BenchReport& r, const std::string& format) {
  std::ostringstream o;
  if (format == "json") {
    nlohmann::ordered_json j;
    j["machine"] = r.machine;
    if (!r.config.is_null()) j["config"] = r.config;
    j["rows"] = r.rows;
    if (!r.profile.empty()) j["profile"] = r.profile;
    return j.dump(2) + "\n";
  }
  if (format == "csv") {
    for (auto it = r.machine.begin(); it != r.machine.end(); ++it) o << "# " << it.key() << ": " << cell(it.value()) << "\n";
    csv_table(o, r.rows);
    if (!r.profile.empty()) {
      o << "\n";
      csv_table(o, r.profile);
    }
    return o.str();
  }
  if (format == "md") {
    for (auto it = r.machine.begin(); it != r.machine.end(); ++it) o << "- " << it.key() << ": " << cell(it.value()) << "\n";
    o << "\n";
    md_table(o, r.rows);
    if (!r.profile.empty()) {
      o << "\n";
      md_table(o, r.profile);
    }
    return o.str();
  }
  throw std::invalid_argument("bench output format: expected md, csv or json, got '" + format + "'");
}

}  // namespace cdas
