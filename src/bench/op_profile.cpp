#include "bench/op_profile.h"

#include <ATen/record_function.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace cdas {

namespace {

using clock_type = std::chrono::steady_clock;

struct Frame {
  std::string key;  // op name, with shapes for convolutions
  const char* phase;
  clock_type::time_point start;
  double children_s = 0;
};

struct Totals {
  int64_t calls = 0;
  double self_s = 0;
};

std::mutex g_mutex;
std::map<std::pair<std::string, std::string>, Totals>* g_totals = nullptr;
thread_local std::vector<Frame> t_stack;

std::string shape(const c10::IValue& v) {
  if (!v.isTensor()) return "?";
  std::string s = "[";
  const auto sizes = v.toTensor().sizes();
  for (size_t i = 0; i < sizes.size(); ++i) s += (i ? "," : "") + std::to_string(sizes[i]);
  return s + "]";
}

std::unique_ptr<at::ObserverContext> on_start(const at::RecordFunction& fn) {
  Frame f;
  f.key = fn.name();
  if (f.key.find("convolution") != std::string::npos && fn.num_inputs() >= 2) {
    const auto in = fn.inputs();
    f.key += " " + shape(in[0]) + " * " + shape(in[1]);
  }
  if (!t_stack.empty())
    f.phase = t_stack.back().phase;
  else if (fn.scope() == at::RecordScope::BACKWARD_FUNCTION)
    f.phase = "backward";
  else if (c10::InferenceMode::is_enabled())
    f.phase = "forward (inference)";
  else if (torch::GradMode::is_enabled())
    f.phase = "forward (autograd)";
  else
    f.phase = "forward (no grad)";
  // The autograd engine names its outer frame "autograd::engine::evaluate_function: X"; X's own frame
  // follows, so the outer one is the backward phase's marker.
  if (f.key.rfind("autograd::", 0) == 0) f.phase = "backward";
  f.start = clock_type::now();
  t_stack.push_back(std::move(f));
  return nullptr;
}

void on_end(const at::RecordFunction& /*fn*/, at::ObserverContext* /*ctx*/) {
  if (t_stack.empty()) return;  // an operator that began before the profiler did
  Frame f = std::move(t_stack.back());
  t_stack.pop_back();
  const double total = std::chrono::duration<double>(clock_type::now() - f.start).count();
  if (!t_stack.empty()) t_stack.back().children_s += total;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_totals) return;
  auto& t = (*g_totals)[{f.phase, f.key}];
  t.calls += 1;
  t.self_s += total - f.children_s;
}

at::CallbackHandle g_handle = 0;

}  // namespace

OpProfiler::OpProfiler() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_totals) throw std::logic_error("OpProfiler: one profiler at a time");
  g_totals = new std::map<std::pair<std::string, std::string>, Totals>();
  g_handle = at::addGlobalCallback(at::RecordFunctionCallback(on_start, on_end).needsInputs(true));
}

OpProfiler::~OpProfiler() {
  at::removeCallback(g_handle);
  std::lock_guard<std::mutex> lock(g_mutex);
  delete g_totals;
  g_totals = nullptr;
}

std::vector<OpTime> OpProfiler::results() const {
  std::vector<OpTime> out;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    for (const auto& [key, t] : *g_totals) out.push_back({key.first, key.second, t.calls, t.self_s});
  }
  std::sort(out.begin(), out.end(), [](const OpTime& a, const OpTime& b) { return a.self_s > b.self_s; });
  return out;
}

}  // namespace cdas
