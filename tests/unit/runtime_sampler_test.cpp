// The sampler against the double-precision reference forward pass, and the constrained search
// against brute force over all 4096 designs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "model_fixtures.hpp"
#include "robogan/hedge.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/random.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/sampler.hpp"
#include "robogan/terrain.hpp"

namespace robogan {
namespace {

using runtime::ConstraintMode;
using runtime::QueryOptions;
using runtime::QueryStats;
using runtime::RankedDesign;
using runtime::Status;
using Probs = std::array<double, kPortCount * kModuleTypeCount>;

constexpr int kMaxSamples = 64;

std::vector<float> height_map(std::uint64_t terrain_seed) {
  const HeightMap map = rasterize(terrain_from_seed(terrain_seed));
  return std::vector<float>(map.begin(), map.end());
}

// A loaded model with its sampler and arena.
struct Loaded {
  explicit Loaded(std::uint64_t seed) : Loaded(testing::random_default_generator(seed)) {}
  explicit Loaded(GeneratorWeights w, int max_samples = kMaxSamples) : weights(std::move(w)), file(model_file_bytes(weights)) {
    EXPECT_EQ(model.load(file.data(), file.size()), Status::kOk) << model.detail();
    arena.emplace(std::string(model.arena_bytes(max_samples), '\0'));
    EXPECT_EQ(sampler.init(model, arena->data(), arena->size(), max_samples), Status::kOk);
  }
  GeneratorWeights weights;
  testing::AlignedBytes file;
  runtime::Model model;
  std::optional<testing::AlignedBytes> arena;
  runtime::Sampler sampler;
};

ModuleLimits random_limits(Rng& rng) {
  ModuleLimits l;
  for (Module m : {Module::kLeg, Module::kWheel, Module::kLegWheel}) l.set(m, static_cast<int>(rng.below(8)) % 7);
  return l;
}

TEST(RuntimeSampler, ProbabilitiesAgreeWithTheReferenceForwardPass) {
  Loaded l(3);
  for (std::uint64_t terrain : {1u, 4u, 9u}) {
    const std::vector<float> map = height_map(terrain);
    ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
    const auto z = testing::runtime_latents(100 + terrain, 8, 64);
    std::vector<float> zf;
    for (const auto& zk : z) zf.insert(zf.end(), zk.begin(), zk.end());
    std::vector<float> probs(8 * 24);
    ASSERT_EQ(l.sampler.probabilities_for_latents(zf.data(), 8, probs.data()), Status::kOk);
    double spread = 0;
    for (int k = 0; k < 8; ++k) {
      const Probs want = testing::reference_port_probabilities(l.weights, map, z[static_cast<std::size_t>(k)]);
      for (int i = 0; i < 24; ++i) {
        EXPECT_NEAR(probs[static_cast<std::size_t>(k * 24 + i)], want[static_cast<std::size_t>(i)], 1e-5) << "terrain " << terrain << " z " << k << " logit " << i;
        spread = std::max(spread, want[static_cast<std::size_t>(i)]);
      }
    }
    // The random model is not degenerate: some port type is clearly preferred.
    EXPECT_GT(spread, 0.5);
  }
}

// Encodes a terrain, runs n latent vectors (from z_seed) under `limits` and checks every port
// probability against the reference forward pass; returns the runtime's probabilities.
std::vector<float> expect_reference_probabilities(Loaded& l, std::uint64_t terrain, int n, std::uint64_t z_seed,
                                                  const ModuleLimits& limits = {}) {
  const std::vector<float> map = height_map(terrain);
  EXPECT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  const auto z = testing::runtime_latents(z_seed, n, l.model.latent_dim());
  std::vector<float> zf;
  for (const auto& zk : z) zf.insert(zf.end(), zk.begin(), zk.end());
  std::vector<float> probs(static_cast<std::size_t>(n) * 24);
  EXPECT_EQ(l.sampler.probabilities_for_latents(zf.data(), n, probs.data(), limits), Status::kOk);
  for (int k = 0; k < n; ++k) {
    const Probs want = testing::reference_port_probabilities(l.weights, map, z[static_cast<std::size_t>(k)], limits);
    for (int i = 0; i < 24; ++i) EXPECT_NEAR(probs[static_cast<std::size_t>(k * 24 + i)], want[static_cast<std::size_t>(i)], 1e-5);
  }
  return probs;
}

TEST(RuntimeSampler, AnotherArchitectureAgreesWithTheReferenceToo) {
  // Kernel 1, stride 4, odd sizes, a two-layer generator: nothing is tied to the default shapes.
  Loaded l(testing::random_tiny_generator(2), 4);
  expect_reference_probabilities(l, 5, 4, 8);
}

TEST(RuntimeSampler, InventoryConditionedModelAgreesWithTheReferenceUnderEachLimits) {
  Loaded l(testing::random_conditioned_generator(6), 8);
  Rng rng(12);
  const std::vector<float> unlimited = expect_reference_probabilities(l, 3, 8, 9);
  for (int trial = 0; trial < 5; ++trial) {
    const ModuleLimits limits = random_limits(rng);
    if (limits.unlimited()) continue;
    EXPECT_NE(expect_reference_probabilities(l, 3, 8, 9, limits), unlimited) << "the limits are an input of the network";
  }
  // A query runs the network under its own limits: the exact mode's answers stay feasible.
  ModuleLimits no_wheels;
  no_wheels.set(Module::kWheel, 0);
  RankedDesign out[5];
  int written = 0;
  QueryOptions q;
  q.samples = 8;
  q.limits = no_wheels;
  ASSERT_EQ(l.sampler.query(q, out, 5, &written), Status::kOk);
  ASSERT_GT(written, 0);
  for (int i = 0; i < written; ++i) EXPECT_TRUE(satisfies(out[i].design, no_wheels));
}

TEST(RuntimeSampler, QueryForAFixedSeedAgreesWithTheReference) {
  Loaded l(4);
  const std::vector<float> map = height_map(6);
  ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  QueryOptions q;
  q.samples = 32;
  q.seed = 77;
  ASSERT_TRUE(parse_module_limits("leg=2,wheel=4,legwheel=0", &q.limits, nullptr) == LimitsParseError::kOk);
  RankedDesign out[5];
  int n = 0;
  ASSERT_EQ(l.sampler.query(q, out, 5, &n), Status::kOk);
  ASSERT_EQ(n, 5);
  const auto z = testing::runtime_latents(q.seed, q.samples, 64);
  std::vector<Probs> ref;
  for (const auto& zk : z) ref.push_back(testing::reference_port_probabilities(l.weights, map, zk));
  for (int k = 0; k < q.samples; ++k)
    for (int i = 0; i < 64; ++i) ASSERT_EQ(l.sampler.latent(k, i), static_cast<float>(z[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)]));
  for (int i = 0; i < n; ++i) {
    double mass = 0;
    for (const Probs& p : ref) mass += testing::design_probability(p, out[i].design);
    EXPECT_NEAR(out[i].probability, mass / q.samples, 1e-5) << to_string(out[i].design);
    EXPECT_TRUE(satisfies(out[i].design, q.limits));
    if (i > 0) { EXPECT_GE(out[i - 1].probability, out[i].probability); }
  }
  // Each sample's chosen design is the reference's most probable feasible one.
  for (int k = 0; k < q.samples; ++k) {
    double best = -1;
    for (int d = 0; d < kDesignCount; ++d)
      if (satisfies(design_from_index(d), q.limits)) best = std::max(best, testing::design_probability(ref[static_cast<std::size_t>(k)], design_from_index(d)));
    EXPECT_NEAR(testing::design_probability(ref[static_cast<std::size_t>(k)], l.sampler.chosen_design(k)), best, 1e-5 * std::max(best, 1e-3));
  }
}

TEST(RuntimeSampler, EveryDesignIsFeasibleAndEachSampleGetsItsMostProbableFeasibleDesign) {
  Loaded l(5);
  Rng rng(2024);
  int checked_samples = 0;
  for (int round = 0; round < 60; ++round) {
    if (round % 10 == 0) {
      const std::vector<float> map = height_map(round);
      ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
    }
    QueryOptions q;
    q.samples = 16;
    q.seed = static_cast<std::uint64_t>(round);
    q.limits = random_limits(rng);
    q.mode = round % 3 == 2 ? ConstraintMode::kFilterFallback : ConstraintMode::kExact;
    RankedDesign out[10];
    int n = 0;
    QueryStats stats;
    ASSERT_EQ(l.sampler.query(q, out, 10, &n, &stats), Status::kOk);
    ASSERT_GE(n, 1);
    std::set<int> distinct;
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(satisfies(out[i].design, q.limits)) << to_string(out[i].design);
      distinct.insert(design_index(out[i].design));
      EXPECT_GT(out[i].probability_given_limits, 0.0);
      EXPECT_LE(out[i].probability_given_limits, 1.0 + 1e-9);
    }
    EXPECT_EQ(static_cast<int>(distinct.size()), n);
    if (q.mode == ConstraintMode::kFilterFallback) continue;
    for (int k = 0; k < q.samples; ++k) {
      const float* p = l.sampler.port_probabilities(k);
      auto prob = [p](const Design& d) {
        double v = 1;
        for (int port = 0; port < kPortCount; ++port) v *= p[port * 4 + static_cast<int>(d.ports[static_cast<std::size_t>(port)])];
        return v;
      };
      double best = -1, feasible = 0;
      for (int d = 0; d < kDesignCount; ++d) {
        const Design dd = design_from_index(d);
        if (!satisfies(dd, q.limits)) continue;
        best = std::max(best, prob(dd));
        feasible += prob(dd);
      }
      const Design chosen = l.sampler.chosen_design(k);
      EXPECT_TRUE(satisfies(chosen, q.limits));
      EXPECT_NEAR(prob(chosen), best, 1e-9 + 1e-5 * best) << "round " << round << " sample " << k;
      ++checked_samples;
    }
    // The reported feasible mass is the brute-force one (mean over the samples).
    double feasible_mass = 0;
    for (int k = 0; k < q.samples; ++k) {
      const float* p = l.sampler.port_probabilities(k);
      for (int d = 0; d < kDesignCount; ++d) {
        const Design dd = design_from_index(d);
        if (!satisfies(dd, q.limits)) continue;
        double v = 1;
        for (int port = 0; port < kPortCount; ++port) v *= p[port * 4 + static_cast<int>(dd.ports[static_cast<std::size_t>(port)])];
        feasible_mass += v;
      }
    }
    EXPECT_NEAR(stats.feasible_mass, feasible_mass / q.samples, 1e-6);
  }
  EXPECT_EQ(checked_samples, 40 * 16);
}

TEST(RuntimeSampler, ExactModeFindsMoreProbableDesignsThanFilterAndFallback) {
  Loaded l(6);
  const std::vector<float> map = height_map(3);
  ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  Rng rng(9);
  double exact_total = 0, filter_total = 0;
  int fallbacks = 0;
  for (int i = 0; i < 40; ++i) {
    QueryOptions q;
    q.seed = static_cast<std::uint64_t>(i);
    q.limits = random_limits(rng);
    RankedDesign a[1], b[1];
    int n = 0;
    QueryStats stats;
    ASSERT_EQ(l.sampler.query(q, a, 1, &n), Status::kOk);
    q.mode = ConstraintMode::kFilterFallback;
    ASSERT_EQ(l.sampler.query(q, b, 1, &n, &stats), Status::kOk);
    fallbacks += stats.fallbacks;
    // Same latent samples (same seed), so the masses are comparable: exact is never worse.
    EXPECT_GE(a[0].probability, b[0].probability * (1 - 1e-9));
    exact_total += a[0].probability;
    filter_total += b[0].probability;
  }
  EXPECT_GT(fallbacks, 0);
  EXPECT_GT(exact_total, filter_total);
}

TEST(RuntimeSampler, UnconstrainedQueryIsDeterministicAndRanked) {
  Loaded l(7);
  const std::vector<float> map = height_map(2);
  ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  QueryOptions q;
  q.seed = 5;
  RankedDesign a[8], b[8], c[8];
  int na = 0, nb = 0, nc = 0;
  ASSERT_EQ(l.sampler.query(q, a, 8, &na), Status::kOk);
  ASSERT_EQ(l.sampler.query(q, b, 8, &nb), Status::kOk);
  q.seed = 6;
  ASSERT_EQ(l.sampler.query(q, c, 8, &nc), Status::kOk);
  ASSERT_EQ(na, nb);
  ASSERT_EQ(na, 8);
  double sum = 0;
  bool differs = false;
  for (int i = 0; i < na; ++i) {
    EXPECT_EQ(a[i].design, b[i].design);
    EXPECT_EQ(a[i].probability, b[i].probability);
    if (i > 0) { EXPECT_GE(a[i - 1].probability, a[i].probability); }
    sum += a[i].probability;
    differs = differs || a[i].probability != c[i].probability;
    EXPECT_NEAR(a[i].probability_given_limits, a[i].probability, 1e-6);  // no limits: feasible mass 1
  }
  EXPECT_LE(sum, 1.0 + 1e-9);
  EXPECT_TRUE(differs);
  // The samples' votes add up to at most K.
  int votes = 0;
  for (int i = 0; i < na; ++i) votes += a[i].chosen_by_samples;
  EXPECT_LE(votes, q.samples);
  EXPECT_GT(votes, 0);
}

TEST(RuntimeSampler, TightestLimitsLeaveOnlyTheEmptyChassis) {
  Loaded l(8);
  const std::vector<float> map = height_map(1);
  ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  for (ConstraintMode mode : {ConstraintMode::kExact, ConstraintMode::kFilterFallback}) {
    QueryOptions q;
    q.mode = mode;
    ASSERT_EQ(parse_module_limits("leg=0,wheel=0,legwheel=0", &q.limits, nullptr), LimitsParseError::kOk);
    RankedDesign out[5];
    int n = 0;
    ASSERT_EQ(l.sampler.query(q, out, 5, &n), Status::kOk);
    ASSERT_EQ(n, 1);
    EXPECT_EQ(to_string(out[0].design), "nnnnnn");
    EXPECT_NEAR(out[0].probability_given_limits, 1.0, 1e-9);
  }
}

TEST(RuntimeSampler, BadInputsAreRefused) {
  Loaded l(9);
  RankedDesign out[5];
  int n = -1;
  QueryOptions q;
  EXPECT_EQ(l.sampler.query(q, out, 5, &n), Status::kTerrainNotEncoded);
  EXPECT_EQ(n, 0);
  std::vector<float> map = height_map(1);
  EXPECT_EQ(l.sampler.encode_terrain(map.data(), 40, 20), Status::kHeightMapSizeMismatch);
  map[17] = std::nanf("");
  EXPECT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kNonFiniteHeight);
  EXPECT_EQ(l.sampler.query(q, out, 5, &n), Status::kTerrainNotEncoded);  // a failed encode leaves none
  map[17] = 0.0f;
  ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  q.samples = kMaxSamples + 1;
  EXPECT_EQ(l.sampler.query(q, out, 5, &n), Status::kBadSampleCount);
  q.samples = 0;
  EXPECT_EQ(l.sampler.query(q, out, 5, &n), Status::kBadSampleCount);
  q.samples = 8;
  q.limits.max[1] = -1;
  EXPECT_EQ(l.sampler.query(q, out, 5, &n), Status::kBadLimits);
  q.limits = ModuleLimits();
  EXPECT_EQ(l.sampler.query(q, out, -1, &n), Status::kBadCount);
  EXPECT_EQ(l.sampler.query(q, out, 0, &n), Status::kOk);
  EXPECT_EQ(n, 0);
}

// The performance head: every design within the limits scored, the best first, against the
// double-precision reference over all 4096 designs.
TEST(RuntimeSampler, PerformanceHeadRanksEveryFeasibleDesignByPredictedJ) {
  Loaded l(testing::random_headed_generator(6));
  ASSERT_TRUE(l.model.has_head());
  Rng rng(77);
  for (std::uint64_t terrain : {2u, 5u}) {
    const std::vector<float> map = height_map(terrain);
    ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
    std::vector<double> reference(kDesignCount);
    for (int i = 0; i < kDesignCount; ++i) reference[static_cast<std::size_t>(i)] = testing::reference_predicted_j(l.weights, map, design_from_index(i));
    for (int q = 0; q < 6; ++q) {
      QueryOptions o;
      o.samples = 16;
      o.seed = static_cast<std::uint64_t>(q);
      if (q > 0) o.limits = random_limits(rng);
      std::vector<int> feasible;
      for (int i = 0; i < kDesignCount; ++i)
        if (satisfies(design_from_index(i), o.limits)) feasible.push_back(i);
      std::stable_sort(feasible.begin(), feasible.end(), [&](int a, int b) {
        return reference[static_cast<std::size_t>(a)] > reference[static_cast<std::size_t>(b)];
      });
      RankedDesign out[8];
      int written = 0;
      QueryStats stats;
      ASSERT_EQ(l.sampler.query(o, out, 8, &written, &stats), Status::kOk);
      EXPECT_EQ(stats.candidates, static_cast<int>(feasible.size())) << format_limits(o.limits, LimitsStyle::kArgument);
      ASSERT_EQ(written, std::min<int>(8, static_cast<int>(feasible.size())));
      for (int i = 0; i < written; ++i) {
        EXPECT_TRUE(satisfies(out[i].design, o.limits));
        EXPECT_NEAR(out[i].predicted_j_m, reference[static_cast<std::size_t>(design_index(out[i].design))], 1e-3);
        // The same score as the reference's i-th best (float sums may swap near-ties).
        EXPECT_NEAR(out[i].predicted_j_m, reference[static_cast<std::size_t>(feasible[static_cast<std::size_t>(i)])], 1e-3);
        if (i > 0) {
          EXPECT_GE(out[i - 1].predicted_j_m, out[i].predicted_j_m);
        }
        EXPECT_GT(out[i].probability, 0.0);
      }
    }
  }
}

// With a prior weight w the ranking score is predicted J + w * sum_p log(mean_k P_k(port p's module)).
TEST(RuntimeSampler, PerformanceHeadWithTheGeneratorAsPriorRanksByTheBlendedScore) {
  GeneratorWeights g = testing::random_headed_generator(9);
  constexpr double kWeight = 0.6;  // m per nat: where prior and head trade off, so that its scaling shows
  g.head->prior_weight_m = static_cast<float>(kWeight);
  Loaded l(g);
  const std::vector<float> map = height_map(4);
  ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  QueryOptions o;
  o.samples = 12;
  o.seed = 21;
  o.limits.set(Module::kWheel, 0);  // legs only: little of the generator's mass is left
  o.limits.set(Module::kLegWheel, 0);
  std::array<double, kPortCount * kModuleTypeCount> mean{};
  double feasible_mass = 0;  // mean over the samples of P(a design within the limits | z)
  const auto port = [](const Design& d, int p) { return static_cast<std::size_t>(p * kModuleTypeCount + static_cast<int>(d.ports[static_cast<std::size_t>(p)])); };
  for (const auto& z : testing::runtime_latents(o.seed, o.samples, 64)) {
    const Probs p = testing::reference_port_probabilities(g, map, z);
    for (std::size_t i = 0; i < mean.size(); ++i) mean[i] += p[i] / o.samples;
    for (int i = 0; i < kDesignCount; ++i) {
      const Design d = design_from_index(i);
      if (!satisfies(d, o.limits)) continue;
      double pd = 1;
      for (int q = 0; q < kPortCount; ++q) pd *= p[port(d, q)];
      feasible_mass += pd / o.samples;
    }
  }
  ASSERT_LT(feasible_mass, 0.05);  // the limits take mass away: the weight is less than the model's
  const auto ranking = [&](double weight) {
    std::vector<std::pair<double, int>> score;
    for (int i = 0; i < kDesignCount; ++i) {
      const Design d = design_from_index(i);
      if (!satisfies(d, o.limits)) continue;
      double prior = 0;
      for (int p = 0; p < kPortCount; ++p) prior += std::log(mean[port(d, p)]);
      score.push_back({testing::reference_predicted_j(g, map, d) + weight * prior, i});
    }
    std::stable_sort(score.begin(), score.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    return score;
  };
  const std::vector<std::pair<double, int>> score = ranking(kWeight * std::pow(feasible_mass, 0.05));
  const std::vector<std::pair<double, int>> unscaled = ranking(kWeight);
  RankedDesign out[6];
  int written = 0;
  ASSERT_EQ(l.sampler.query(o, out, 6, &written), Status::kOk);
  ASSERT_EQ(written, 6);
  for (int i = 0; i < written; ++i) {
    const int index = design_index(out[i].design);
    double mine = 0;
    for (const auto& [s, d] : score)
      if (d == index) mine = s;
    EXPECT_NEAR(mine, score[static_cast<std::size_t>(i)].first, 2e-3) << i << " " << to_string(out[i].design);
    EXPECT_NEAR(out[i].predicted_j_m, testing::reference_predicted_j(g, map, out[i].design), 1e-3);
  }
  bool scaled_differs = false;  // the weight's scaling changed the answer
  for (int i = 0; i < written; ++i) scaled_differs |= design_index(out[i].design) != unscaled[static_cast<std::size_t>(i)].second;
  EXPECT_TRUE(scaled_differs) << "mass within the limits " << feasible_mass;
  // The prior changes the answer: without it the first design differs or the order does.
  g.head->prior_weight_m = 0.0f;
  Loaded plain(g);
  ASSERT_EQ(plain.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  RankedDesign out0[6];
  ASSERT_EQ(plain.sampler.query(o, out0, 6, &written), Status::kOk);
  bool differs = false;
  for (int i = 0; i < 6; ++i) differs |= out0[i].design != out[i].design;
  EXPECT_TRUE(differs);
}

TEST(RuntimeSampler, RankingByProbabilityIgnoresTheHeadAndPredictedJNeedsOne) {
  GeneratorWeights headed = testing::random_headed_generator(8);
  GeneratorWeights plain = headed;
  plain.head.reset();
  Loaded with(headed), without(plain);
  const std::vector<float> map = height_map(3);
  ASSERT_EQ(with.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  ASSERT_EQ(without.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
  QueryOptions o;
  o.seed = 4;
  o.limits.set(Module::kWheel, 2);
  o.ranking = runtime::Ranking::kProbability;
  RankedDesign a[10], b[10];
  int na = 0, nb = 0;
  ASSERT_EQ(with.sampler.query(o, a, 10, &na), Status::kOk);
  ASSERT_EQ(without.sampler.query(o, b, 10, &nb), Status::kOk);
  ASSERT_EQ(na, nb);
  for (int i = 0; i < na; ++i) {
    EXPECT_EQ(a[i].design, b[i].design);
    EXPECT_EQ(a[i].probability, b[i].probability);
    EXPECT_EQ(a[i].predicted_j_m, 0.0f);
  }
  o.ranking = runtime::Ranking::kPredictedJ;
  EXPECT_EQ(without.sampler.query(o, b, 10, &nb), Status::kNoPerformanceHead);
  EXPECT_EQ(nb, 0);
  EXPECT_EQ(with.sampler.query(o, a, 10, &na), Status::kOk);
  EXPECT_GT(na, 0);
}

// Hedged answers: the first answers are the unhedged query's, each hedge is the best-ranked design
// within the limits that does without the type every answer above it uses, and the query's
// answers fill the rest; with a head (one walk per hedge) and without (a query per hedge).
TEST(RuntimeSampler, HedgedAnswersDoWithoutTheTypeTheAnswersAboveRelyOn) {
  GeneratorWeights headed = testing::random_headed_generator(12);
  GeneratorWeights plain = headed;
  plain.head.reset();
  Rng rng(5);
  for (GeneratorWeights* w : {&headed, &plain}) {
    Loaded l(*w);
    int total_hedges = 0;
    for (std::uint64_t terrain : {1u, 4u}) {
      const std::vector<float> map = height_map(terrain);
      ASSERT_EQ(l.sampler.encode_terrain(map.data(), kMapCellsX, kMapCellsY), Status::kOk);
      for (int q = 0; q < 4; ++q) {
        QueryOptions o;
        o.samples = 16;
        o.seed = static_cast<std::uint64_t>(q);
        if (q > 1) o.limits = random_limits(rng);
        RankedDesign plain_out[10], hedged_out[10];
        int np = 0, nh = 0;
        ASSERT_EQ(l.sampler.query(o, plain_out, 10, &np), Status::kOk);
        o.hedge = 2;
        std::vector<Design> plain_chosen;
        for (int k = 0; k < o.samples; ++k) plain_chosen.push_back(l.sampler.chosen_design(k));
        ASSERT_EQ(l.sampler.query(o, hedged_out, 10, &nh), Status::kOk);
        const std::string what = format_limits(o.limits, LimitsStyle::kArgument) + (w->head ? " (head)" : " (no head)");
        // Hedges are described against the query's own samples, which the sampler holds after it.
        ASSERT_EQ(l.sampler.last_samples(), o.samples) << what;
        for (int k = 0; k < o.samples; ++k) EXPECT_EQ(l.sampler.chosen_design(k), plain_chosen[static_cast<std::size_t>(k)]) << what;
        for (int i = 0; i < nh; ++i) {
          int votes = 0;
          for (const Design& c : plain_chosen) votes += c == hedged_out[i].design;
          EXPECT_EQ(hedged_out[i].chosen_by_samples, votes) << what << ": " << to_string(hedged_out[i].design);
          EXPECT_LE(hedged_out[i].probability_given_limits, 1.0) << what;
        }
        ASSERT_LE(nh, np) << what;
        std::set<int> seen;
        Reliance above;
        int hedges = 0;
        for (int i = 0; i < nh; ++i) {
          const RankedDesign& r = hedged_out[i];
          EXPECT_TRUE(satisfies(r.design, o.limits)) << what;
          EXPECT_TRUE(seen.insert(design_index(r.design)).second) << what << ": " << to_string(r.design) << " twice";
          if (i < np - 2) {
            EXPECT_EQ(r.design, plain_out[i].design) << what;
            EXPECT_EQ(r.hedges, Module::kNone);
          } else if (r.hedges != Module::kNone) {
            ++hedges;
            EXPECT_EQ(r.hedges, above.most_relied_on()) << what;
            EXPECT_EQ(module_counts(r.design)[static_cast<std::size_t>(r.hedges)], 0) << what;
            EXPECT_NE(r.design, Design{}) << what << ": the empty chassis as a hedge";
            // The best of the query's own ranking without that type.
            QueryOptions without = o;
            without.hedge = 0;
            without.limits = without_type(o.limits, r.hedges);
            RankedDesign best[1];
            int nb = 0;
            ASSERT_EQ(l.sampler.query(without, best, 1, &nb), Status::kOk);
            ASSERT_EQ(nb, 1);
            EXPECT_EQ(r.design, best[0].design) << what;
          } else {
            // Not hedged: the list relies on no type, or without it the limits leave no module
            // (the empty chassis is no hedge).
            const Module t = above.most_relied_on();
            EXPECT_TRUE(t == Module::kNone || without_type(o.limits, t).none_left()) << what << ": answer " << i << " was not hedged";
            EXPECT_NE(r.design, Design{}) << what;
          }
          above.add(r.design);
        }
        total_hedges += hedges;
      }
    }
    EXPECT_GT(total_hedges, 0) << (w->head ? "head" : "no head") << ": no query was hedged";
    QueryOptions bad;
    bad.hedge = kMaxHedge + 1;
    RankedDesign out[10];
    int n = 0;
    EXPECT_EQ(l.sampler.query(bad, out, 10, &n), Status::kBadHedge);
    bad.hedge = -1;
    EXPECT_EQ(l.sampler.query(bad, out, 10, &n), Status::kBadHedge);
  }
}

}  // namespace
}  // namespace robogan
