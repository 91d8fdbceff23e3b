// libFuzzer target for the model loader. The first input byte picks what the rest is:
//   even: a whole .rgm file, checked as is (header, length, CRC, everything after);
//   odd:  a FlatBuffer payload, sealed with a correct header first, so that the fuzzer gets
//         past the CRC into the Verifier and the shape checks.
// A model that loads is then run: one encode and a constrained query on a fixed terrain.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "robogan/model_format.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/sampler.hpp"
#include "robogan/terrain.hpp"

namespace {
constexpr std::size_t kMaxInput = std::size_t{1} << 20;
constexpr std::size_t kArenaBytes = std::size_t{16} << 20;
alignas(16) std::uint8_t g_file[kMaxInput + robogan::kModelHeaderBytes];
alignas(16) std::uint8_t g_arena[kArenaBytes];
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robogan;
  if (size < 1 || size - 1 > kMaxInput) return 0;
  const bool seal = data[0] & 1;
  ++data;
  --size;
  std::size_t file_size = size;
  if (seal) {
    std::memcpy(g_file + kModelHeaderBytes, data, size);
    write_model_header(g_file, g_file + kModelHeaderBytes, static_cast<std::uint32_t>(size));
    file_size += kModelHeaderBytes;
  } else {
    std::memcpy(g_file, data, size);
  }
  runtime::Model model;
  if (model.load(g_file, file_size) != runtime::Status::kOk) {
    if (model.loaded()) std::abort();
    return 0;
  }
  const int samples = 4;
  if (model.arena_bytes(samples) > kArenaBytes) return 0;
  runtime::Sampler sampler;
  if (sampler.init(model, g_arena, kArenaBytes, samples) != runtime::Status::kOk) std::abort();
  static float heights[kMapCells];
  for (int i = 0; i < kMapCells; ++i) heights[i] = static_cast<float>(i % 7) * 0.01f;
  if (sampler.encode_terrain(heights, kMapCellsX, kMapCellsY) != runtime::Status::kOk) std::abort();
  runtime::QueryOptions q;
  q.samples = samples;
  q.limits.set(Module::kLeg, 2);
  q.limits.set(Module::kLegWheel, 0);
  runtime::RankedDesign out[3];
  int n = 0;
  if (sampler.query(q, out, 3, &n) != runtime::Status::kOk || n < 1) std::abort();
  for (int i = 0; i < n; ++i)
    if (!satisfies(out[i].design, q.limits)) std::abort();
  return 0;
}
