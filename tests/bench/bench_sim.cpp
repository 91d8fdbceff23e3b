// Speed of the simulator on one core.
//   BM_Episode:    one 20-s episode, early stops off (the unit of physics cost);
//   BM_Evaluation: one J as the trainer gets it: the 8-episode ensemble, early stops on.
// Run: build/release/tests/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "sim/simulation.hpp"

namespace {

using namespace robogan;

// Designs spanning the body counts: legs (rigid knees: 1 body each), wheels, leg-wheels (2).
const char* kDesigns[] = {"llllll", "wwwwww", "bbbbbb", "lwblwb", "lnllnl"};

void BM_Episode(benchmark::State& state) {
  const Design d = *parse_design(kDesigns[state.range(0)]);
  const Terrain t = terrain_from_seed(static_cast<std::uint64_t>(state.range(1)));
  sim::SimConfig cfg;
  cfg.early_stops = false;  // always the full 20 s
  sim::TripodController controller;
  for (auto _ : state) benchmark::DoNotOptimize(sim::simulate_episode(d, t, cfg, controller).distance_m);
  state.SetLabel(kDesigns[state.range(0)]);
  state.counters["x_realtime"] =
      benchmark::Counter(cfg.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Episode)->ArgsProduct({{0, 1, 2, 3, 4}, {3}})->Unit(benchmark::kMillisecond);

void BM_Evaluation(benchmark::State& state) {
  const Design d = *parse_design(kDesigns[state.range(0)]);
  const Terrain t = terrain_from_seed(static_cast<std::uint64_t>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(sim::simulate(d, t).distance_m);
  state.SetLabel(kDesigns[state.range(0)]);
}
BENCHMARK(BM_Evaluation)->ArgsProduct({{0, 1, 2, 3, 4}, {3}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
