// Simulator and search-policy throughput (Google Benchmark). Run: build/bin/bench_sim
// Target: >= 100,000 EIG decisions/s on 8x8 on one core.
#include <benchmark/benchmark.h>

#include "policies/cast.h"
#include "policies/eig.h"
#include "policies/ts.h"
#include "sim/team.h"

using namespace cdas;

namespace {

// A belief in mid-episode: every decision after an update sees one action's cells changed.
template <class P>
void decisions(benchmark::State& state, P make) {
  const int side = static_cast<int>(state.range(0));
  const ActionTable t(Grid{side, side}, 3);
  KalmanBelief b(side * side, 0.0625);
  const CostModel cost;
  Rng rng(1);
  auto policy = make();
  std::vector<double> y(static_cast<size_t>(t.max_cells()), 0.0);
  for (int k = 0; k < 10; ++k) {
    const int a = static_cast<int>(rng.below(static_cast<std::uint64_t>(t.size())));
    b.update(t.cells(a), y.data());
  }
  for (auto _ : state) {
    const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
    const int a = policy->decide(v, rng);
    benchmark::DoNotOptimize(a);
    b.update(t.cells(a), y.data());  // as in an episode: the belief changes between decisions
  }
  state.counters["decisions/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["actions"] = t.size();
}

void BM_EigGaussianDecision(benchmark::State& state) {
  decisions(state, [] { return std::make_unique<EigPolicy>(EigForm::kGaussian); });
}
void BM_EigBernoulliDecision(benchmark::State& state) {
  decisions(state, [] { return std::make_unique<EigPolicy>(EigForm::kBernoulli); });
}
void BM_TsDecision(benchmark::State& state) {
  decisions(state, [] { return std::make_unique<TsPolicy>(TsSampler::kBernoulli); });
}

void BM_KalmanUpdate(benchmark::State& state) {
  const ActionTable t(Grid{8, 8}, 3);
  KalmanBelief b(64, 0.0625);
  Rng rng(2);
  std::vector<double> y(12);
  for (auto& v : y) v = 0.0625 * rng.normal();
  int a = 0;
  for (auto _ : state) {
    b.update(t.cells(a), y.data());
    a = (a + 37) % t.size();
    benchmark::ClobberMemory();
  }
  state.counters["updates/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_EpisodeEig8x8(benchmark::State& state) {
  const ActionTable t(Grid{8, 8}, 3);
  TeamSettings s;
  const TeamSimulator sim(t, s);
  Rng rng(3);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const Scenario sc = sample_scenario(t.grid(), 1, 1, rng);
    EigPolicy p(EigForm::kGaussian);
    std::vector<Policy*> team{&p};
    benchmark::DoNotOptimize(sim.run(sc, team, 64, seed++));
  }
  state.counters["episodes/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// CAST at the paper's settings: depth 2, 5000 rollouts on 1x16 and 25000 on 8x8 (args: rows,
// cols, rollouts), from a belief a few measurements into an episode.
void BM_CastDecision(benchmark::State& state) {
  const ActionTable t(Grid{static_cast<int>(state.range(0)), static_cast<int>(state.range(1))}, 3);
  KalmanBelief b(t.grid().cells(), 0.0625);
  Rng rng(4);
  std::vector<double> y(static_cast<size_t>(t.max_cells()), 0.0);
  for (int k = 0; k < 3; ++k) b.update(t.cells(static_cast<int>(rng.below(static_cast<std::uint64_t>(t.size())))), y.data());
  CostModel cost;
  CastOptions o;
  o.depth = 2;
  o.rollouts = static_cast<int>(state.range(2));
  CastPolicy p(o);
  for (auto _ : state) {
    const AgentView v{t, b, cost, 0, 1, 0, 0.0, 0};
    benchmark::DoNotOptimize(p.decide(v, rng));
  }
  state.counters["rollouts/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * o.rollouts, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_CastDecision)->Args({1, 16, 5000})->Args({8, 8, 25000})->Args({16, 16, 25000})->Args({32, 32, 25000})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EigGaussianDecision)->Arg(8)->Arg(32);
BENCHMARK(BM_EigBernoulliDecision)->Arg(8)->Arg(32);
BENCHMARK(BM_TsDecision)->Arg(8)->Arg(32);
BENCHMARK(BM_KalmanUpdate);
BENCHMARK(BM_EpisodeEig8x8);
BENCHMARK_MAIN();
