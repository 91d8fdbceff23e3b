// Speed of the simulator on one core.
//   BM_Episode:    one 20-s episode, early stops off (the unit of physics cost);
//   BM_Evaluation: one J as the trainer gets it: the 8-episode ensemble, early stops on.
//   BM_EpisodeLearned: BM_Episode driven by the learned controller (its network's cost is the
//     difference; every parameter random, so every correction is nonzero);
//   BM_PolicyForward: one control step of the modular network for a six-limb design;
//   BM_EpisodeAcrossDesigns: full 20-s episodes of 32 seeded uniform designs, the mix that
//     exhaustive search and a random population see; counters give the median and slowest
//     design (ms per episode), the time per iteration their sum.
// Run: build/release/tests/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "robogan/random.hpp"
#include "sim/learned_controller.hpp"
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

std::shared_ptr<sim::ModularPolicy> random_policy() {
  auto p = std::make_shared<sim::ModularPolicy>();
  Rng rng(3);
  for (double& v : p->parameters()) v = 0.3 * rng.normal();
  return p;
}

void BM_EpisodeLearned(benchmark::State& state) {
  const Design d = *parse_design(kDesigns[state.range(0)]);
  const Terrain t = terrain_from_seed(static_cast<std::uint64_t>(state.range(1)));
  sim::SimConfig cfg;
  cfg.early_stops = false;
  sim::LearnedController controller(random_policy());
  for (auto _ : state) benchmark::DoNotOptimize(sim::simulate_episode(d, t, cfg, controller).distance_m);
  state.SetLabel(kDesigns[state.range(0)]);
}
BENCHMARK(BM_EpisodeLearned)->ArgsProduct({{0, 1, 2, 3, 4}, {3}})->Unit(benchmark::kMillisecond);

void BM_PolicyForward(benchmark::State& state) {
  const Design d = *parse_design("lwblwb");
  const auto policy = random_policy();
  sim::GroundHeight ground;
  ground.set(terrain_from_seed(3));
  sim::RobotState s;
  s.chassis_pos_m = {2.0, 0.0, 0.25};
  const sim::PolicyInputs in = sim::policy_inputs(d, s, sim::TripodGait{}, 0.5, ground);
  std::array<sim::ModularPolicy::NodeVector, kPortCount> out;
  for (auto _ : state) {
    policy->forward(d, in.chassis, in.limbs, out);
    benchmark::DoNotOptimize(out[0].data());
  }
}
BENCHMARK(BM_PolicyForward)->Unit(benchmark::kMicrosecond);

void BM_Evaluation(benchmark::State& state) {
  const Design d = *parse_design(kDesigns[state.range(0)]);
  const Terrain t = terrain_from_seed(static_cast<std::uint64_t>(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(sim::simulate(d, t).distance_m);
  state.SetLabel(kDesigns[state.range(0)]);
}
BENCHMARK(BM_Evaluation)->ArgsProduct({{0, 1, 2, 3, 4}, {3}})->Unit(benchmark::kMillisecond);

void BM_EpisodeAcrossDesigns(benchmark::State& state) {
  constexpr int kSample = 32;
  Rng rng(7);
  std::vector<Design> designs;
  for (int i = 0; i < kSample; ++i) designs.push_back(design_from_index(static_cast<int>(rng.below(kDesignCount))));
  const Terrain t = terrain_from_seed(static_cast<std::uint64_t>(state.range(0)));
  sim::SimConfig cfg;
  cfg.early_stops = false;
  sim::TripodController controller;
  std::vector<double> ms(kSample);
  double median_sum_ms = 0, max_sum_ms = 0;
  for (auto _ : state) {
    for (int i = 0; i < kSample; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(sim::simulate_episode(designs[static_cast<std::size_t>(i)], t, cfg, controller).distance_m);
      ms[static_cast<std::size_t>(i)] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    std::sort(ms.begin(), ms.end());
    median_sum_ms += (ms[kSample / 2 - 1] + ms[kSample / 2]) / 2;
    max_sum_ms += ms.back();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["design_median_ms"] = median_sum_ms / n;
  state.counters["design_max_ms"] = max_sum_ms / n;
}
BENCHMARK(BM_EpisodeAcrossDesigns)->Arg(3)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
