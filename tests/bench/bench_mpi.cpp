// Evaluations per second through the batch evaluators, local and across MPI ranks.
//   BM_Local: ProcessPoolEvaluator with one worker process, the single-machine path;
//   BM_Mpi:   MpiEvaluator on rank 0, the other ranks evaluating (skipped with one rank).
// Arg: simulated seconds per episode (1 episode per J). With one worker rank (-np 2) against one
// local worker, the difference in time per evaluation is the MPI path's overhead; the 0.1-s
// episodes make it visible, the 1-s ones show it against real work.
// Run: mpirun --oversubscribe -np N build/release/tests/bench_mpi --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true   (N = 1, 2, 3; as root add --allow-run-as-root)
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/mpi_evaluator.hpp"

namespace {

using namespace robogan;

constexpr int kJobs = 512;

sim::SimConfig config_for(benchmark::State& state) {
  sim::SimConfig c;
  c.duration_s = static_cast<double>(state.range(0)) / 10.0;
  sim::set_episodes(c, 1);
  return c;
}

void run(benchmark::State& state, sim::Evaluator& evaluator) {
  const Terrain t = terrain_from_seed(3);
  std::vector<sim::EvalJob> jobs;
  for (int i = 0; i < kJobs; ++i) jobs.push_back({design_from_index(i * 8), &t});  // every 8th design
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.evaluate(jobs).data());
  state.SetItemsProcessed(state.iterations() * kJobs);
  state.counters["workers"] = evaluator.workers();
}

void BM_Local(benchmark::State& state) {
  sim::ProcessPoolEvaluator pool(config_for(state), 1);
  run(state, pool);
}
BENCHMARK(BM_Local)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Mpi(benchmark::State& state) {
  if (sim::world_size() < 2) {
    state.SkipWithError("needs mpirun -np 2 or more");
    return;
  }
  sim::MpiEvaluator mpi(config_for(state));
  run(state, mpi);
}
BENCHMARK(BM_Mpi)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (sim::launched_by_mpi() && sim::mpi_init(&argc, &argv) != 0) return sim::mpi_worker_loop();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  sim::mpi_finish();
  return 0;
}
