#include "robogan/terrain.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "robogan/random.hpp"

namespace robogan {

TerrainParams draw_terrain_params(std::uint64_t seed) {
  using D = TerrainDistribution;
  Rng rng(mix_seed(seed, 0x7e11a1));
  TerrainParams p;
  p.seed = seed;
  p.max_height_m = rng.uniform(0.0, D::kMaxHeightCeiling_m);
  p.min_spacing_m = rng.uniform(D::kSpacingMin_m, D::kSpacingMax_m);
  p.min_height_fraction = D::kMinHeightFraction;
  p.block_side_min_m = D::kBlockSideMin_m;
  p.block_side_max_m = D::kBlockSideMax_m;
  return p;
}

Terrain generate_terrain(const TerrainParams& params) {
  using D = TerrainDistribution;
  Terrain t;
  t.params = params;
  if (params.flat || params.max_height_m <= 0.0) return t;
  Rng rng(mix_seed(params.seed, 0xb10c5));
  // Dart throwing: a fixed number of candidate centres, each kept when it is at least
  // min_spacing from every kept centre. A fixed count keeps it deterministic and bounded.
  const double area = (D::kFieldXMax_m - D::kFieldXMin_m) * (D::kFieldYMax_m - D::kFieldYMin_m);
  const double spacing = std::max(params.min_spacing_m, 0.05);
  const int attempts = static_cast<int>(std::min(200000.0, 30.0 * area / (spacing * spacing)));
  const double spacing2 = spacing * spacing;
  for (int a = 0; a < attempts; ++a) {
    const double x = rng.uniform(D::kFieldXMin_m, D::kFieldXMax_m);
    const double y = rng.uniform(D::kFieldYMin_m, D::kFieldYMax_m);
    const double sx = rng.uniform(params.block_side_min_m, params.block_side_max_m);
    const double sy = rng.uniform(params.block_side_min_m, params.block_side_max_m);
    const double h = rng.uniform(params.min_height_fraction * params.max_height_m, params.max_height_m);
    bool far = true;
    for (const Block& b : t.blocks) {
      const double dx = b.x_m - x, dy = b.y_m - y;
      if (dx * dx + dy * dy < spacing2) { far = false; break; }
    }
    if (!far) continue;
    // Keep the start area (x < kFieldXMin_m - 0.3 m) clear of block edges.
    if (x - sx / 2 < D::kFieldXMin_m - 0.3) continue;
    t.blocks.push_back({x, y, sx, sy, h});
  }
  return t;
}

std::string validate_terrain(const Terrain& t) {
  constexpr double kMaxCoord_m = 100.0, kMaxSide_m = 20.0, kMaxHeight_m = 2.0;
  if (t.blocks.size() > kMaxTerrainBlocks)
    return "too many blocks (" + std::to_string(t.blocks.size()) + " > " + std::to_string(kMaxTerrainBlocks) + ")";
  for (std::size_t i = 0; i < t.blocks.size(); ++i) {
    const Block& b = t.blocks[i];
    const std::string where = "block " + std::to_string(i) + ": ";
    for (double v : {b.x_m, b.y_m, b.size_x_m, b.size_y_m, b.height_m}) {
      if (!std::isfinite(v)) return where + "non-finite number";
    }
    if (std::abs(b.x_m) > kMaxCoord_m || std::abs(b.y_m) > kMaxCoord_m) return where + "centre farther than 100 m";
    if (b.size_x_m <= 0 || b.size_y_m <= 0) return where + "sides must be positive";
    if (b.size_x_m > kMaxSide_m || b.size_y_m > kMaxSide_m) return where + "side longer than 20 m";
    if (b.height_m < 0) return where + "negative height";
    if (b.height_m > kMaxHeight_m) return where + "height above 2 m";
  }
  return {};
}

namespace {
constexpr int kSub = 4;  // sub-samples per cell side
double height_at(const std::vector<Block>& blocks, double x, double y) {
  double h = 0.0;
  for (const Block& b : blocks) {
    if (std::abs(x - b.x_m) <= b.size_x_m / 2 && std::abs(y - b.y_m) <= b.size_y_m / 2) h = std::max(h, b.height_m);
  }
  return h;
}
}  // namespace

HeightMap rasterize(const Terrain& t) {
  using G = HeightMapGeometry;
  HeightMap map{};
  for (int iy = 0; iy < G::kCellsY; ++iy) {
    for (int ix = 0; ix < G::kCellsX; ++ix) {
      double sum = 0.0;
      for (int sy = 0; sy < kSub; ++sy) {
        for (int sx = 0; sx < kSub; ++sx) {
          const double x = G::kXMin_m + G::kCell_m * (ix + (sx + 0.5) / kSub);
          const double y = G::kYMin_m + G::kCell_m * (iy + (sy + 0.5) / kSub);
          sum += height_at(t.blocks, x, y);
        }
      }
      map[static_cast<std::size_t>(iy * G::kCellsX + ix)] = static_cast<float>(sum / (kSub * kSub));
    }
  }
  return map;
}

std::vector<Block> blocks_from_height_map(const HeightMap& map) {
  using G = HeightMapGeometry;
  std::vector<Block> blocks;
  for (int iy = 0; iy < G::kCellsY; ++iy) {
    for (int ix = 0; ix < G::kCellsX; ++ix) {
      const float h = map[static_cast<std::size_t>(iy * G::kCellsX + ix)];
      if (h <= 0.0f) continue;
      blocks.push_back({G::kXMin_m + G::kCell_m * (ix + 0.5), G::kYMin_m + G::kCell_m * (iy + 0.5), G::kCell_m,
                        G::kCell_m, static_cast<double>(h)});
    }
  }
  return blocks;
}

Terrain mirror(const Terrain& t) {
  Terrain m = t;
  for (Block& b : m.blocks) b.y_m = -b.y_m;
  return m;
}

std::uint64_t terrain_id(const Terrain& t) {
  // FNV-1a over the blocks' bit patterns; -0.0 and 0.0 are the same place.
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto feed = [&h](double v) {
    if (v == 0.0) v = 0.0;
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) {
      h ^= (bits >> (8 * i)) & 0xffu;
      h *= 0x100000001b3ull;
    }
  };
  feed(static_cast<double>(t.blocks.size()));
  for (const Block& b : t.blocks) {
    feed(b.x_m); feed(b.y_m); feed(b.size_x_m); feed(b.size_y_m); feed(b.height_m);
  }
  return h;
}

double max_block_height_m(const Terrain& t) {
  double h = 0.0;
  for (const Block& b : t.blocks) h = std::max(h, b.height_m);
  return h;
}

}  // namespace robogan
