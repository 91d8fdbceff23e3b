// Field runtime speed: one design request (encode the terrain, 64 latent samples, module limits,
// top 5) on one core, with the default architecture, the paper's, the inventory-conditioned one
// and one with a performance head (random weights: speed does not depend on their values). Counters: arena_bytes, model_bytes.
//   build/release/tests/bench_runtime --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "model_fixtures.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/sampler.hpp"
#include "robogan/terrain.hpp"

namespace {

using namespace robogan;

struct Setup {
  explicit Setup(const GeneratorWeights& w) : file(model_file_bytes(w)) {
    if (model.load(file.data(), file.size()) != runtime::Status::kOk) std::abort();
    arena.emplace(std::string(model.arena_bytes(64), '\0'));
    if (sampler.init(model, arena->data(), arena->size(), 64) != runtime::Status::kOk) std::abort();
    const HeightMap m = rasterize(terrain_from_seed(7));
    map.assign(m.begin(), m.end());
    parse_module_limits("leg=2,wheel=4,legwheel=0", &limits, nullptr);
  }
  testing::AlignedBytes file;
  runtime::Model model;
  std::optional<testing::AlignedBytes> arena;
  runtime::Sampler sampler;
  std::vector<float> map;
  ModuleLimits limits;
};

enum class Kind { kPaper, kConditioned, kHead };

Setup& setup(Kind kind = Kind::kPaper) {
  static Setup paper(testing::random_default_generator(1)), inventory(testing::random_conditioned_generator(1)),
      head(testing::random_headed_generator(1));
  return kind == Kind::kConditioned ? inventory : kind == Kind::kHead ? head : paper;
}

void counters(benchmark::State& state, Kind kind = Kind::kPaper) {
  state.counters["arena_bytes"] = static_cast<double>(setup(kind).model.arena_bytes(64));
  state.counters["model_bytes"] = static_cast<double>(setup(kind).file.size());
}

void query(benchmark::State& state, runtime::ConstraintMode mode, bool limited, Kind kind = Kind::kPaper, int hedge = 0) {
  Setup& s = setup(kind);
  runtime::QueryOptions q;
  q.samples = 64;
  q.mode = mode;
  q.hedge = hedge;
  if (limited) q.limits = s.limits;
  runtime::RankedDesign out[5];
  std::uint64_t seed = 0;
  for (auto _ : state) {
    q.seed = ++seed;
    int n = 0;
    if (s.sampler.encode_terrain(s.map.data(), kMapCellsX, kMapCellsY) != runtime::Status::kOk) std::abort();
    if (s.sampler.query(q, out, 5, &n) != runtime::Status::kOk) std::abort();
    benchmark::DoNotOptimize(out);
  }
  counters(state, kind);
}

// The figure of the issue: encode + 64 samples + leg<=2, wheel<=4, legwheel=0 + top 5.
void BM_Query(benchmark::State& state) { query(state, runtime::ConstraintMode::kExact, true); }
void BM_QueryUnlimited(benchmark::State& state) { query(state, runtime::ConstraintMode::kExact, false); }
void BM_QueryFilterFallback(benchmark::State& state) { query(state, runtime::ConstraintMode::kFilterFallback, true); }
// The same request to an inventory-conditioned model (the limits are also its input).
void BM_QueryConditioned(benchmark::State& state) { query(state, runtime::ConstraintMode::kExact, true, Kind::kConditioned); }
// With a performance head (hidden 256): every feasible design scored, beside the generator.
void BM_QueryHead(benchmark::State& state) { query(state, runtime::ConstraintMode::kExact, true, Kind::kHead); }
void BM_QueryHeadUnlimited(benchmark::State& state) { query(state, runtime::ConstraintMode::kExact, false, Kind::kHead); }
// Two of the five answers hedged (README, Hedged answers): a walk over the designs without a type each.
void BM_QueryHeadHedged(benchmark::State& state) { query(state, runtime::ConstraintMode::kExact, false, Kind::kHead, 2); }

void BM_EncodeTerrain(benchmark::State& state) {
  Setup& s = setup();
  for (auto _ : state)
    if (s.sampler.encode_terrain(s.map.data(), kMapCellsX, kMapCellsY) != runtime::Status::kOk) std::abort();
  counters(state);
}

// Start-up check of a model: CRC32, Verifier, shapes, finiteness of every weight.
void BM_LoadModel(benchmark::State& state) {
  Setup& s = setup();
  runtime::Model m;
  for (auto _ : state)
    if (m.load(s.file.data(), s.file.size()) != runtime::Status::kOk) std::abort();
  counters(state);
}

BENCHMARK(BM_Query)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryUnlimited)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryFilterFallback)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryConditioned)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryHead)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryHeadUnlimited)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryHeadHedged)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EncodeTerrain)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LoadModel)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
