// Speed of one 20-s evaluation on one core (the simulator's goal: <= 20 ms, median).
// Run: build/release/tests/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "sim/simulation.hpp"

namespace {

using namespace robogan;

// Designs spanning the body counts: legs (rigid knees: 1 body each), wheels, leg-wheels (2).
const char* kDesigns[] = {"llllll", "wwwwww", "bbbbbb", "lwblwb", "lnllnl"};

void BM_Evaluate20s(benchmark::State& state) {
  const Design d = *parse_design(kDesigns[state.range(0)]);
  const Terrain t = terrain_from_seed(static_cast<std::uint64_t>(state.range(1)));
  sim::SimConfig cfg;
  cfg.early_stops = false;  // always the full 20 s
  for (auto _ : state) benchmark::DoNotOptimize(sim::simulate(d, t, cfg).distance_m);
  state.SetLabel(kDesigns[state.range(0)]);
  state.counters["sim_x_realtime"] = benchmark::Counter(cfg.duration_s * static_cast<double>(state.iterations()),
                                                        benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Evaluate20s)->ArgsProduct({{0, 1, 2, 3, 4}, {3}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
