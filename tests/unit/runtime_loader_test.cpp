// The loader refuses every damaged or mismatched model file with its own status, and never
// crashes on one.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <limits>

#include "model_fixtures.hpp"
#include "robogan/model_format.hpp"
#include "robogan/model_writer.hpp"
#include "robogan/random.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/model_file.hpp"
#include "robogan/runtime/sampler.hpp"

namespace robogan {
namespace {

using runtime::Model;
using runtime::Status;
using testing::AlignedBytes;

const GeneratorWeights& weights() {
  static const GeneratorWeights g = testing::random_default_generator(11);
  return g;
}

Status load(const std::string& bytes, std::size_t misalign = 0) {
  AlignedBytes buffer(bytes, misalign);
  Model m;
  return m.load(buffer.data(), buffer.size());
}

Status load_weights(const GeneratorWeights& g) { return load(model_file_bytes(g)); }

TEST(RuntimeLoader, LoadsTheDefaultArchitecture) {
  const std::string bytes = model_file_bytes(weights());
  AlignedBytes buffer(bytes);
  Model m;
  ASSERT_EQ(m.load(buffer.data(), buffer.size()), Status::kOk) << m.detail();
  EXPECT_EQ(m.conv_count(), 2);
  EXPECT_EQ(m.conv(1).out_h, 5);
  EXPECT_EQ(m.conv(1).out_w, 13);
  EXPECT_EQ(m.encoder().in_features, 2080);
  EXPECT_EQ(m.mlp_count(), 4);
  EXPECT_EQ(m.mlp(0).in_features, 128);
  EXPECT_EQ(m.schema_version(), kModelSchemaVersion);
  EXPECT_EQ(m.file_bytes(), bytes.size());
  // 320 + 9248 + 133184 + 8256 + 4160 + 4160 + 1560 parameters.
  EXPECT_EQ(m.parameter_count(), 160888u);
  EXPECT_GT(m.arena_bytes(64), m.arena_bytes(1));
  EXPECT_EQ(m.arena_bytes(0), 0u);
}

TEST(RuntimeLoader, WriterAlignsEveryWeightVectorTo16Bytes) {
  const std::string bytes = model_file_bytes(weights());
  AlignedBytes buffer(bytes);
  Model m;
  ASSERT_EQ(m.load(buffer.data(), buffer.size()), Status::kOk);
  auto aligned = [](const float* p) { return reinterpret_cast<std::uintptr_t>(p) % 16 == 0; };
  for (int i = 0; i < m.conv_count(); ++i) EXPECT_TRUE(aligned(m.conv(i).weight) && aligned(m.conv(i).bias));
  for (int i = 0; i < m.mlp_count(); ++i) EXPECT_TRUE(aligned(m.mlp(i).weight) && aligned(m.mlp(i).bias));
}

TEST(RuntimeLoader, MisalignedBufferIsRefusedAtEveryOffset) {
  const std::string bytes = model_file_bytes(weights());
  for (std::size_t off = 1; off < 16; ++off) EXPECT_EQ(load(bytes, off), Status::kMisalignedBuffer) << off;
}

TEST(RuntimeLoader, NullBuffer) {
  Model m;
  EXPECT_EQ(m.load(nullptr, 100), Status::kNullBuffer);
}

TEST(RuntimeLoader, EveryTruncationIsTruncated) {
  const std::string bytes = model_file_bytes(weights());
  // Header cuts, then a spread of payload cuts including one byte short.
  for (std::size_t n : {std::size_t{0}, std::size_t{3}, std::size_t{15}, std::size_t{16}, std::size_t{17}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_EQ(load(bytes.substr(0, n)), Status::kTruncated) << n;
  }
  for (std::size_t n = 16; n < bytes.size(); n += 997) EXPECT_EQ(load(bytes.substr(0, n)), Status::kTruncated) << n;
}

TEST(RuntimeLoader, TrailingBytesAreALengthMismatch) {
  EXPECT_EQ(load(model_file_bytes(weights()) + std::string(16, '\0')), Status::kLengthMismatch);
}

TEST(RuntimeLoader, BadMagicAndFormatVersion) {
  std::string bytes = model_file_bytes(weights());
  bytes[0] = 'X';
  EXPECT_EQ(load(bytes), Status::kBadMagic);
  bytes = model_file_bytes(weights());
  write_le32(reinterpret_cast<std::uint8_t*>(bytes.data()) + 4, kModelFormatVersion + 1);
  EXPECT_EQ(load(bytes), Status::kUnsupportedFormatVersion);
}

TEST(RuntimeLoader, EveryPayloadBitFlipIsACrcMismatch) {
  const std::string bytes = model_file_bytes(weights());
  Rng rng(5);
  for (int i = 0; i < 300; ++i) {
    std::string flipped = bytes;
    const std::size_t bit = kModelHeaderBytes * 8 + rng.below(static_cast<std::uint32_t>((bytes.size() - kModelHeaderBytes) * 8));
    flipped[bit / 8] = static_cast<char>(flipped[bit / 8] ^ (1 << (bit % 8)));
    EXPECT_EQ(load(flipped), Status::kCrcMismatch) << "bit " << bit;
  }
}

TEST(RuntimeLoader, EveryHeaderBitFlipIsRefused) {
  const std::string bytes = model_file_bytes(weights());
  for (std::size_t bit = 0; bit < kModelHeaderBytes * 8; ++bit) {
    std::string flipped = bytes;
    flipped[bit / 8] = static_cast<char>(flipped[bit / 8] ^ (1 << (bit % 8)));
    const Status s = load(flipped);
    const std::size_t byte = bit / 8;
    if (byte < 4) { EXPECT_EQ(s, Status::kBadMagic); }
    else if (byte < 8) { EXPECT_EQ(s, Status::kUnsupportedFormatVersion); }
    else if (byte < 12) { EXPECT_TRUE(s == Status::kTruncated || s == Status::kLengthMismatch) << runtime::status_name(s); }
    else { EXPECT_EQ(s, Status::kCrcMismatch); }
  }
}

TEST(RuntimeLoader, WrongFileIdentifier) {
  std::string payload = model_payload(weights());
  std::memcpy(payload.data() + 4, "XXXX", 4);
  EXPECT_EQ(load(seal_model_payload(payload)), Status::kWrongFileIdentifier);
}

TEST(RuntimeLoader, StructurallyBrokenFlatBufferFailsTheVerifier) {
  std::string payload = model_payload(weights());
  // Root offset pointing far past the end; sealed with a fresh CRC so only the Verifier sees it.
  write_le32(reinterpret_cast<std::uint8_t*>(payload.data()), 0x7ffffff0u);
  EXPECT_EQ(load(seal_model_payload(payload)), Status::kVerifierFailed);
  // A vector length running off the buffer: find the first conv's weight length and inflate it.
  payload = model_payload(weights());
  const std::uint32_t n = static_cast<std::uint32_t>(weights().convs[0].weight.size());
  bool patched = false;
  for (std::size_t i = 8; i + 4 <= payload.size() && !patched; i += 4)
    if (read_le32(reinterpret_cast<const std::uint8_t*>(payload.data()) + i) == n &&
        std::memcmp(payload.data() + i + 4, weights().convs[0].weight.data(), 16) == 0) {
      write_le32(reinterpret_cast<std::uint8_t*>(payload.data()) + i, 0x10000000u);
      patched = true;
    }
  ASSERT_TRUE(patched);
  EXPECT_EQ(load(seal_model_payload(payload)), Status::kVerifierFailed);
}

TEST(RuntimeLoader, NewerSchemaIsRefusedByVersion) {
  GeneratorWeights g = weights();
  g.schema_version = kModelSchemaVersion + 1;
  AlignedBytes buffer(model_file_bytes(g));
  Model m;
  EXPECT_EQ(m.load(buffer.data(), buffer.size()), Status::kNewerSchemaVersion);
  const std::string newer = "schema version " + std::to_string(kModelSchemaVersion + 1);
  EXPECT_NE(std::strstr(m.detail(), newer.c_str()), nullptr) << m.detail();
  g.schema_version = 0;
  EXPECT_EQ(load_weights(g), Status::kMissingField);
}

TEST(RuntimeLoader, PerformanceHeadIsCheckedAndOnlyFromSchemaVersion3) {
  GeneratorWeights g = testing::random_headed_generator(5);
  EXPECT_EQ(load_weights(g), Status::kOk);
  {
    AlignedBytes buffer(model_file_bytes(g));
    Model m;
    ASSERT_EQ(m.load(buffer.data(), buffer.size()), Status::kOk);
    EXPECT_TRUE(m.has_head());
    EXPECT_EQ(m.head_hidden().out_features, 256);
  }
  GeneratorWeights old = g;
  old.schema_version = 2;
  EXPECT_EQ(load_weights(old), Status::kBadHeadShape);
  GeneratorWeights extra = g;
  extra.head->layers.push_back(extra.head->layers.back());
  EXPECT_EQ(load_weights(extra), Status::kBadHeadShape);
  GeneratorWeights relu_out = g;
  relu_out.head->layers[1].relu = true;
  EXPECT_EQ(load_weights(relu_out), Status::kBadHeadShape);
  GeneratorWeights no_relu = g;
  no_relu.head->layers[0].relu = false;
  EXPECT_EQ(load_weights(no_relu), Status::kBadHeadShape);
  GeneratorWeights short_weight = g;
  short_weight.head->layers[0].weight.pop_back();
  EXPECT_EQ(load_weights(short_weight), Status::kBadHeadShape);
  GeneratorWeights bad_trunk = g;
  bad_trunk.head->convs[1].in_channels = 8;
  EXPECT_EQ(load_weights(bad_trunk), Status::kBadConvShape);
  GeneratorWeights nan = g;
  nan.head->layers[1].bias[0] = std::nanf("");
  EXPECT_EQ(load_weights(nan), Status::kNonFiniteWeight);
  GeneratorWeights negative_prior = g;
  negative_prior.head->prior_weight_m = -1.0f;
  EXPECT_EQ(load_weights(negative_prior), Status::kBadHeadShape);
}

TEST(RuntimeLoader, InventoryInputIsNoneOrTheThreeModuleCountsFromSchemaVersion2) {
  GeneratorWeights g = testing::random_conditioned_generator(5);
  EXPECT_EQ(load_weights(g), Status::kOk);
  g.schema_version = 1;  // a version-1 model cannot be conditioned
  EXPECT_EQ(load_weights(g), Status::kBadInventoryDim);
  g = testing::random_conditioned_generator(5);
  g.inventory_dim = 2;
  EXPECT_EQ(load_weights(g), Status::kBadInventoryDim);
  g.inventory_dim = 0;  // then the first layer's 131 inputs are not [feature, latent]
  EXPECT_EQ(load_weights(g), Status::kBadMlpShape);
}

TEST(RuntimeLoader, SchemaVersion1ModelStillLoads) {
  // Written by the schema-1 writer before the inventory input existed (tests/fixtures/README.md).
  std::ifstream in(ROBOGAN_FIXTURES_DIR "/model-schema1.rgm", std::ios::binary);
  ASSERT_TRUE(in.good());
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  AlignedBytes buffer(bytes);
  Model m;
  ASSERT_EQ(m.load(buffer.data(), buffer.size()), Status::kOk) << m.detail();
  EXPECT_EQ(m.schema_version(), 1u);
  EXPECT_EQ(m.inventory_dim(), 0);
}

TEST(RuntimeLoader, WrongShapesEachHaveTheirStatus) {
  struct Case {
    const char* name;
    void (*edit)(GeneratorWeights&);
    Status want;
  };
  const Case cases[] = {
      {"conv weight short", [](GeneratorWeights& g) { g.convs[1].weight.pop_back(); }, Status::kBadConvShape},
      {"conv bias long", [](GeneratorWeights& g) { g.convs[0].bias.push_back(0); }, Status::kBadConvShape},
      {"conv chain", [](GeneratorWeights& g) { g.convs[1].in_channels = 16; g.convs[1].weight.resize(32 * 16 * 9); }, Status::kBadConvShape},
      {"conv first input", [](GeneratorWeights& g) { g.convs[0].in_channels = 2; g.convs[0].weight.resize(32 * 2 * 9); }, Status::kBadConvShape},
      {"even kernel", [](GeneratorWeights& g) { g.convs[0].kernel = 2; g.convs[0].weight.resize(32 * 4); }, Status::kBadConvShape},
      {"zero stride", [](GeneratorWeights& g) { g.convs[0].stride = 0; }, Status::kBadConvShape},
      {"no convs", [](GeneratorWeights& g) { g.convs.clear(); }, Status::kMissingField},
      {"too many convs", [](GeneratorWeights& g) { g.convs.resize(9, g.convs[1]); }, Status::kTooManyLayers},
      {"huge channels", [](GeneratorWeights& g) { g.convs[0].out_channels = 5000; }, Status::kLayerTooLarge},
      {"encoder input", [](GeneratorWeights& g) { g.encoder_dense.in_features = 2000; g.encoder_dense.weight.resize(2000 * 64); }, Status::kBadEncoderShape},
      {"encoder weight", [](GeneratorWeights& g) { g.encoder_dense.weight.pop_back(); }, Status::kBadEncoderShape},
      {"feature dim", [](GeneratorWeights& g) { g.feature_dim = 63; }, Status::kBadEncoderShape},
      {"mlp input", [](GeneratorWeights& g) { g.latent_dim = 32; }, Status::kBadMlpShape},
      {"mlp chain", [](GeneratorWeights& g) { g.mlp[2].in_features = 32; g.mlp[2].weight.resize(32 * 64); }, Status::kBadMlpShape},
      {"mlp bias", [](GeneratorWeights& g) { g.mlp[1].bias.resize(63); }, Status::kBadMlpShape},
      {"output width", [](GeneratorWeights& g) { g.mlp[3].out_features = 20; g.mlp[3].weight.resize(64 * 20); g.mlp[3].bias.resize(20); }, Status::kBadOutputLayer},
      {"output relu", [](GeneratorWeights& g) { g.mlp[3].relu = true; }, Status::kBadOutputLayer},
      {"no mlp", [](GeneratorWeights& g) { g.mlp.clear(); }, Status::kMissingField},
      {"module names", [](GeneratorWeights& g) { g.module_types[3] = "leg-wheel"; }, Status::kBadModuleTypes},
      {"module order", [](GeneratorWeights& g) { std::swap(g.module_types[1], g.module_types[2]); }, Status::kBadModuleTypes},
      {"module count", [](GeneratorWeights& g) { g.module_types.pop_back(); }, Status::kBadModuleTypes},
      {"ports", [](GeneratorWeights& g) { g.port_count = 4; }, Status::kBadPortCount},
      {"map cells", [](GeneratorWeights& g) { g.height_map.cells_x = 40; }, Status::kHeightMapMismatch},
      {"map cell size", [](GeneratorWeights& g) { g.height_map.cell_m = 0.1f; }, Status::kHeightMapMismatch},
      {"map origin", [](GeneratorWeights& g) { g.height_map.y_min_m = -1.0f; }, Status::kHeightMapMismatch},
      {"map scale", [](GeneratorWeights& g) { g.height_map.input_scale_per_m = 0.0f; }, Status::kHeightMapMismatch},
      {"nan weight", [](GeneratorWeights& g) { g.mlp[1].weight[7] = std::nanf(""); }, Status::kNonFiniteWeight},
      {"inf bias", [](GeneratorWeights& g) { g.convs[0].bias[0] = std::numeric_limits<float>::infinity(); }, Status::kNonFiniteWeight},
      {"terrain version 1", [](GeneratorWeights& g) { g.terrain_version = 1; }, Status::kTerrainVersionMismatch},
      {"no terrain version", [](GeneratorWeights& g) { g.terrain_version = 0; }, Status::kTerrainVersionMismatch},
      {"newer terrain version", [](GeneratorWeights& g) { g.terrain_version = kTerrainVersion + 1; }, Status::kTerrainVersionMismatch},
  };
  for (const Case& c : cases) {
    GeneratorWeights g = weights();
    c.edit(g);
    AlignedBytes buffer(model_file_bytes(g));
    Model m;
    const Status s = m.load(buffer.data(), buffer.size());
    EXPECT_EQ(s, c.want) << c.name << ": got " << runtime::status_name(s) << " (" << m.detail() << ")";
    EXPECT_FALSE(m.loaded()) << c.name;
    EXPECT_GT(std::strlen(m.detail()), 0u) << c.name;
  }
}

TEST(RuntimeLoader, StatusesHaveDistinctNamesAndMessages) {
  std::vector<std::string> names;
  for (int i = 0; i <= static_cast<int>(Status::kBadHedge); ++i) {
    const auto s = static_cast<Status>(i);
    EXPECT_STRNE(runtime::status_name(s), "unknown");
    EXPECT_GT(std::strlen(runtime::to_string(s)), 1u);
    for (const std::string& n : names) EXPECT_NE(n, runtime::status_name(s));
    names.emplace_back(runtime::status_name(s));
  }
}

TEST(RuntimeLoader, ReadsAFileIntoACallerBuffer) {
  const std::string bytes = model_file_bytes(weights());
  const std::string path = ::testing::TempDir() + "/runtime_loader_test.rgm";
  std::ofstream(path, std::ios::binary) << bytes;
  std::size_t size = 0;
  ASSERT_EQ(runtime::model_file_size(path.c_str(), &size), Status::kOk);
  EXPECT_EQ(size, bytes.size());
  AlignedBytes buffer(std::string(size, '\0'));
  std::size_t got = 0;
  ASSERT_EQ(runtime::read_model_file(path.c_str(), buffer.data(), buffer.size(), &got), Status::kOk);
  EXPECT_EQ(got, size);
  Model m;
  EXPECT_EQ(m.load(buffer.data(), got), Status::kOk);
  EXPECT_EQ(runtime::read_model_file(path.c_str(), buffer.data(), size - 1, &got), Status::kFileTooLarge);
  EXPECT_EQ(runtime::model_file_size((path + ".missing").c_str(), &size), Status::kFileOpenFailed);
  EXPECT_EQ(runtime::model_file_size(::testing::TempDir().c_str(), &size), Status::kFileOpenFailed);  // a directory
}

TEST(RuntimeLoader, SamplerRefusesSmallOrMisalignedArenas) {
  AlignedBytes buffer(model_file_bytes(weights()));
  Model m;
  ASSERT_EQ(m.load(buffer.data(), buffer.size()), Status::kOk);
  const std::size_t need = m.arena_bytes(8);
  AlignedBytes arena(std::string(need + 16, '\0'));
  runtime::Sampler s;
  EXPECT_EQ(s.init(m, arena.data(), need - 1, 8), Status::kArenaTooSmall);
  EXPECT_EQ(s.init(m, arena.data() + 4, need, 8), Status::kArenaMisaligned);
  EXPECT_EQ(s.init(m, arena.data(), need, 0), Status::kBadSampleCount);
  Model unloaded;
  EXPECT_EQ(s.init(unloaded, arena.data(), need, 8), Status::kModelNotLoaded);
  EXPECT_EQ(s.init(m, arena.data(), need, 8), Status::kOk);
}

}  // namespace
}  // namespace robogan
