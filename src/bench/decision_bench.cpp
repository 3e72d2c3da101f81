#include "bench/decision_bench.h"

#include "core/build_info.h"
#include "core/hash.h"

#include "core/errors.h"
#include "core/files.h"
#include "core/limits.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>
#include <torch/version.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>

#include "config/config.h"
#include "models/bundle.h"
#include "planner/diffusion_planner.h"
#include "sim/policy.h"
#include "models/checkpoint.h"
#include "models/compute.h"
#include "models/cpu_isa.h"
#include "bench/op_profile.h"
#include <ATen/Version.h>
#include "models/flops.h"
#include "models/factory.h"
#include "trainers/family.h"

namespace cdas {

namespace fs = std::filesystem;

void parse_grid(const std::string& text, int& rows, int& cols) {
  const auto x = text.find('x');
  try {
    size_t used = 0;
    if (x == std::string::npos) throw std::invalid_argument("");
    rows = std::stoi(text.substr(0, x), &used);
    if (used != x) throw std::invalid_argument("");
    cols = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--grid: expected ROWSxCOLS such as 8x8, got '" + text + "'");
  }
  if (rows < 1 || cols < 1 || static_cast<long long>(rows) * cols < 2)
    throw std::invalid_argument("--grid: '" + text + "' is too small (at least 1x2)");
  if (rows > 1024 || cols > 1024 || static_cast<long long>(rows) * cols > 65536)
    throw std::invalid_argument("--grid: '" + text + "' is too large (at most 1024 a side and 65,536 cells, e.g. 256x256)");
}

namespace {

struct PaperSetting {
  int samples, steps, rollouts;
  double cast_s, cdas_s;  // the paper's per-decision seconds (CAST on a CPU, CD-AS on a GPU)
};

std::optional<PaperSetting> paper_setting(int rows, int cols) {
  if (rows == 1 && cols == 16) return PaperSetting{10000, 32, 5000, 120.40, 78.68};
  if (rows == 8 && cols == 8) return PaperSetting{100, 32, 25000, 405.47, 132.75};
  return std::nullopt;
}

// The columns that say what a row measured.
nlohmann::ordered_json naming_columns(const std::string& test, const std::string& policy, const std::string& grid,
                                      const std::string& setting, int threads) {
  nlohmann::ordered_json r;
  r["test"] = test;
  r["policy"] = policy;
  r["grid"] = grid;
  r["setting"] = setting;
  r["threads"] = threads;
  return r;
}

// Every row has every column, in one order (null where a column does not apply).
nlohmann::ordered_json make_row(const std::string& test, const std::string& policy, const std::string& grid,
                                const std::string& setting, int threads) {
  nlohmann::ordered_json r = naming_columns(test, policy, grid, setting, threads);
  r["device"] = "cpu";
  r["weights"] = nullptr;
  r["reps"] = nullptr;
  r["ms_mean"] = nullptr;
  r["ms_std"] = nullptr;
  r["GFLOP/s"] = nullptr;
  r["% GEMM peak"] = nullptr;
  r["peak MB"] = nullptr;
  r["paper (s)"] = nullptr;
  r["speed-up"] = nullptr;
  return r;
}

std::string blas_name() {
  using GetConfig = char* (*)();
  if (auto f = reinterpret_cast<GetConfig>(dlsym(RTLD_DEFAULT, "openblas_get_config"))) return std::string("OpenBLAS ") + f();
  return "unknown (not OpenBLAS)";
}

double gemm_gflops(int threads, int reps, std::vector<double>* samples) {
  set_compute_threads(threads);
  torch::NoGradGuard g;
  const int64_t n = 1024;
  auto a = torch::randn({n, n}), b = torch::randn({n, n}), c = torch::empty({n, n});
  *samples = time_calls([&] { torch::mm_out(c, a, b); }, 2, reps, 0.2);
  return 2.0 * static_cast<double>(n * n * n) / summarize(*samples).min / 1e9;
}

// A model of `family` for a grid: the shipped checkpoint <dir>/<grid>_sigma<sigma>_<family> when
// present, else an untrained model of a shipped checkpoint's sizes (the same grid kind, else
// 8x8 at sigma 1/16), written as a bundle into `scratch`; `trained` is cleared then.
std::string bench_model(const std::string& dir, int rows, int cols, double sigma, const std::string& family,
                        const std::string& scratch, bool& trained, int gat_radius = -1) {
  const std::string grid = std::to_string(rows) + "x" + std::to_string(cols);
  auto path = [&](const std::string& g, double sg) {
    return (fs::path(dir) / fmt::format("{}_sigma{}_{}", g, sg, family)).string();
  };
  const std::string own = path(grid, sigma);
  if (fs::exists(own)) return own;
  trained = false;
  for (const std::string& tmpl : {path(rows == 1 ? "1x16" : "8x8", sigma), path("8x8", 0.0625)}) {
    if (!fs::exists(tmpl)) continue;
    ModelSpec spec = read_checkpoint_meta(tmpl).spec;
    spec.rows = rows;
    spec.cols = cols;
    if (spec.family == "iql") spec.actions = ActionTable(Grid{rows, cols}, spec.fov_depth).size();
    if (spec.arch == "gat" && gat_radius >= 0) spec.gat.radius = gat_radius;
    torch::manual_seed(0);
    const std::string out = (fs::path(scratch) / (grid + "_" + family)).string();
    write_bundle(out, make_model(spec), BundleSource{"untrained, sizes of " + tmpl, 0, "{}"});
    return out;
  }
  throw InputError("bench: no checkpoint '" + own + "', and no shipped '" + family +
                           "' checkpoint to take an untrained model's sizes from (--checkpoints)");
}

// The three planner models for a grid.
struct PlannerPaths {
  std::string trajectory, value, distance;
  bool trained = true;
};

PlannerPaths planner_paths(const std::string& dir, int rows, int cols, double sigma, const std::string& scratch,
                           int gat_radius) {
  PlannerPaths p;
  p.trajectory = bench_model(dir, rows, cols, sigma, "trajectory", scratch, p.trained);
  p.value = bench_model(dir, rows, cols, sigma, "return", scratch, p.trained, gat_radius);
  p.distance = bench_model(dir, rows, cols, sigma, "distance", scratch, p.trained, gat_radius);
  return p;
}

// Points a learned baseline's checkpoint keys at the grid's models; returns whether all are trained.
bool baseline_models(Config& c, const std::string& name, const std::string& dir, double sigma, const std::string& scratch) {
  bool trained = true;
  const int r = c.grid.rows, k = c.grid.cols;
  if (name == "iql") c.iql.checkpoint = bench_model(dir, r, k, sigma, "iql", scratch, trained);
  if (name == "diffusion_policy")
    c.diffusion_policy.checkpoint = bench_model(dir, r, k, sigma, "diffusion_policy", scratch, trained);
  if (name == "diffuser") {
    c.diffuser.trajectory = bench_model(dir, r, k, sigma, "diffuser", scratch, trained);
    c.diffuser.value = bench_model(dir, r, k, sigma, "diffuser_value", scratch, trained);
  }
  return trained;
}

// How a policy's decisions are set up and swept.
enum class BenchKind {
  kPlanner,   // das, cdas: N x steps x threads, the three planner models of the grid
  kCast,      // rollouts
  kBaseline,  // iql, diffusion_policy, diffuser: their models of the grid
  kSearch,    // the other search policies: one setting
};

BenchKind bench_kind(const std::string& policy) {
  if (policy == "das" || policy == "cdas") return BenchKind::kPlanner;
  if (policy == "cast") return BenchKind::kCast;
  if (policy == "iql" || policy == "diffusion_policy" || policy == "diffuser") return BenchKind::kBaseline;
  return BenchKind::kSearch;
}

// One timed decision setting (llama-bench's test instance): a policy on a grid at one setting.
struct BenchInstance {
  std::string policy, grid;
  int rows = 0, cols = 0;
  BenchKind kind = BenchKind::kSearch;
  int samples = 0, steps = 0, rollouts = 0, threads = 1;
};

// The sweeps expanded, in report order: grid, then policy, then the policy's own settings.
std::vector<BenchInstance> expand_instances(const Config& config, const BenchOptions& o,
                                            const std::vector<std::string>& policies, const std::vector<int>& threads) {
  std::vector<BenchInstance> out;
  for (const auto& grid : o.grids) {
    BenchInstance base;
    base.grid = grid;
    parse_grid(grid, base.rows, base.cols);
    if (o.from_config && (base.rows != config.grid.rows || base.cols != config.grid.cols))
      throw std::invalid_argument(fmt::format("--from-config: the config is for a {}x{} grid, --grid names '{}'",
                                              config.grid.rows, config.grid.cols, grid));
    const auto paper = paper_setting(base.rows, base.cols);
    const int samples = o.from_config ? config.planner.samples : paper ? paper->samples : 100;
    const int rollouts = o.from_config ? config.cast.rollouts : paper ? paper->rollouts : 25000;
    for (const auto& name : policies) {
      BenchInstance in = base;
      in.policy = name;
      in.kind = bench_kind(name);
      const int steps = o.from_config ? config.planner.steps_for(name == "cdas") : 32;
      switch (in.kind) {
        case BenchKind::kPlanner:
          for (int n : o.samples.empty() ? std::vector<int>{samples} : o.samples)
            for (int k : o.steps.empty() ? std::vector<int>{steps} : o.steps)
              for (int t : threads) {
                in.samples = n, in.steps = k, in.threads = t;
                out.push_back(in);
              }
          break;
        case BenchKind::kCast:
          for (int r : o.rollouts.empty() ? std::vector<int>{rollouts} : o.rollouts) {
            in.rollouts = r;
            out.push_back(in);
          }
          break;
        default:
          out.push_back(in);  // one core, no settings
      }
    }
  }
  return out;
}

// ATen's "CPU capability usage" line of its build summary (what its vectorised kernels run).
std::string aten_capability() {
  const std::string config = at::show_config(), key = "CPU capability usage: ";
  const auto at = config.find(key);
  if (at == std::string::npos) return "unknown";
  const auto end = config.find('\n', at);
  return config.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
}

nlohmann::ordered_json describe_machine() {
  nlohmann::ordered_json m = describe_cpu();
  m["libtorch"] = TORCH_VERSION;
  m["blas"] = blas_name();
  m["mkldnn"] = at::hasMKLDNN() ? "yes" : "no";
  // The instruction sets of the code that is timed (what caps each: the build's CDAS_KERNEL_ISA,
  // ONEDNN_MAX_CPU_ISA, ATEN_CPU_CAPABILITY, OPENBLAS_CORETYPE).
  m["cpu isa"] = cpu_vector_isa();
  m["cdas kernels"] = kernel_isa();
  m["convolutions"] = convolution_path();
  const char* onednn_cap = std::getenv("ONEDNN_MAX_CPU_ISA");
  m["oneDNN isa"] = onednn_isa() + (onednn_cap ? std::string(" (ONEDNN_MAX_CPU_ISA=") + onednn_cap + ")" : "");
  m["ATen isa"] = aten_capability();
  m["OpenBLAS core"] = openblas_core();
  const BuildInfo& b = build_info();
  m["build"] = b.build_type;
  m["compiler"] = b.compiler;
  m["commit"] = b.commit + (b.dirty == "true" ? " (with uncommitted changes)" : "");
  m["cuda"] = torch::cuda::is_available() ? "available" : "not available";
  return m;
}

// The peak the sampler is compared with: fp32 1024^3 GEMM at each thread count, in this run; a
// row per thread count when `rows` is set.
std::map<int, double> gemm_peaks(const std::vector<int>& threads, int reps, std::vector<nlohmann::ordered_json>* rows) {
  std::map<int, double> peak;
  for (int t : threads) {
    std::vector<double> s;
    peak[t] = gemm_gflops(t, std::max(3, reps), &s);
    if (!rows) continue;
    const auto st = summarize(s);
    auto row = make_row("gemm", "", "", "1024^3 fp32 (torch::mm), best rep", t);
    row["reps"] = st.count;
    row["ms_mean"] = st.mean * 1e3;
    row["ms_std"] = st.stddev * 1e3;
    row["GFLOP/s"] = peak[t];
    rows->push_back(row);
    spdlog::info("bench: gemm, {} threads: {:.1f} GFLOP/s", t, peak[t]);
  }
  return peak;
}

// A grid's world, as every decision of it is timed: a mid-search belief (three seeded looks
// that saw nothing) and the agent at the middle action's cell.
struct BenchWorld {
  BenchWorld(const Config& base, int rows, int cols)
      : config(base),
        actions(Grid{rows, cols}, base.sensing.fov_depth),
        cost{base.cost.cell_size_m, base.cost.speed_mps, base.cost.sensing_s},
        belief(rows * cols, base.sensing.sigma) {
    config.grid.rows = rows;
    config.grid.cols = cols;
    Rng setup(static_cast<std::uint64_t>(config.seed) + 17);
    for (int k = 0; k < 3; ++k) {
      const int a = static_cast<int>(setup.below(static_cast<std::uint64_t>(actions.size())));
      for (int cell : actions.cells(a)) belief.observe(cell, config.sensing.sigma * setup.normal());
    }
    position = actions.action(actions.size() / 2).cell;
  }
  AgentView view() const { return AgentView{actions, belief, cost, 0, 1, position, 0.0, 3}; }

  Config config;  // the base config on this grid
  ActionTable actions;
  CostModel cost;
  KalmanBelief belief;
  int position = 0;
  std::optional<PlannerPaths> planner;  // loaded for the first planner instance of the grid
};

// An instance's config, its setting label and whether its models are trained.
struct InstanceSetup {
  Config config;
  std::string setting, weights;
};

InstanceSetup configure(const BenchInstance& in, BenchWorld& world, const BenchOptions& o, const std::string& scratch) {
  InstanceSetup u{world.config, "", ""};
  Config& pc = u.config;
  switch (in.kind) {
    case BenchKind::kPlanner: {
      if (!world.planner)
        world.planner = o.from_config
                            ? PlannerPaths{pc.planner.trajectory, pc.planner.return_model, pc.planner.distance, true}
                            : planner_paths(o.checkpoints, in.rows, in.cols, pc.sensing.sigma, scratch, o.gat_radius);
      pc.planner.trajectory = world.planner->trajectory;
      pc.planner.return_model = world.planner->value;
      pc.planner.distance = world.planner->distance;
      pc.planner.horizon = 0;
      pc.planner.samples = in.samples;
      pc.planner.steps = in.steps;
      // The sweep's steps are what is timed: a config's per-planner steps (planner.cdas.steps) would hide them.
      pc.planner.das.steps = pc.planner.cdas.steps = 0;
      // `threads` for the planner = sampler workers, each with one LibTorch thread (on these
      // small networks, LibTorch's own intra-op threads gave no gain: see README).
      pc.planner.workers = in.threads;
      // cdas at lambda 0 would be das: time it with the distance gradient.
      if (in.policy == "cdas" && pc.planner.lambda <= 0) pc.planner.lambda = 0.1;
      u.weights = o.from_config ? "config" : world.planner->trained ? "trained" : "untrained";
      break;
    }
    case BenchKind::kCast:
      pc.cast.rollouts = in.rollouts;
      u.setting = fmt::format("depth={} rollouts={}", pc.cast.depth, in.rollouts);
      break;
    case BenchKind::kBaseline:
      if (o.from_config)
        u.weights = "config";
      else
        u.weights = baseline_models(pc, in.policy, o.checkpoints, pc.sensing.sigma, scratch) ? "trained" : "untrained";
      if (in.policy == "diffusion_policy")
        u.setting = fmt::format("N=1 steps={} n_action_steps=1", pc.diffusion_policy.steps);
      if (in.policy == "diffuser")
        u.setting = fmt::format("N={} steps={} guide={}", pc.diffuser.samples, pc.diffuser.steps, pc.diffuser.n_guide_steps);
      pc.diffusion_policy.n_action_steps = 1;  // time a fresh plan at every decision
      break;
    case BenchKind::kSearch:
      break;
  }
  return u;
}

// The planner's time split into its parts, over `decisions` calls, with the GFLOP/s of each and
// of the whole decision (set on `row`).
std::vector<nlohmann::ordered_json> planner_split(const DiffusionPlannerPolicy& planner, const BenchInstance& in,
                                                  const InstanceSetup& u, const SamplerTiming& before, double all_s,
                                                  long decisions, double mean_s, double peak,
                                                  nlohmann::ordered_json& row) {
  const auto& m = planner.models();
  const int steps = planner.sampler().schedule().size();
  const double N = in.samples;
  const double f_traj = forward_flops_per_sample(m.trajectory), f_val = forward_flops_per_sample(m.value);
  const double f_dist = m.distance && u.config.planner.lambda > 0 ? forward_flops_per_sample(*m.distance) : 0.0;
  // The trajectory model's condition is computed once per worker's slice (shared_condition_flops).
  // A gradient costs about 3 forwards (forward + backward through activations and weights).
  const double f_cond = shared_condition_flops(m.trajectory);
  const double slices = std::min<double>(N, std::max(1, u.config.planner.workers));
  const double traj = steps * (N * (f_traj - f_cond) + slices * f_cond);
  const double guide = steps * N * 3.0 * (f_val + f_dist), select = N * f_val;
  row["GFLOP/s"] = (traj + guide + select) / mean_s / 1e9;
  row["% GEMM peak"] = 100.0 * row["GFLOP/s"].get<double>() / peak;
  // Split of the decisions made here (all of them, warm-up included, to match all_s).
  const SamplerTiming& after = planner.timing();
  const double n_dec = static_cast<double>(decisions);
  const double traj_s = (after.trajectory_s - before.trajectory_s) / n_dec;
  const double guide_s = (after.guidance_s - before.guidance_s) / n_dec;
  const double other_s = all_s / n_dec - traj_s - guide_s;
  std::vector<nlohmann::ordered_json> parts;
  for (const auto& [part, secs, flops] : {std::tuple<std::string, double, double>{"trajectory forward", traj_s, traj},
                                         {"guidance gradient", guide_s, guide},
                                         {"decode + rank + noise", other_s, select}}) {
    auto r = make_row("decision: " + part, in.policy, in.grid, u.setting, in.threads);
    r["weights"] = row["weights"];
    r["reps"] = decisions;
    r["ms_mean"] = secs * 1e3;
    r["GFLOP/s"] = secs > 0 ? flops / secs / 1e9 : 0.0;
    r["% GEMM peak"] = 100.0 * r["GFLOP/s"].get<double>() / peak;
    parts.push_back(r);
  }
  return parts;
}

// The columns that name a profiled call: what was profiled, over how many calls.
nlohmann::ordered_json profile_head(const std::string& policy, const std::string& grid, const std::string& setting,
                                    int threads, int calls) {
  nlohmann::ordered_json head = naming_columns("profile", policy, grid, setting, threads);
  head["decisions"] = calls;
  return head;
}

// The operator split of `calls` more calls of fn: a row per (phase, operator) with its calls and
// self time per call, summed over threads; operators under `min_share` of the operator time as
// one row; then the operator total and the wall time per call.
std::vector<nlohmann::ordered_json> profile_calls(const std::function<void()>& fn, int calls,
                                                  const nlohmann::ordered_json& head, double min_share) {
  OpProfiler profiler;
  double wall_s = 0;
  for (int i = 0; i < calls; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const auto ops = profiler.results();
  double total_s = 0;
  for (const auto& op : ops) total_s += op.self_s;
  const double n = std::max(1, calls);
  std::vector<nlohmann::ordered_json> rows;
  auto row = [&](const std::string& phase, const std::string& op, const nlohmann::ordered_json& calls_per, double secs,
                 bool share) {
    auto r = head;
    r["phase"] = phase;
    r["operator"] = op;
    r["calls"] = calls_per;
    r["ms"] = secs / n * 1e3;
    r["% of operators"] = share && total_s > 0 ? nlohmann::ordered_json(100.0 * secs / total_s) : nlohmann::ordered_json();
    rows.push_back(r);
  };
  int64_t rest_calls = 0, rest_ops = 0;
  double rest_s = 0;
  for (const auto& op : ops) {
    if (total_s > 0 && op.self_s / total_s < min_share) {
      rest_calls += op.calls, rest_s += op.self_s, ++rest_ops;
      continue;
    }
    row(op.phase, op.op, static_cast<double>(op.calls) / n, op.self_s, true);
  }
  if (rest_ops > 0) row("", fmt::format("{} other operators", rest_ops), static_cast<double>(rest_calls) / n, rest_s, true);
  std::map<std::string, double> phase_s;
  for (const auto& op : ops) phase_s[op.phase] += op.self_s;
  for (const auto& [phase, secs] : phase_s) row(phase, "all operators of the phase", nlohmann::ordered_json(), secs, true);
  row("", "all operators (CPU time, summed over threads)", nlohmann::ordered_json(), total_s, true);
  row("", "the call (wall time)", 1.0, wall_s, false);
  return rows;
}

// Times one instance: its row, then (for the planner) the rows of its parts.
std::vector<nlohmann::ordered_json> time_instance(const BenchInstance& in, BenchWorld& world, const PolicyRegistry& registry,
                                                  const BenchOptions& o, const std::string& scratch, double peak,
                                                  std::vector<nlohmann::ordered_json>& profile) {
  reset_peak_memory();  // the row's peak covers its policy's set-up (models loaded) and its decisions
  InstanceSetup u = configure(in, world, o, scratch);
  auto policy = registry.create(in.policy, PolicyContext{u.config, world.actions});  // the planner's sets one LibTorch thread
  const auto* planner = dynamic_cast<const DiffusionPlannerPolicy*>(policy.get());
  if (planner) {
    const SamplerOptions& so = planner->sampler().options();
    const std::string sampler = so.sampler == SamplerKind::kDdim ? fmt::format(" ddim(eta {})", so.eta) : "";
    u.setting = fmt::format("N={} steps={}{} H={} rank={}", in.samples, planner->sampler().schedule().size(), sampler,
                            planner->sampler().horizon(), describe_ranking(planner->ranking()));
  }
  Rng rng(static_cast<std::uint64_t>(world.config.seed) + 1);
  spdlog::info("bench: {} on {} {} ({} threads)", in.policy, in.grid, u.setting, in.threads);
  const SamplerTiming before = planner ? planner->timing() : SamplerTiming{};
  const AgentView view = world.view();
  long decisions = 0;
  double all_s = 0;  // every call, warm-up included: the planner's split covers the same calls
  const auto samples = time_calls(
      [&] {
        const auto t0 = std::chrono::steady_clock::now();
        policy->decide(view, rng);
        all_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++decisions;
      },
      o.warmup, o.reps, in.kind == BenchKind::kPlanner ? 0.0 : o.min_rep_s);
  const auto st = summarize(samples);
  auto row = make_row("decision", in.policy, in.grid, u.setting, in.threads);
  row["weights"] = u.weights;
  row["reps"] = st.count;
  row["ms_mean"] = st.mean * 1e3;
  row["ms_std"] = st.stddev * 1e3;
  if (const double mb = peak_memory_mb(); mb > 0) row["peak MB"] = mb;
  std::vector<nlohmann::ordered_json> parts;
  if (planner) parts = planner_split(*planner, in, u, before, all_s, decisions, st.mean, peak, row);
  const auto paper = paper_setting(in.rows, in.cols);
  const bool at_paper = paper && ((in.policy == "cast" && in.rollouts == paper->rollouts && u.config.cast.depth == 2) ||
                                  (in.policy == "cdas" && in.samples == paper->samples && in.steps == paper->steps));
  if (at_paper) {
    const double paper_s = in.policy == "cast" ? paper->cast_s : paper->cdas_s;
    row["paper (s)"] = paper_s;
    row["speed-up"] = paper_s / st.mean;
  }
  spdlog::info("bench: {} on {}: {:.3f} ms +- {:.3f}", in.policy, in.grid, st.mean * 1e3, st.stddev * 1e3);
  parts.insert(parts.begin(), row);
  if (o.profile) {
    const auto head = profile_head(in.policy, in.grid, u.setting, in.threads, o.reps);
    for (auto& r : profile_calls([&] { policy->decide(view, rng); }, o.reps, head, o.profile_min_share))
      profile.push_back(std::move(r));
  }
  return parts;
}

// One training step of the grid's trajectory U-Net, as `cdas train` runs it for the trajectory family
// (zero_grad, noised loss, backward, gradient clip, AdamW; no EMA): the model of the grid's
// checkpoint spec with fresh weights, on a fixed batch of synthetic windows.
std::vector<nlohmann::ordered_json> time_training(const Config& base, const std::string& grid, int rows, int cols,
                                                  int threads, const BenchOptions& o, const std::string& scratch,
                                                  std::vector<nlohmann::ordered_json>& profile) {
  bool trained = true;
  const std::string path = o.from_config ? base.planner.trajectory
                                         : bench_model(o.checkpoints, rows, cols, base.sensing.sigma, "trajectory", scratch, trained);
  const ModelSpec spec = load_model(path, "trajectory").spec;
  set_compute_threads(threads);
  torch::manual_seed(static_cast<std::uint64_t>(base.seed));
  PlanModel model = make_model(spec);
  model.module->train();
  TrainLayerConfig c = base;
  c.train.model = "trajectory";
  c.diffusion.steps = spec.diffusion_steps;
  c.diffusion.schedule = spec.schedule;
  c.diffusion.prediction = spec.prediction;
  const auto family = make_family(c);
  torch::optim::AdamW optimizer = make_optimizer(*family, model, c.train);
  const int64_t B = o.train_batch;
  at::Generator gen = at::detail::createCPUGenerator(static_cast<std::uint64_t>(base.seed));
  PlanWindow batch;
  const double var = spec.sigma * spec.sigma;
  batch.state = torch::stack({torch::rand({B, rows, cols}, gen), torch::rand({B, rows, cols}, gen) * var + 1e-3 * var}, 1);
  batch.plan = torch::randint(0, 2, {B, spec.horizon * spec.frame_channels, rows, cols}, gen).mul_(2).sub_(1).to(torch::kFloat32);
  batch.position = torch::randint(0, rows * cols, {B}, gen);
  const auto step = [&] { family->train_step(model, batch, gen, optimizer, c.train.grad_clip); };
  const auto samples = time_calls(step, o.warmup, o.reps, 0.0);
  const auto st = summarize(samples);
  const std::string setting = fmt::format("trajectory unet batch={} params={}", B, parameter_count(model));
  auto row = make_row("train", "", grid, setting, threads);
  row["weights"] = trained ? "shipped spec, fresh weights" : "untrained spec";
  row["reps"] = st.count;
  row["ms_mean"] = st.mean * 1e3;
  row["ms_std"] = st.stddev * 1e3;
  row["samples/s"] = static_cast<double>(B) / st.mean;
  spdlog::info("bench: train on {}: {:.1f} ms per step, {:.0f} samples/s", grid, st.mean * 1e3, B / st.mean);
  if (o.profile) {
    const auto head = profile_head("train", grid, setting, threads, o.reps);
    for (auto& r : profile_calls(step, o.reps, head, o.profile_min_share)) profile.push_back(std::move(r));
  }
  return {row};
}

}  // namespace

BenchReport run_bench(const Config& base, const PolicyRegistry& registry, const BenchOptions& o) {
  for (const auto& t : o.tests)
    if (t != "gemm" && t != "decision" && t != "train")
      throw std::invalid_argument("--tests: expected gemm, decision or train, got '" + t + "'");
  const auto has_test = [&](const std::string& t) { return std::find(o.tests.begin(), o.tests.end(), t) != o.tests.end(); };
  const std::vector<std::string> policies = o.policies.empty() ? registry.names() : o.policies;
  for (const auto& p : policies)
    if (!registry.contains(p)) throw std::invalid_argument("--policies: no policy '" + p + "' (see `cdas policies`)");
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::vector<int> threads = o.threads.empty() ? std::vector<int>{cores} : o.threads;
  const std::vector<BenchInstance> instances = expand_instances(base, o, policies, threads);

  BenchReport report;
  report.machine = describe_machine();
  // The config the rows were built from: its source and the fingerprint of its resolved form in every
  // format, the resolved config itself in JSON.
  const std::string yaml = base.to_yaml();
  report.machine["config"] = base.source;
  report.machine["config_fnv1a"] = fnv1a64_hex(yaml);
  report.config = nlohmann::ordered_json::parse(base.to_json());
  // The peak is measured for the gemm rows, or for the planner rows' "% GEMM peak".
  const bool planners = std::any_of(instances.begin(), instances.end(),
                                    [](const BenchInstance& in) { return in.kind == BenchKind::kPlanner; });
  std::map<int, double> peak;
  if (has_test("gemm") || (has_test("decision") && planners))
    peak = gemm_peaks(threads, o.reps, has_test("gemm") ? &report.rows : nullptr);
  if (!has_test("decision") && !has_test("train")) return report;

  remove_stale_scratch(fs::temp_directory_path().string(), "cdas_bench_");  // left by killed runs
  const std::string scratch = (fs::temp_directory_path() / ("cdas_bench_" + std::to_string(::getpid()))).string();
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{scratch};

  if (has_test("train"))
    for (const auto& g : o.grids) {
      int rows = 0, cols = 0;
      parse_grid(g, rows, cols);
      for (int t : threads)
        for (auto& row : time_training(base, g, rows, cols, t, o, scratch, report.profile)) report.rows.push_back(row);
    }
  if (!has_test("decision")) return report;
  std::map<std::string, std::unique_ptr<BenchWorld>> worlds;  // by grid
  for (const auto& in : instances) {
    auto& world = worlds[in.grid];
    if (!world) world = std::make_unique<BenchWorld>(base, in.rows, in.cols);
    const auto gemm = peak.find(in.threads);  // the planner's thread counts; the others run on one core, unrated
    const double gemm_peak = gemm == peak.end() ? 0.0 : gemm->second;
    for (auto& row : time_instance(in, *world, registry, o, scratch, gemm_peak, report.profile))
      report.rows.push_back(row);
  }
  return report;
}

}  // namespace cdas
