// One design query through robogan's installed public API: load a model file into an aligned
// buffer, encode a terrain of the training distribution, ask for the most probable design
// within limits taken from live-style module counts (robogan::can) and a --max-style text.
// Prints "DESIGN PROBABILITY" of the top design; exit 0, 1 on failure, 2 on usage.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string_view>

#include "robogan/can/limits.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/model_file.hpp"
#include "robogan/runtime/sampler.hpp"
#include "robogan/terrain.hpp"

using namespace robogan;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: robogan_consumer MODEL.rgm TERRAIN_SEED LIMITS\n");
    return 2;
  }
  ModuleLimits limits;
  std::string_view where;
  if (parse_module_limits(argv[3], &limits, &where) != LimitsParseError::kOk) {
    std::fprintf(stderr, "robogan_consumer: limits \"%s\": expected e.g. leg=2,wheel=4,legwheel=0\n", argv[3]);
    return 2;
  }
  // The same limits as counts heard on a bus: robogan::can's conversion gives them back.
  can::TypeCounts heard{};
  for (Module m : {Module::kLeg, Module::kWheel, Module::kLegWheel})
    heard[static_cast<int>(m)] = static_cast<std::uint8_t>(limits.limit(m) < 6 ? limits.limit(m) : 6);
  limits = can::to_module_limits(heard);

  std::size_t size = 0;
  runtime::Status s = runtime::model_file_size(argv[1], &size);
  auto storage = std::make_unique<std::uint8_t[]>(size + 16);
  std::uint8_t* bytes = storage.get() + (16 - reinterpret_cast<std::uintptr_t>(storage.get()) % 16) % 16;
  if (s == runtime::Status::kOk) s = runtime::read_model_file(argv[1], bytes, size, &size);
  runtime::Model model;
  if (s == runtime::Status::kOk) s = model.load(bytes, size);
  if (s != runtime::Status::kOk) {
    std::fprintf(stderr, "robogan_consumer: %s: %s\n", argv[1], runtime::to_string(s));
    return 1;
  }
  const int samples = 64;
  const std::size_t arena_bytes = model.arena_bytes(samples);
  auto arena_storage = std::make_unique<std::uint8_t[]>(arena_bytes + 16);
  void* arena = arena_storage.get() + (16 - reinterpret_cast<std::uintptr_t>(arena_storage.get()) % 16) % 16;
  runtime::Sampler sampler;
  s = sampler.init(model, arena, arena_bytes, samples);
  const HeightMap map = rasterize(terrain_from_seed(std::strtoull(argv[2], nullptr, 10)));
  if (s == runtime::Status::kOk) s = sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY);
  runtime::QueryOptions q;
  q.samples = samples;
  q.limits = limits;
  runtime::RankedDesign best[1];
  int written = 0;
  if (s == runtime::Status::kOk) s = sampler.query(q, best, 1, &written);
  if (s != runtime::Status::kOk || written != 1) {
    std::fprintf(stderr, "robogan_consumer: query failed: %s\n", runtime::to_string(s));
    return 1;
  }
  std::printf("%s %.9g\n", to_string(best[0].design).c_str(), best[0].probability);
  return 0;
}
