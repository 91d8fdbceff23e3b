// The exported model against the trainer: the runtime's numbers on the folded float model must
// equal the trainer's un-folded double-precision inference pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "gan/design_ranking.hpp"
#include "gan/export.hpp"
#include "gan/inventory.hpp"
#include "gan/trainer.hpp"
#include "nn/port_softmax.hpp"
#include "robogan/model_writer.hpp"
#include "robogan/robogan_model_generated.h"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/sampler.hpp"

namespace robogan::gan {
namespace {

constexpr int kSamples = 64;

// Batch-norm statistics and affine parameters far from their initial 0/1, so that folding them
// is actually exercised.
void perturb_norms(Generator& g, std::uint64_t seed) {
  Rng rng(seed);
  for (nn::BatchNorm* bn : g.norms())
    for (Eigen::Index i = 0; i < bn->running_mean.size(); ++i) {
      bn->running_mean(i) = 0.5 * rng.normal();
      bn->running_var(i) = 0.2 + 2.0 * rng.uniform();
      bn->gamma.value(i, 0) = 0.5 + rng.uniform();
      bn->beta.value(i, 0) = 0.3 * rng.normal();
    }
}

struct Exported {
  std::vector<std::uint64_t> storage;  // 8-byte aligned; the arena below is 16
  runtime::Model model;
  explicit Exported(const GeneratorWeights& w) {
    const std::string bytes = model_file_bytes(w);
    storage.resize(bytes.size() / 8 + 2);
    // Shift to a 16-byte boundary if the vector's 8-byte alignment is not already one.
    auto* base = reinterpret_cast<unsigned char*>(storage.data());
    if (reinterpret_cast<std::uintptr_t>(base) % 16 != 0) base += 8;
    std::copy(bytes.begin(), bytes.end(), base);
    status = model.load(base, bytes.size());
  }
  runtime::Status status = runtime::Status::kOk;
};

struct alignas(16) ArenaBlock {
  unsigned char b[16];
};

NetConfig net_config(bool inventory_conditioned) {
  NetConfig c;
  c.inventory_inputs = inventory_conditioned ? kInventoryInputs : 0;
  return c;
}

// Limits the exported model is asked under: none, then (for the conditioned one) a few kits.
std::vector<ModuleLimits> limits_to_try(bool inventory_conditioned) {
  std::vector<ModuleLimits> out(1);
  if (!inventory_conditioned) return out;
  ModuleLimits l;
  l.set(Module::kWheel, 0);
  out.push_back(l);
  l.set(Module::kLeg, 2);
  l.set(Module::kLegWheel, 3);
  out.push_back(l);
  return out;
}

// The fixture's generator (the paper's, or conditioned on the inventory too), folded, loaded
// and ready to sample inside its arena.
class ExportTest : public ::testing::TestWithParam<bool> {
 protected:
  ExportTest() : rng_(11), generator_(net_config(GetParam()), rng_) { perturb_norms(generator_, 12); }
  void SetUp() override {
    exported_ = std::make_unique<Exported>(fold_generator(generator_));
    ASSERT_EQ(exported_->status, runtime::Status::kOk) << exported_->model.detail();
    arena_.resize(exported_->model.arena_bytes(kSamples) / 16 + 1);
    ASSERT_EQ(sampler_.init(exported_->model, arena_.data(), arena_.size() * 16, kSamples), runtime::Status::kOk);
  }
  void encode(const Terrain& terrain) {
    const HeightMap map = rasterize(terrain);
    const std::vector<float> heights(map.begin(), map.end());
    ASSERT_EQ(sampler_.encode_terrain(heights.data(), HeightMapGeometry::kCellsX, HeightMapGeometry::kCellsY), runtime::Status::kOk);
  }
  Rng rng_;
  Generator generator_;
  std::unique_ptr<Exported> exported_;
  std::vector<ArenaBlock> arena_;
  runtime::Sampler sampler_;
};

TEST_P(ExportTest, FoldedModelAgreesWithTheReferenceForwardPass) {
  runtime::Sampler& sampler = sampler_;

  double worst = 0;
  for (const ModuleLimits& limits : limits_to_try(GetParam()))
  for (std::uint64_t terrain_seed : {5u, 77u, 1001u}) {
    const Terrain terrain = terrain_from_seed(terrain_seed);
    encode(terrain);
    Rng zrng(terrain_seed);
    const Mat z = latent_batch(generator_.config.feature_dim, 16, zrng);
    std::vector<float> zf(static_cast<std::size_t>(z.size()));
    for (Eigen::Index k = 0; k < z.cols(); ++k)
      for (Eigen::Index i = 0; i < z.rows(); ++i) zf[static_cast<std::size_t>(k * z.rows() + i)] = static_cast<float>(z(i, k));
    std::vector<float> probs(static_cast<std::size_t>(z.cols()) * nn::kLogits);
    ASSERT_EQ(sampler.probabilities_for_latents(zf.data(), static_cast<int>(z.cols()), probs.data(), limits), runtime::Status::kOk);

    const Mat reference = generator_probabilities(generator_, terrain, z, limits);
    for (Eigen::Index k = 0; k < z.cols(); ++k)
      for (int l = 0; l < nn::kLogits; ++l)
        worst = std::max(worst, std::abs(reference(l, k) - static_cast<double>(probs[static_cast<std::size_t>(k * nn::kLogits + l)])));
  }
  EXPECT_LT(worst, 1e-5);
  // The perturbed network is not trivially uniform: the comparison above sees real variation.
  const Mat p = generator_probabilities(generator_, terrain_from_seed(5), Mat::Zero(generator_.config.feature_dim, 1));
  EXPECT_GT(p.maxCoeff() - p.minCoeff(), 0.05);
}

TEST_P(ExportTest, RuntimeQueryHasTheTrainersLatentsAndProbabilityMass) {
  runtime::Sampler& sampler = sampler_;
  const Terrain terrain = terrain_from_seed(1003);
  encode(terrain);

  for (const ModuleLimits& limits : limits_to_try(GetParam())) {
  runtime::QueryOptions options;
  options.limits = limits;
  options.samples = kSamples;
  options.seed = 42;
  runtime::RankedDesign designs[8];
  int written = 0;
  ASSERT_EQ(sampler.query(options, designs, 8, &written), runtime::Status::kOk);
  ASSERT_EQ(written, 8);

  // The runtime's determinism contract: z_k[i] is normal draw k * P + i of Rng(mix_seed(seed, 1)),
  // which is the trainer's latent_batch column order.
  Rng zrng(mix_seed(options.seed, 1));
  const Mat z = latent_batch(generator_.config.feature_dim, kSamples, zrng);
  for (int k = 0; k < kSamples; ++k)
    for (int i = 0; i < generator_.config.feature_dim; ++i) ASSERT_FLOAT_EQ(sampler.latent(k, i), static_cast<float>(z(i, k)));

  const DesignMass mass = design_mass(generator_, terrain, kSamples, mix_seed(options.seed, 1), limits);
  for (int r = 0; r < written; ++r) {
    const double trainer_mass = mass.mass[static_cast<std::size_t>(design_index(designs[r].design))];
    EXPECT_NEAR(designs[r].probability, trainer_mass, 1e-5 * trainer_mass) << to_string(designs[r].design);
    if (r > 0) {
      EXPECT_GE(designs[r - 1].probability, designs[r].probability);
    }
  }
  if (limits.unlimited()) {
    // The runtime's first design is the trainer's most probable design overall.
    EXPECT_EQ(to_string(designs[0].design), to_string(top_designs(mass, 1)[0]));
  }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperAndInventoryConditioned, ExportTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "conditioned" : "paper"; });

TEST(Export, ModelCarriesTheTrainingRecord) {
  TrainConfig config;
  config.seed = 77;
  config.preset = "quick";
  Trainer trainer(config);
  Exported e(export_weights(trainer));
  ASSERT_EQ(e.status, runtime::Status::kOk) << e.model.detail();
  const auto* info = e.model.flatbuffer()->training();
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->seed(), 77u);
  EXPECT_EQ(info->preset()->str(), "quick");
  TrainConfig recorded;
  apply_config_json(info->config_json()->str(), "model", recorded);
  EXPECT_EQ(config_to_json(recorded), config_to_json(config));
  EXPECT_EQ(e.model.latent_dim(), config.net.feature_dim);
  EXPECT_EQ(e.model.mlp_count(), config.net.hidden_layers + 1);
  // The field computer's budget: the default model file stays within 1 MiB.
  EXPECT_LE(e.model.file_bytes(), std::size_t{1} << 20);
}

}  // namespace
}  // namespace robogan::gan
