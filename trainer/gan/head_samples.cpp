#include "gan/head_samples.hpp"

#include "sim/simulation.hpp"

#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace robogan::gan {

namespace {
constexpr std::uint64_t kTerrainStream = 1;
constexpr std::uint64_t kDesignStream = 2;
constexpr const char* kIdentityPrefix = "# j: ";
constexpr const char* kSpecPrefix = "# head samples: ";
constexpr const char* kHeader = "terrain_seed,design,j_m";
}  // namespace

bool same_data_set(const HeadChunkSpec& a, const HeadChunkSpec& b) {
  return a.seed == b.seed && a.terrains == b.terrains && a.designs_per_terrain == b.designs_per_terrain;
}

std::string spec_text(const HeadChunkSpec& s) {
  return "--seed " + std::to_string(s.seed) + " --chunk-terrains " + std::to_string(s.terrains) + " --designs-per-terrain " +
         std::to_string(s.designs_per_terrain);
}

std::uint64_t head_terrain_seed(std::uint64_t seed, int chunk, int k) {
  const std::uint64_t s = mix_seed(mix_seed(mix_seed(seed, kTerrainStream), static_cast<std::uint64_t>(chunk)),
                                   static_cast<std::uint64_t>(k));
  return (1ull << 63) | (s >> 1);
}

Design draw_sample_design(Rng& rng) {
  Design d;
  const bool mostly_one = rng.bernoulli(0.5);
  const auto main_type = static_cast<Module>(rng.below(kModuleTypeCount));
  const double p_main = rng.uniform(0.5, 1.0);
  for (Module& m : d.ports) {
    m = mostly_one && rng.bernoulli(p_main) ? main_type : static_cast<Module>(rng.below(kModuleTypeCount));
  }
  return d;
}

std::vector<HeadSample> chunk_jobs(const HeadChunkSpec& spec) {
  std::vector<HeadSample> jobs;
  Rng rng(mix_seed(mix_seed(spec.seed, kDesignStream), static_cast<std::uint64_t>(spec.chunk)));
  for (int k = 0; k < spec.terrains; ++k) {
    const std::uint64_t t = head_terrain_seed(spec.seed, spec.chunk, k);
    for (int i = 0; i < spec.designs_per_terrain; ++i) jobs.push_back({t, draw_sample_design(rng), 0.0});
  }
  return jobs;
}

std::string chunk_file_name(int chunk) {
  char name[64];
  std::snprintf(name, sizeof name, "head-samples-%05d.csv", chunk);
  return name;
}

std::string chunk_csv(const HeadChunkSpec& spec, const std::string& j_identity, const std::vector<HeadSample>& rows) {
  std::string out = kIdentityPrefix + j_identity + "\n";
  char line[160];
  std::snprintf(line, sizeof line, "%sseed %" PRIu64 ", chunk %d, terrains %d, designs %d\n", kSpecPrefix, spec.seed,
                spec.chunk, spec.terrains, spec.designs_per_terrain);
  out += line;
  out += std::string(kHeader) + "\n";
  for (const HeadSample& r : rows) {
    std::snprintf(line, sizeof line, "%" PRIu64 ",%s,%.6f\n", r.terrain_seed, to_string(r.design).c_str(), r.j_m);
    out += line;
  }
  return out;
}

HeadChunk parse_chunk_csv(const std::string& text, const std::string& source) {
  HeadChunk c;
  std::istringstream in(text);
  std::string line;
  auto fail = [&](int n, const std::string& what) {
    throw std::runtime_error(source + ":" + std::to_string(n) + ": " + what);
  };
  if (!std::getline(in, line) || line.rfind(kIdentityPrefix, 0) != 0) fail(1, "expected \"# j: <J identity>\"");
  c.j_identity = line.substr(std::string(kIdentityPrefix).size());
  if (!std::getline(in, line) || line.rfind(kSpecPrefix, 0) != 0) fail(2, "expected \"# head samples: ...\"");
  if (std::sscanf(line.c_str() + std::string(kSpecPrefix).size(), "seed %" SCNu64 ", chunk %d, terrains %d, designs %d",
                  &c.spec.seed, &c.spec.chunk, &c.spec.terrains, &c.spec.designs_per_terrain) != 4) {
    fail(2, "expected \"# head samples: seed S, chunk C, terrains T, designs D\"");
  }
  if (c.spec.chunk < 0 || c.spec.terrains < 1 || c.spec.designs_per_terrain < 1)
    fail(2, "chunk, terrains and designs must be a chunk number and counts of at least 1");
  if (!std::getline(in, line) || line != kHeader) fail(3, std::string("expected the header \"") + kHeader + "\"");
  int n = 3;
  while (std::getline(in, line)) {
    ++n;
    HeadSample r;
    char design[16] = {};
    int used = 0;
    if (std::sscanf(line.c_str(), "%" SCNu64 ",%15[^,],%lf%n", &r.terrain_seed, design, &r.j_m, &used) != 3 ||
        static_cast<std::size_t>(used) != line.size() || !std::isdigit(static_cast<unsigned char>(line[0]))) {
      fail(n, "expected terrain_seed,design,j_m");
    }
    if (!std::isfinite(r.j_m) || std::fabs(r.j_m) > sim::kMaxPlausibleJ_m) fail(n, "j_m is not a J in metres");
    // Rows come in terrain order, designs_per_terrain each: the seed must be the one the chunk drew
    // (also catches a seed beyond 2^64, which sscanf saturates).
    const int k = static_cast<int>(c.rows.size()) / c.spec.designs_per_terrain;
    if (k >= c.spec.terrains || r.terrain_seed != head_terrain_seed(c.spec.seed, c.spec.chunk, k))
      fail(n, "terrain_seed " + line.substr(0, line.find(',')) + " is not terrain " + std::to_string(k) + " of this chunk");
    std::string err;
    const auto d = parse_design(design, &err);
    if (!d) fail(n, err);
    r.design = *d;
    c.rows.push_back(r);
  }
  if (c.rows.size() != static_cast<std::size_t>(c.spec.terrains) * static_cast<std::size_t>(c.spec.designs_per_terrain)) {
    fail(n, std::to_string(c.rows.size()) + " rows, the header promises " +
                std::to_string(c.spec.terrains * c.spec.designs_per_terrain));
  }
  return c;
}

}  // namespace robogan::gan
