// Block terrains: rectangular blocks of random height, size and spacing on flat ground, and the
// fixed-size height map the networks take. No physics here: the runtime uses this too.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace robogan {

// Height map geometry (the authors' simulator's, trainer/sim/PHYSICS.md): 50 x 20 cells of 0.2 m over x in [-1, 9] m, y in [-2, 2] m.
// Cell (ix, iy) covers x in [x_min + ix*cell, x_min + (ix+1)*cell), likewise y; stored row-major
// with x fastest: value index = iy * kMapCellsX + ix.
struct HeightMapGeometry {
  static constexpr int kCellsX = 50;
  static constexpr int kCellsY = 20;
  static constexpr double kXMin_m = -1.0;
  static constexpr double kXMax_m = 9.0;
  static constexpr double kYMin_m = -2.0;
  static constexpr double kYMax_m = 2.0;
  static constexpr double kCell_m = 0.2;
};
inline constexpr int kMapCellsX = HeightMapGeometry::kCellsX;
inline constexpr int kMapCellsY = HeightMapGeometry::kCellsY;
inline constexpr int kMapCells = kMapCellsX * kMapCellsY;
using HeightMap = std::array<float, kMapCells>;

// A block standing on the ground plane z = 0: centre (x, y), sides, height.
struct Block {
  double x_m = 0, y_m = 0;
  double size_x_m = 0, size_y_m = 0;
  double height_m = 0;
  // Comparisons spelled out (not `= default`) so that the C++17 runtime can include this header.
  friend bool operator==(const Block& a, const Block& b) {
    return a.x_m == b.x_m && a.y_m == b.y_m && a.size_x_m == b.size_x_m && a.size_y_m == b.size_y_m &&
           a.height_m == b.height_m;
  }
  friend bool operator!=(const Block& a, const Block& b) { return !(a == b); }
};

// Parameters of the block generator. Defaults are the training distribution's ranges' middle;
// `draw_terrain_params` draws them from the distribution instead.
struct TerrainParams {
  std::uint64_t seed = 0;
  double max_height_m = 0.08;     // block heights ~ U(min_height_fraction * max, max)
  double min_height_fraction = 0.0;
  double min_spacing_m = 0.7;     // Poisson-disc minimum distance between block centres
  double block_side_min_m = 0.1;  // block sides ~ U(min, max)
  double block_side_max_m = 1.0;
  bool flat = false;              // no blocks at all
  friend bool operator==(const TerrainParams& a, const TerrainParams& b) {
    return a.seed == b.seed && a.max_height_m == b.max_height_m && a.min_height_fraction == b.min_height_fraction &&
           a.min_spacing_m == b.min_spacing_m &&
           a.block_side_min_m == b.block_side_min_m && a.block_side_max_m == b.block_side_max_m && a.flat == b.flat;
  }
  friend bool operator!=(const TerrainParams& a, const TerrainParams& b) { return !(a == b); }
};

// The training distribution of terrains, version kTerrainVersion. Version 2 spans flat ground
// (wheels best) to blocks a 0.105-m wheel cannot climb but a leg steps onto: the highest block
// ~ U(0, 0.22) m, every block at least half that high (so a terrain is as rough as its
// maximum says), minimum spacing ~ U(0.3, 0.7) m, sides ~ U(0.1, 1.0) m / sqrt 2 (the authors'
// half-side draw, U(0.1, 1.0) / (2 sqrt 2)). The parameters were chosen by measuring which
// design family wins across them (README, Terrains). Version 1 was U(0, 0.16) m heights from 0,
// spacing U(0.4, 1.0) m, sides U(0.1, 1.0) m.
inline constexpr int kTerrainVersion = 2;
struct TerrainDistribution {
  static constexpr double kMaxHeightCeiling_m = 0.22;
  static constexpr double kMinHeightFraction = 0.5;
  static constexpr double kSpacingMin_m = 0.3;
  static constexpr double kSpacingMax_m = 0.7;
  static constexpr double kBlockSideMin_m = 0.070710678118654752;  // 0.1 / sqrt 2
  static constexpr double kBlockSideMax_m = 0.70710678118654752;   // 1.0 / sqrt 2
  // Blocks are placed with centres in this field; the start area x < 0.6 m stays clear. The
  // field runs past the height map's 9 m because a wheeled robot covers ~18 m in an episode;
  // the distribution is the same everywhere, so the map's first 10 m stand for the rest.
  static constexpr double kFieldXMin_m = 0.9;
  static constexpr double kFieldXMax_m = 20.0;
  static constexpr double kFieldYMin_m = -2.0;
  static constexpr double kFieldYMax_m = 2.0;
};

struct Terrain {
  TerrainParams params;
  std::vector<Block> blocks;
  friend bool operator==(const Terrain& a, const Terrain& b) { return a.params == b.params && a.blocks == b.blocks; }
  friend bool operator!=(const Terrain& a, const Terrain& b) { return !(a == b); }
};

// Parameters drawn from the training distribution; the same seed gives the same terrain
// everywhere (`--terrain-seed N`).
TerrainParams draw_terrain_params(std::uint64_t seed);
// Blocks placed by Poisson-disc dart throwing, from params.seed.
Terrain generate_terrain(const TerrainParams& params);
inline Terrain terrain_from_seed(std::uint64_t seed) { return generate_terrain(draw_terrain_params(seed)); }

// Most blocks a terrain may have (the training distribution places under a thousand).
inline constexpr std::size_t kMaxTerrainBlocks = 20000;

// Checks every number a simulator or network will read. Returns an empty string when valid,
// else one line naming the first problem.
std::string validate_terrain(const Terrain& t);

// Mean over 4 x 4 sub-samples per cell of the highest block at each sub-sample: no block
// (sides >= 0.1 m) falls between sub-samples 0.05 m apart.
HeightMap rasterize(const Terrain& t);
// Blocks, one per non-zero cell, that rasterise back to `map` exactly.
std::vector<Block> blocks_from_height_map(const HeightMap& map);

// Mirror image across the x axis (y -> -y).
Terrain mirror(const Terrain& t);

// Identity of everything the physics sees (the blocks, bit for bit): the memo cache key.
std::uint64_t terrain_id(const Terrain& t);

// Convenience for reporting: highest block, m.
double max_block_height_m(const Terrain& t);

}  // namespace robogan
