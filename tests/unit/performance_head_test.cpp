// The performance head: its data files, its training (a J that depends on the terrain is
// learned), its file, and its export (the runtime predicts what the trainer predicts).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "gan/export.hpp"
#include "gan/head_samples.hpp"
#include "gan/performance_head.hpp"
#include "robogan/model_writer.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/sampler.hpp"
#include "sim/rank_correlation.hpp"

namespace robogan::gan {
namespace {

TEST(HeadSamples, ChunksAreAPureFunctionOfTheirSpecOnTrainingTerrains) {
  HeadChunkSpec spec{.seed = 3, .chunk = 2, .terrains = 4, .designs_per_terrain = 50};
  const std::vector<HeadSample> a = chunk_jobs(spec), b = chunk_jobs(spec);
  ASSERT_EQ(a.size(), 200u);
  std::set<std::uint64_t> terrains;
  int pure = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].terrain_seed, b[i].terrain_seed);
    EXPECT_EQ(a[i].design, b[i].design);
    EXPECT_NE(a[i].terrain_seed & (1ull << 63), 0u) << "a training terrain, never a test terrain";
    terrains.insert(a[i].terrain_seed);
    const auto c = module_counts(a[i].design);
    pure += *std::max_element(c.begin(), c.end()) == kPortCount;
  }
  EXPECT_EQ(terrains.size(), 4u);
  EXPECT_GT(pure, 5) << "designs of one module type are well represented";
  spec.chunk = 3;
  EXPECT_NE(chunk_jobs(spec)[0].terrain_seed, a[0].terrain_seed);
}

TEST(HeadSamples, ChunkFilesRoundTripAndMalformedOnesAreRefused) {
  HeadChunkSpec spec{.seed = 1, .chunk = 0, .terrains = 2, .designs_per_terrain = 3};
  std::vector<HeadSample> rows = chunk_jobs(spec);
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].j_m = 0.25 * static_cast<double>(i) - 0.5;
  const std::string csv = chunk_csv(spec, "terrain 2, test J", rows);
  const HeadChunk back = parse_chunk_csv(csv, "chunk.csv");
  EXPECT_EQ(back.j_identity, "terrain 2, test J");
  EXPECT_EQ(back.spec.terrains, 2);
  ASSERT_EQ(back.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back.rows[i].terrain_seed, rows[i].terrain_seed);
    EXPECT_EQ(back.rows[i].design, rows[i].design);
    EXPECT_NEAR(back.rows[i].j_m, rows[i].j_m, 1e-6);
  }
  const std::string truncated = csv.substr(0, csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_THROW(parse_chunk_csv(truncated, "chunk.csv"), std::runtime_error);
  std::string bad_design = csv;
  bad_design.replace(bad_design.rfind(to_string(rows.back().design)), 6, "wwqwww");
  try {
    parse_chunk_csv(bad_design, "chunk.csv");
    FAIL() << "a bad design was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("chunk.csv:9"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_chunk_csv("garbage\n", "chunk.csv"), std::runtime_error);
}

// Synthetic J with a terrain-dependent optimum: wheels score on low blocks, legs on high ones.
double synthetic_j(const Terrain& t, const Design& d) {
  const HeightMap map = rasterize(t);
  const double high = *std::max_element(map.begin(), map.end());
  const auto c = module_counts(d);
  return 2.0 * c[2] * (0.16 - high) / 0.16 + 2.0 * c[1] * high / 0.16 + 0.5 * c[3];
}

HeadData synthetic_data(int terrains, int designs, std::uint64_t seed) {
  HeadData data;
  data.j_identity = "synthetic, 2 episodes x 20 s";  // mirror-symmetric, as this J is: mirrored terrains train too
  Rng rng(seed);
  for (int k = 0; k < terrains; ++k) {
    const std::uint64_t s = (1ull << 63) | (mix_seed(seed, static_cast<std::uint64_t>(k)) >> 1);
    const Terrain t = terrain_from_seed(s);
    data.terrain_seeds.push_back(s);
    data.designs.emplace_back();
    data.j_m.emplace_back();
    for (int i = 0; i < designs; ++i) {
      const Design d = draw_sample_design(rng);
      data.designs.back().push_back(d);
      data.j_m.back().push_back(synthetic_j(t, d));
    }
  }
  return data;
}

HeadConfig small_config() {
  HeadConfig c;
  c.net = NetConfig{.feature_dim = 8, .conv_channels = 4, .conv_layers = 2, .conv_stride = 2, .hidden = 32, .hidden_layers = 1};
  c.steps = 500;
  c.terrains_per_batch = 8;
  c.lr = 1e-2;
  c.validation_fraction = 0.25;
  c.seed = 5;
  return c;
}

TEST(HeadSamples, RunEvaluationsAreGroupedByTerrainWhateverTheirOrder) {
  // A training run scores its terrains' designs interleaved (generated, immigrants, offspring).
  const Design a = *parse_design("wwwwww"), b = *parse_design("llllll");
  const HeadData data = head_data_from({{7, a, 1.0}, {9, a, 2.0}, {7, b, 3.0}, {9, b, 4.0}, {7, a, 1.0}}, "j");
  EXPECT_EQ(data.j_identity, "j");
  ASSERT_EQ(data.terrain_seeds, (std::vector<std::uint64_t>{7, 9}));
  EXPECT_EQ(data.designs[0], (std::vector<Design>{a, b, a}));
  EXPECT_EQ(data.j_m[0], (std::vector<double>{1.0, 3.0, 1.0}));
  EXPECT_EQ(data.j_m[1], (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(data.samples(), 5u);
}

TEST(PerformanceHead, LearnsAJThatDependsOnTheTerrainAndIsDeterministic) {
  const HeadData data = synthetic_data(48, 40, 9);
  PerformanceHead untrained(small_config());
  const HeadFit before = evaluate_head(untrained, data);
  PerformanceHead head(small_config());
  const HeadFit fit = train_head(head, data);
  EXPECT_GT(fit.validation_terrains, 4);
  EXPECT_GT(fit.validation_spearman, 0.8);
  EXPECT_LT(fit.validation_rmse_m, 0.25 * before.validation_rmse_m);
  // The terrain decides: on the flattest terrain six wheels are predicted ahead of six legs, on
  // the one with the highest block the other way round.
  std::size_t flat = 0, high = 0;
  auto top = [&](std::size_t k) {
    const HeightMap m = rasterize(terrain_from_seed(data.terrain_seeds[k]));
    return *std::max_element(m.begin(), m.end());
  };
  for (std::size_t k = 1; k < data.terrain_seeds.size(); ++k) {
    if (top(k) < top(flat)) flat = k;
    if (top(k) > top(high)) high = k;
  }
  const std::vector<Design> pair{*parse_design("wwwwww"), *parse_design("llllll")};
  const std::vector<int> on0{0, 0};
  Mat flat_map = encoder_input(terrain_from_seed(data.terrain_seeds[flat]), head.config.net);
  Mat high_map = encoder_input(terrain_from_seed(data.terrain_seeds[high]), head.config.net);
  const Mat on_flat = head.predict_m(flat_map, on0, one_hot_batch(pair));
  const Mat on_high = head.predict_m(high_map, on0, one_hot_batch(pair));
  EXPECT_GT(on_flat(0, 0), on_flat(0, 1)) << "highest block " << top(flat) << " m";
  EXPECT_LT(on_high(0, 0), on_high(0, 1)) << "highest block " << top(high) << " m";
  std::printf("synthetic J: held-out Spearman %.3f, RMSE %.3f m (untrained %.3f m)\n", fit.validation_spearman,
              fit.validation_rmse_m, before.validation_rmse_m);
  // Same seed, same head.
  HeadConfig shortc = small_config();
  shortc.steps = 20;
  PerformanceHead a(shortc), b(shortc);
  EXPECT_EQ(train_head(a, data).validation_rmse_m, train_head(b, data).validation_rmse_m);
}

TEST(PerformanceHead, HeadFilesRoundTripAndDamagedOnesAreRefused) {
  PerformanceHead head(small_config());
  const std::string bytes = head_file_bytes(head, "terrain 2, test J");
  std::string identity;
  PerformanceHead back = parse_head_file(bytes, "head.bin", &identity);
  EXPECT_EQ(identity, "terrain 2, test J");
  EXPECT_EQ(back.config.net.hidden, 32);
  const auto pa = head.net.params(), pb = back.net.params();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i]->value, pb[i]->value);
  std::string damaged = bytes;
  damaged[damaged.size() / 2] ^= 0x10;
  EXPECT_THROW(parse_head_file(damaged, "head.bin", nullptr), std::runtime_error);
  EXPECT_THROW(parse_head_file(bytes.substr(0, 40), "head.bin", nullptr), std::runtime_error);
  try {
    parse_head_file("RGAN not a head", "head.bin", nullptr);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("head.bin"), std::string::npos);
  }
}

TEST(PerformanceHead, TheRuntimePredictsWhatTheTrainerPredicts) {
  HeadConfig c = small_config();
  c.steps = 50;
  PerformanceHead head(c);
  train_head(head, synthetic_data(12, 20, 4));
  Rng rng(2);
  Generator g(NetConfig{}, rng);
  GeneratorWeights w = fold_generator(g);
  w.head = head_weights(head);
  const std::string file = model_file_bytes(w);
  std::vector<std::uint64_t> storage(file.size() / 8 + 2);
  std::memcpy(storage.data(), file.data(), file.size());
  runtime::Model model;
  ASSERT_EQ(model.load(reinterpret_cast<const std::uint8_t*>(storage.data()), file.size()), runtime::Status::kOk) << model.detail();
  std::vector<std::uint64_t> arena(model.arena_bytes(8) / 8 + 2);
  runtime::Sampler sampler;
  ASSERT_EQ(sampler.init(model, arena.data(), arena.size() * 8, 8), runtime::Status::kOk);
  const Terrain terrain = terrain_from_seed(1005);
  const HeightMap map = rasterize(terrain);
  ASSERT_EQ(sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), runtime::Status::kOk);
  std::vector<runtime::RankedDesign> out(kDesignCount);
  runtime::QueryOptions q;
  q.samples = 8;
  int written = 0;
  ASSERT_EQ(sampler.query(q, out.data(), kDesignCount, &written), runtime::Status::kOk);
  ASSERT_EQ(written, kDesignCount);
  std::vector<Design> designs;
  for (const auto& r : out) designs.push_back(r.design);
  const Mat maps = encoder_input(terrain, head.config.net);
  const std::vector<int> terrain_of(designs.size(), 0);
  const Mat pred = head.predict_m(maps, terrain_of, one_hot_batch(designs));
  for (int i = 0; i < kDesignCount; ++i) {
    const double want = pred(0, i);
    EXPECT_NEAR(out[static_cast<std::size_t>(i)].predicted_j_m, want, 1e-4 + 1e-4 * std::fabs(want)) << to_string(designs[static_cast<std::size_t>(i)]);
  }
}

}  // namespace
}  // namespace robogan::gan
