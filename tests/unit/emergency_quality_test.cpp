// The emergency-answers figure on made-up tables: what it compares and how it summarises.
#include <gtest/gtest.h>

#include "experiments/emergency_quality.hpp"
#include "model_fixtures.hpp"

namespace robogan::experiments {
namespace {

std::vector<double> random_table(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> t(kDesignCount);
  for (double& j : t) j = 10 * rng.uniform();
  return t;
}

TEST(EmergencyQuality, ConstrainedOptimumIsTheBestDesignWithinTheLimits) {
  const std::vector<double> t = random_table(1);
  ModuleLimits l;
  l.set(Module::kWheel, 0);
  l.set(Module::kLeg, 2);
  double best = 0;
  for (int i = 0; i < kDesignCount; ++i)
    if (satisfies(design_from_index(i), l)) best = std::max(best, t[static_cast<std::size_t>(i)]);
  EXPECT_EQ(constrained_optimum(t, l), best);
  EXPECT_EQ(constrained_optimum(t, ModuleLimits{}), *std::max_element(t.begin(), t.end()));
}

TEST(EmergencyQuality, RandomQueriesCoverEveryKindAndRepeatWithTheSeed) {
  const std::vector<std::uint64_t> seeds{5, 6};
  const auto a = random_emergency_queries(seeds, 8, 3), b = random_emergency_queries(seeds, 8, 3);
  ASSERT_EQ(a.size(), 18u);  // per terrain: all available, then 8 limited
  std::set<std::string> kinds;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].limits.max, b[i].limits.max);
    kinds.insert(a[i].kind);
    EXPECT_EQ(a[i].kind == "all", a[i].limits.unlimited() && i % 9 == 0);
  }
  EXPECT_EQ(kinds.size(), 5u);
}

TEST(EmergencyQuality, FiguresAreRatiosToTheConstrainedOptimum) {
  GeneratorProposer model(testing::random_conditioned_generator(2), 16);
  const std::vector<std::uint64_t> seeds{7, 8};
  const std::vector<std::vector<double>> tables{random_table(7), random_table(8)};
  const auto queries = random_emergency_queries(seeds, 4, 1);
  const nlohmann::json r = emergency_quality(model, seeds, tables, queries, EmergencySettings{});
  ASSERT_EQ(r["queries"].size(), queries.size());
  for (const auto& q : r["queries"]) {
    const double opt = q["constrained_optimum_m"];
    EXPECT_LE(q["model_best_m"].get<double>(), opt + 1e-12);
    EXPECT_NEAR(q["model_ratio"].get<double>(), q["model_best_m"].get<double>() / opt, 1e-12);
    EXPECT_LE(q["designs"].size(), 5u);
    for (const char* rule : {"fill_most_plentiful", "drop_missing"}) EXPECT_LE(q[rule]["ratio"].get<double>(), 1 + 1e-12);
  }
  EXPECT_EQ(r["limited"]["model"]["queries"], 8);  // the "all" queries are not limited
  EXPECT_LE(r["limited"]["model"]["worst_tenth_mean"].get<double>(), r["limited"]["model"]["mean"].get<double>());
  EXPECT_THROW(emergency_quality(model, {7}, {tables[0]}, queries, EmergencySettings{}), std::invalid_argument);
}

TEST(EmergencyQuality, TheModelsBestIsTheBestOfItsDesignsEvenBelowZero) {
  // Robots that back off (J < 0) count as they are, for the model as for the person's rules.
  GeneratorProposer model(testing::random_conditioned_generator(2), 16);
  const std::vector<std::uint64_t> seeds{7};
  std::vector<double> table = random_table(7);
  for (double& j : table) j = -j;
  const nlohmann::json r = emergency_quality(model, seeds, {table}, random_emergency_queries(seeds, 4, 1), EmergencySettings{});
  for (const auto& q : r["queries"]) {
    double best = -1e9;
    for (const auto& d : q["designs"]) best = std::max(best, d["j_m"].get<double>());
    ASSERT_FALSE(q["designs"].empty());
    EXPECT_EQ(q["model_best_m"].get<double>(), best);
    EXPECT_LT(best, 0.0);
  }
}

}  // namespace
}  // namespace robogan::experiments
