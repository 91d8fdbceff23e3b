// No heap after start-up: every malloc, calloc, realloc, aligned allocation and operator new
// of this process is counted (glibc's allocator does the work), and reading a model file into
// a caller buffer, loading it, initialising the sampler, encoding terrains and thousands of
// queries must not add one. Own binary, without sanitizers (they replace malloc themselves).
#include <gtest/gtest.h>

#include <ostream>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <new>

#include "model_fixtures.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/model_file.hpp"
#include "robogan/runtime/sampler.hpp"
#include "robogan/terrain.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> g_allocations{0};
void count() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

extern "C" {
void* malloc(std::size_t n) { count(); return __libc_malloc(n); }
void* calloc(std::size_t a, std::size_t b) { count(); return __libc_calloc(a, b); }
void* realloc(void* p, std::size_t n) { count(); return __libc_realloc(p, n); }
void* aligned_alloc(std::size_t a, std::size_t n) { count(); return __libc_memalign(a, n); }
void* memalign(std::size_t a, std::size_t n) { count(); return __libc_memalign(a, n); }
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count();
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  count();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  count();
  if (void* p = __libc_memalign(static_cast<std::size_t>(a), n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace robogan {
namespace {

using runtime::Status;

TEST(RuntimeNoHeap, TheCounterSeesAllocations) {
  // A control: the hooks are live in this binary (volatile keeps the call from being elided).
  void* (*volatile allocate)(std::size_t) = std::malloc;
  const long before = g_allocations.load();
  void* p = allocate(64);
  std::string s(1000, 'x');
  EXPECT_GE(g_allocations.load() - before, 2);
  std::free(p);
}

// The paper's model, the inventory-conditioned one and one with a performance head.
enum class Kind { kPaper, kConditioned, kHead };
const char* kind_name(Kind k) { return k == Kind::kPaper ? "paper" : k == Kind::kConditioned ? "conditioned" : "head"; }
void PrintTo(Kind k, std::ostream* os) { *os << kind_name(k); }
class RuntimeNoHeapModels : public ::testing::TestWithParam<Kind> {};

TEST_P(RuntimeNoHeapModels, LoadAndAThousandQueriesAllocateNothing) {
  // Start-up, allowed to allocate: the model file, its buffer, the arena, the terrains.
  // One file per model kind: ctest runs the two cases at once.
  const std::string path = ::testing::TempDir() + "/runtime_no_heap_test-" + kind_name(GetParam()) + ".rgm";
  std::ofstream(path, std::ios::binary) << model_file_bytes(GetParam() == Kind::kConditioned ? testing::random_conditioned_generator(21)
                                                            : GetParam() == Kind::kHead      ? testing::random_headed_generator(21)
                                                                                             : testing::random_default_generator(21));
  constexpr int kMaxSamples = 64;
  // Every (limits, mode, hedge) combination 16 times or more, every terrain more than twice, and
  // every sample count: under qemu-user (CI's cross tests) 3,000 queries took a minute a model.
  constexpr int kQueries = 1000;
  std::vector<std::vector<float>> maps;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const HeightMap m = rasterize(terrain_from_seed(seed));
    maps.emplace_back(m.begin(), m.end());
  }
  testing::AlignedBytes file_buffer(std::string(1 << 20, '\0'));
  testing::AlignedBytes arena(std::string(1 << 20, '\0'));
  ModuleLimits limits[3];
  ASSERT_EQ(parse_module_limits("leg=2,wheel=4,legwheel=0", &limits[1], nullptr), LimitsParseError::kOk);
  ASSERT_EQ(parse_module_limits("leg=1,wheel=1", &limits[2], nullptr), LimitsParseError::kOk);
  runtime::Model model;
  runtime::Sampler sampler;
  runtime::RankedDesign out[5];

  const long before = g_allocations.load();
  // Everything from here on is the field computer's running life.
  std::size_t size = 0;
  Status worst = runtime::read_model_file(path.c_str(), file_buffer.data(), file_buffer.size(), &size);
  if (worst == Status::kOk) worst = model.load(file_buffer.data(), size);
  if (worst == Status::kOk && model.arena_bytes(kMaxSamples) > arena.size()) worst = Status::kArenaTooSmall;
  if (worst == Status::kOk) worst = sampler.init(model, arena.data(), arena.size(), kMaxSamples);
  int queries = 0, designs = 0;
  for (int i = 0; i < kQueries && worst == Status::kOk; ++i) {
    if (i % 100 == 0) worst = sampler.encode_terrain(maps[static_cast<std::size_t>(i / 100) % maps.size()].data(), kMapCellsX, kMapCellsY);
    runtime::QueryOptions q;
    q.seed = static_cast<std::uint64_t>(i);
    q.limits = limits[i % 3];
    q.mode = i % 5 == 4 ? runtime::ConstraintMode::kFilterFallback : runtime::ConstraintMode::kExact;
    q.samples = 8 + i % (kMaxSamples - 7);
    q.hedge = i % 4;  // hedged answers too (one more query per hedge on a model without a head)
    int n = 0;
    if (worst == Status::kOk) worst = sampler.query(q, out, 5, &n);
    ++queries;
    designs += n;
  }
  // A failing load (corrupt byte) takes no heap either.
  file_buffer.data()[100] ^= 1;
  runtime::Model broken;
  const Status corrupt = broken.load(file_buffer.data(), size);
  const long allocations = g_allocations.load() - before;

  ASSERT_EQ(worst, Status::kOk) << runtime::status_name(worst);
  EXPECT_EQ(corrupt, Status::kCrcMismatch);
  EXPECT_EQ(queries, kQueries);
  EXPECT_GT(designs, kQueries);
  EXPECT_EQ(allocations, 0) << "heap allocations during load and queries";
}

INSTANTIATE_TEST_SUITE_P(PaperConditionedAndHead, RuntimeNoHeapModels,
                         ::testing::Values(Kind::kPaper, Kind::kConditioned, Kind::kHead),
                         [](const ::testing::TestParamInfo<Kind>& i) { return std::string(kind_name(i.param)); });

}  // namespace
}  // namespace robogan
