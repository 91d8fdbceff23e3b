#include <gtest/gtest.h>

#include <cmath>

#include "robogan/terrain.hpp"
#include "robogan/terrain_file.hpp"

namespace robogan {

TEST(Terrain, SameSeedSameTerrainDifferentSeedDifferent) {
  EXPECT_EQ(terrain_from_seed(7), terrain_from_seed(7));
  EXPECT_NE(terrain_id(terrain_from_seed(7)), terrain_id(terrain_from_seed(8)));
}

TEST(Terrain, DistributionSpansFlatToRough) {
  double lo = 1, hi = 0;
  for (std::uint64_t s = 0; s < 200; ++s) {
    const TerrainParams p = draw_terrain_params(s);
    EXPECT_GE(p.max_height_m, 0.0);
    EXPECT_LE(p.max_height_m, TerrainDistribution::kMaxHeightCeiling_m);
    EXPECT_GE(p.min_spacing_m, TerrainDistribution::kSpacingMin_m);
    EXPECT_LE(p.min_spacing_m, TerrainDistribution::kSpacingMax_m);
    lo = std::min(lo, p.max_height_m);
    hi = std::max(hi, p.max_height_m);
  }
  EXPECT_LT(lo, 0.01);
  EXPECT_GT(hi, 0.9 * TerrainDistribution::kMaxHeightCeiling_m);
}

// Version 2: a terrain is as rough as its highest block says (every block at least half that
// high), with the authors' block sides.
TEST(Terrain, DrawnTerrainsHaveBlocksOfTheirOwnRoughness) {
  for (std::uint64_t s = 0; s < 20; ++s) {
    const Terrain t = terrain_from_seed(s);
    for (const Block& b : t.blocks) {
      EXPECT_GE(b.height_m, TerrainDistribution::kMinHeightFraction * t.params.max_height_m);
      EXPECT_LE(b.height_m, t.params.max_height_m);
      EXPECT_GE(std::min(b.size_x_m, b.size_y_m), TerrainDistribution::kBlockSideMin_m);
      EXPECT_LE(std::max(b.size_x_m, b.size_y_m), TerrainDistribution::kBlockSideMax_m);
    }
  }
}

TEST(Terrain, BlocksRespectParametersAndLeaveTheStartClear) {
  TerrainParams p;
  p.seed = 3;
  p.max_height_m = 0.1;
  p.min_spacing_m = 0.5;
  const Terrain t = generate_terrain(p);
  ASSERT_GT(t.blocks.size(), 50u);
  for (std::size_t i = 0; i < t.blocks.size(); ++i) {
    const Block& a = t.blocks[i];
    EXPECT_LE(a.height_m, 0.1);
    EXPECT_GE(a.size_x_m, 0.1);
    EXPECT_LE(a.size_x_m, 1.0);
    EXPECT_GE(a.x_m - a.size_x_m / 2, 0.6 - 1e-12);  // robot starts at x = 0
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_GE(std::hypot(a.x_m - t.blocks[j].x_m, a.y_m - t.blocks[j].y_m), 0.5);
    }
  }
  EXPECT_TRUE(validate_terrain(t).empty());
  p.flat = true;
  EXPECT_TRUE(generate_terrain(p).blocks.empty());
}

TEST(Terrain, DenserSpacingMeansMoreInfill) {
  TerrainParams sparse, dense;
  sparse.min_spacing_m = 1.0;
  dense.min_spacing_m = 0.4;
  EXPECT_GT(generate_terrain(dense).blocks.size(), 3 * generate_terrain(sparse).blocks.size());
}

TEST(HeightMap, RasterisesABlockToTheCellsItCovers) {
  Terrain t;
  // Covers x in [1.0, 1.4), y in [0, 0.2): exactly cells ix 10-11, iy 10.
  t.blocks.push_back({1.2, 0.1, 0.4, 0.2, 0.05});
  const HeightMap m = rasterize(t);
  float sum = 0;
  for (float v : m) sum += v;
  EXPECT_FLOAT_EQ(m[10 * kMapCellsX + 10], 0.05f);
  EXPECT_FLOAT_EQ(m[10 * kMapCellsX + 11], 0.05f);
  EXPECT_FLOAT_EQ(sum, 0.1f);
  // A block covering half a cell gives half its height there.
  Terrain half;
  half.blocks.push_back({1.05, 0.1, 0.1, 0.2, 0.08});
  EXPECT_FLOAT_EQ(rasterize(half)[10 * kMapCellsX + 10], 0.04f);
}

TEST(HeightMap, GridBlocksRasteriseBackExactly) {
  HeightMap m{};
  m[0] = 0.1f;
  m[123] = 0.05f;
  m[kMapCells - 1] = 0.2f;
  Terrain t;
  t.blocks = blocks_from_height_map(m);
  EXPECT_EQ(t.blocks.size(), 3u);
  EXPECT_EQ(rasterize(t), m);
}

TEST(Terrain, MirrorFlipsY) {
  const Terrain t = terrain_from_seed(4);
  const Terrain m = mirror(t);
  ASSERT_EQ(m.blocks.size(), t.blocks.size());
  EXPECT_EQ(m.blocks[0].y_m, -t.blocks[0].y_m);
  EXPECT_EQ(mirror(m), t);
  const HeightMap a = rasterize(t), b = rasterize(m);
  EXPECT_FLOAT_EQ(a[3 * kMapCellsX + 20], b[(kMapCellsY - 1 - 3) * kMapCellsX + 20]);
}

TEST(TerrainFile, RoundTripsBitForBit) {
  const Terrain t = terrain_from_seed(11);
  std::string err;
  const auto back = parse_terrain_json(terrain_to_json(t), &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(*back, t);
  EXPECT_EQ(terrain_id(*back), terrain_id(t));
}

TEST(TerrainFile, AcceptsAUsersHeightGrid) {
  std::string grid = "[";
  for (int i = 0; i < kMapCells; ++i) {
    if (i > 0) grid += ',';
    grid += i == 60 ? "0.1" : "0";
  }
  grid += "]";
  std::string err;
  const auto t = parse_terrain_json(
      R"({"format":"robogan-terrain","version":1,"height_grid":{"cells_x":50,"cells_y":20,"heights_m":)" + grid + "}}", &err);
  ASSERT_TRUE(t) << err;
  ASSERT_EQ(t->blocks.size(), 1u);
  EXPECT_FLOAT_EQ(rasterize(*t)[60], 0.1f);
}

struct BadCase {
  const char* json;
  const char* message_part;
};

// The case's name in ctest: the reason, and where two reasons are alike the input's end tells them apart.
void PrintTo(const BadCase& c, std::ostream* os) {
  const std::string json = c.json;
  *os << c.message_part << " / ..." << json.substr(json.size() > 24 ? json.size() - 24 : 0);
}

class TerrainFileRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(TerrainFileRejects, WithAOneLineReason) {
  std::string err;
  EXPECT_FALSE(parse_terrain_json(GetParam().json, &err));
  EXPECT_NE(err.find(GetParam().message_part), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos);
}

#define HDR R"("format":"robogan-terrain","version":1)"
INSTANTIATE_TEST_SUITE_P(
    Cases, TerrainFileRejects,
    ::testing::Values(
        BadCase{"{not json", "not valid JSON"}, BadCase{"[]", "top level"}, BadCase{R"({"version":1})", "format"},
        BadCase{"{" HDR R"(,"blocks":[{"x_m":1,"x_m":2,"y_m":0,"size_x_m":1,"size_y_m":1,"height_m":0.1}]})", "key \"x_m\" appears twice"},
        BadCase{R"({"format":"robogan-terrain","version":9,"blocks":[]})", "version"},
        BadCase{"{" HDR "}", "needs \"blocks\""},
        BadCase{"{" HDR R"(,"blocks":[{"x_m":1,"y_m":0,"size_x_m":1,"size_y_m":1,"height_m":-0.1}]})", "negative height"},
        BadCase{"{" HDR R"(,"blocks":[{"x_m":1,"y_m":0,"size_x_m":1,"size_y_m":1,"height_m":NaN}]})", "not valid JSON"},
        BadCase{"{" HDR R"(,"blocks":[{"x_m":1,"y_m":0,"size_x_m":1,"size_y_m":1,"height_m":1e999}]})", "number out of range"},
        BadCase{"{" HDR R"(,"blocks":[{"x_m":1,"y_m":0,"size_x_m":0,"size_y_m":1,"height_m":0.1}]})", "sides must be positive"},
        BadCase{"{" HDR R"(,"blocks":[{"x_m":"a","y_m":0,"size_x_m":1,"size_y_m":1,"height_m":0.1}]})", "\"x_m\" must be a number"},
        BadCase{"{" HDR R"(,"blocks":{}})", "must be an array"},
        BadCase{"{" HDR R"(,"height_grid":{"cells_x":10,"cells_y":20,"heights_m":[]}})", "expected 50 x 20"},
        BadCase{"{" HDR R"(,"height_grid":{"cells_x":50,"cells_y":20,"heights_m":[1,2]}})", "1000 numbers"},
        // Wrong types and sizes are named, not a library's error or a wrapped number.
        BadCase{R"({"format":5,"version":1,"blocks":[]})", "\"format\" must be \"robogan-terrain\""},
        BadCase{R"({"format":"robogan-terrain","version":4294967297,"blocks":[]})", "unsupported \"version\" 4294967297"},
        BadCase{R"({"format":"robogan-terrain","blocks":[]})", "no \"version\""},
        BadCase{"{" HDR R"(,"height_grid":{"cells_x":50.5,"cells_y":20,"heights_m":[]}})", "got 50.5 x 20"},
        BadCase{"{" HDR R"(,"height_grid":{"cells_x":1e300,"cells_y":20,"heights_m":[]}})", "got 1e+300 x 20"},
        // The distribution version and the recorded parameters: a version no build made, nonsense draws.
        BadCase{"{" HDR R"(,"terrain_version":7,"blocks":[]})", "\"terrain_version\" 7 is not a terrain version this build knows"},
        BadCase{"{" HDR R"(,"terrain_version":"2","blocks":[]})", "\"terrain_version\" \"2\" is not"},
        BadCase{"{" HDR R"(,"params":{"max_height_m":-1},"blocks":[]})", "\"max_height_m\" must be in [0, 2] m"},
        BadCase{"{" HDR R"(,"params":{"min_height_fraction":3},"blocks":[]})", "\"min_height_fraction\" must be in [0, 1]"},
        BadCase{"{" HDR R"(,"params":{"block_side_min_m":0.5,"block_side_max_m":0.1},"blocks":[]})", "block sides must satisfy"}));

TEST(TerrainFile, MissingFileNamesThePath) {
  std::string err;
  EXPECT_FALSE(load_terrain_file("/nonexistent/t.json", &err));
  EXPECT_NE(err.find("/nonexistent/t.json"), std::string::npos);
}

}  // namespace robogan
