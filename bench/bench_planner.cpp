// Planner throughput (Google Benchmark) with the shipped checkpoints: the trajectory model's
// forward, the guidance gradient, and whole decisions; and, one thread, the U-Net's 3x3 convolutions
// (cdas's direct one against torch::conv2d) and its fused group norm + Mish. Run: build/bin/bench_planner
#include <ATen/CPUGeneratorImpl.h>
#include <benchmark/benchmark.h>

#include "planner/diffusion_planner.h"
#include "models/checkpoint.h"
#include "models/compute.h"
#include "models/direct_conv.h"
#include "models/flops.h"
#include "models/layers.h"

#ifndef CDAS_SOURCE_DIR
#define CDAS_SOURCE_DIR "."
#endif

using namespace cdas;

namespace {

std::string ckpt(const std::string& name) { return std::string(CDAS_SOURCE_DIR) + "/checkpoints/" + name; }

const char* setting(int64_t grid) { return grid == 1 ? "1x16_sigma0.0625" : "8x8_sigma0.0625"; }

void BM_TrajectoryForward(benchmark::State& state) {
  set_compute_threads(static_cast<int>(state.range(2)));
  PlanModel m = load_model(ckpt(std::string(setting(state.range(0))) + "_trajectory"), "trajectory");
  const auto& s = m.spec;
  const int64_t N = state.range(1);
  torch::NoGradGuard g;
  auto states = torch::rand({N, 2, s.rows, s.cols}), x = torch::randn({N, s.horizon, s.rows, s.cols});
  auto t = torch::full({N}, 10.0f);
  for (auto _ : state) benchmark::DoNotOptimize(m.forward(states, x, t));
  const double flops = forward_flops_per_sample(m) * static_cast<double>(N);
  state.counters["GFLOP/s"] = benchmark::Counter(flops * static_cast<double>(state.iterations()) / 1e9, benchmark::Counter::kIsRate);
  state.counters["MFLOP/sample"] = forward_flops_per_sample(m) / 1e6;
}

// Layout variants of the same forward (measure channels-last and the oneDNN path): range(3) = 0
// contiguous NCHW with oneDNN on (the default), 1 channels-last weights and inputs, 2 oneDNN off
// (ATen's own im2col + GEMM convolution).
void BM_TrajectoryLayout(benchmark::State& state) {
  set_compute_threads(static_cast<int>(state.range(2)));
  PlanModel m = load_model(ckpt(std::string(setting(state.range(0))) + "_trajectory"), "trajectory");
  const auto& s = m.spec;
  const int64_t N = state.range(1);
  const int64_t variant = state.range(3);
  torch::NoGradGuard g;
  auto states = torch::rand({N, 2, s.rows, s.cols}), x = torch::randn({N, s.horizon, s.rows, s.cols});
  if (variant == 1) {
    for (auto& p : m.module->parameters())
      if (p.dim() == 4) p.set_data(p.contiguous(torch::MemoryFormat::ChannelsLast));
    states = states.contiguous(torch::MemoryFormat::ChannelsLast);
    x = x.contiguous(torch::MemoryFormat::ChannelsLast);
  }
  const bool mkldnn = at::globalContext().userEnabledMkldnn();
  if (variant == 2) at::globalContext().setUserEnabledMkldnn(false);
  auto t = torch::full({N}, 10.0f);
  for (auto _ : state) benchmark::DoNotOptimize(m.forward(states, x, t));
  at::globalContext().setUserEnabledMkldnn(mkldnn);
  state.counters["GFLOP/s"] = benchmark::Counter(forward_flops_per_sample(m) * static_cast<double>(N) *
                                                     static_cast<double>(state.iterations()) / 1e9,
                                                 benchmark::Counter::kIsRate);
}

void BM_GuidanceGradient(benchmark::State& state) {
  set_compute_threads(static_cast<int>(state.range(2)));
  const std::string name = setting(state.range(0));
  PlanModel traj = load_model(ckpt(name + "_trajectory"), "trajectory");
  PlanModel value = load_model(ckpt(name + "_return"), "return");
  const auto& s = traj.spec;
  const int64_t N = state.range(1);
  SamplerOptions o;
  o.samples = static_cast<int>(N);
  GuidedSampler sampler(traj, value, std::nullopt, o);
  torch::NoGradGuard g;
  auto states = torch::rand({N, 2, s.rows, s.cols}), x = torch::randn({N, s.horizon, s.rows, s.cols});
  for (auto _ : state) benchmark::DoNotOptimize(sampler.guidance_gradient(states, x));
  state.counters["MFLOP/sample(fwd)"] = forward_flops_per_sample(value) / 1e6;
}

void BM_Decision(benchmark::State& state) {
  set_compute_threads(static_cast<int>(state.range(3)));
  const std::string name = setting(state.range(0));
  auto models = std::make_shared<PlannerModels>();
  models->trajectory = load_model(ckpt(name + "_trajectory"), "trajectory");
  models->value = load_model(ckpt(name + "_return"), "return");
  const auto& s = models->trajectory.spec;
  const ActionTable actions(Grid{s.rows, s.cols}, s.fov_depth);
  SamplerOptions o;
  o.samples = static_cast<int>(state.range(1));
  o.steps = static_cast<int>(state.range(2));
  DiffusionPlannerPolicy p(models, actions, o, 1.0);
  const KalmanBelief b(s.rows * s.cols, s.sigma);
  const CostModel cost;
  Rng rng(1);
  for (auto _ : state) {
    const AgentView v{actions, b, cost, 0, 1, 0, 0.0, 0};
    benchmark::DoNotOptimize(p.decide(v, rng));
  }
  const auto& t = p.timing();
  const double total = t.trajectory_s + t.guidance_s + t.other_s;
  state.counters["trajectory_share"] = total > 0 ? t.trajectory_s / total : 0;
  state.counters["guidance_share"] = total > 0 ? t.guidance_s / total : 0;
}

void BM_Gemm(benchmark::State& state) {
  set_compute_threads(static_cast<int>(state.range(0)));
  auto a = torch::randn({1024, 1024}), b = torch::randn({1024, 1024});
  for (auto _ : state) benchmark::DoNotOptimize(torch::matmul(a, b));
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * 1024 * 1024 * 1024 * static_cast<double>(state.iterations()) / 1e9,
                                                 benchmark::Counter::kIsRate);
}

// One 3x3 convolution (padding 1) of 50 plans at the 8x8 U-Net's shapes, one thread: range(0) =
// in channels, range(1) = out channels, range(2) = side (8 or 4), range(3) = 1 cdas's direct
// convolution, 0 torch::conv2d (oneDNN; ONEDNN_MAX_CPU_ISA caps it).
void BM_Convolution(benchmark::State& state) {
  set_compute_threads(1);
  Conv2dShape s;
  s.in_channels = state.range(0);
  s.out_channels = state.range(1);
  s.height = s.width = state.range(2);
  s.kernel_h = s.kernel_w = 3;
  s.pad_h = s.pad_w = 1;
  const int64_t B = 50;
  torch::NoGradGuard g;
  const auto x = torch::randn({B, s.in_channels, s.height, s.width});
  const auto w = torch::randn({s.out_channels, s.in_channels, 3, 3}), b = torch::randn({s.out_channels});
  auto y = torch::empty({B, s.out_channels, s.height, s.width});
  std::vector<float> scratch(conv2d_direct_scratch(s));
  for (auto _ : state) {
    if (state.range(3))
      conv2d_direct(s, x.data_ptr<float>(), w.data_ptr<float>(), b.data_ptr<float>(), y.data_ptr<float>(), 0, B, scratch.data());
    else
      y = torch::conv2d(x, w, b, 1, 1);
    benchmark::DoNotOptimize(y.data_ptr<float>());
  }
  const double flops = 2.0 * static_cast<double>(B * s.out_channels * s.in_channels * 9 * s.height * s.width);
  state.counters["GFLOP/s"] = benchmark::Counter(flops * static_cast<double>(state.iterations()) / 1e9, benchmark::Counter::kIsRate);
}

// group_norm_mish without gradients (FiLM scale and shift shared by the batch), one thread:
// 50 plans, range(0) channels in 8 groups, range(1) cells.
void BM_GroupNormMish(benchmark::State& state) {
  set_compute_threads(1);
  const int64_t C = state.range(0), S = state.range(1);
  torch::nn::GroupNorm norm(8, C);
  torch::NoGradGuard g;
  const auto x = torch::randn({50, C, S, 1});
  const auto scale = torch::randn({1, C}).expand({50, C}), shift = torch::randn({1, C}).expand({50, C});
  for (auto _ : state) benchmark::DoNotOptimize(group_norm_mish(x, *norm, scale, shift, {}));
}

}  // namespace

// args: in channels, out channels, side, direct (1) or torch::conv2d (0)
BENCHMARK(BM_Convolution)->Args({16, 16, 8, 1})->Args({16, 16, 8, 0})->Args({32, 32, 4, 1})->Args({32, 32, 4, 0})
    ->Args({32, 16, 8, 1})->Args({32, 16, 8, 0})->Args({64, 32, 4, 1})->Args({64, 32, 4, 0})->Unit(benchmark::kMicrosecond);
// args: channels, cells
BENCHMARK(BM_GroupNormMish)->Args({16, 64})->Args({32, 16})->Unit(benchmark::kMicrosecond);
// args: grid (1 = 1x16, 8 = 8x8), N, threads
BENCHMARK(BM_Gemm)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TrajectoryForward)->Args({1, 1000, 1})->Args({1, 1000, 2})->Args({8, 100, 1})->Args({8, 100, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
// args: grid, N, threads, variant (0 default, 1 channels-last, 2 oneDNN off)
BENCHMARK(BM_TrajectoryLayout)->Args({8, 100, 1, 0})->Args({8, 100, 1, 1})->Args({8, 100, 1, 2})->Args({1, 1000, 1, 0})->Args({1, 1000, 1, 1})->Args({1, 1000, 1, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GuidanceGradient)->Args({1, 1000, 1})->Args({1, 1000, 2})->Args({8, 100, 1})->Args({8, 100, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
// args: grid, N, steps, threads
BENCHMARK(BM_Decision)->Args({1, 1000, 16, 1})->Args({1, 1000, 16, 2})->Args({8, 100, 32, 1})->Args({8, 100, 32, 2})->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();
BENCHMARK_MAIN();
