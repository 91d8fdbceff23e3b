// The paper's comparison methods without the simulator (a toy J): random designs within limits,
// the GA searches, the policy gradient, and the learned baselines' learning, determinism and
// checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "baselines/ga_search.hpp"
#include "baselines/learned_baseline.hpp"
#include "baselines/q_learning.hpp"
#include "baselines/random_search.hpp"
#include "nn/port_softmax.hpp"
#include "nn/serialize.hpp"
#include "toy_evaluator.hpp"

namespace robogan::baselines {
namespace {

using robogan::testing::toy_j;
using robogan::testing::ToyEvaluator;

TEST(RandomSearch, FeasibleDesignsKeepTheLimitsAndStillVary) {
  Rng rng(3);
  for (int t = 1; t < kModuleTypeCount; ++t)
    for (int limit = 0; limit <= 3; ++limit) {
      ModuleLimits limits;
      limits.set(static_cast<Module>(t), limit);
      std::set<int> seen;
      for (int k = 0; k < 50; ++k) {
        const Design d = random_feasible_design(limits, rng);
        EXPECT_TRUE(satisfies(d, limits)) << to_string(d);
        seen.insert(design_index(d));
      }
      EXPECT_GT(seen.size(), 30u);
    }
  // Every type at zero: only the empty chassis qualifies, found without endless rejection.
  ModuleLimits none;
  for (Module m : {Module::kLeg, Module::kWheel, Module::kLegWheel}) none.set(m, 0);
  EXPECT_EQ(to_string(random_feasible_design(none, rng)), "nnnnnn");
}

TEST(GaSearch, FindsTheToyOptimumAndRepeatsWithTheSeed) {
  const Terrain flat = terrain_from_seed(1001);  // low blocks: all wheels is best
  double best_possible = 0;
  for (int i = 0; i < kDesignCount; ++i) best_possible = std::max(best_possible, toy_j(design_from_index(i), flat));
  for (const bool crowding : {false, true}) {
    GaSearchConfig c;
    c.evolution.crowding = crowding;
    ToyEvaluator eval;
    Rng a(5), b(5);
    const GaSearchResult r1 = ga_search(flat, c, eval, a), r2 = ga_search(flat, c, eval, b);
    EXPECT_NEAR(*std::max_element(r1.final_population.fitness.begin(), r1.final_population.fitness.end()), best_possible, 1e-12);
    EXPECT_EQ(r1.final_population.fitness, r2.final_population.fitness);
    EXPECT_EQ(r1.final_population.designs.size(), 50u);
    EXPECT_LE(r1.distinct_evaluations, r1.evaluations);
    EXPECT_GT(r1.distinct_evaluations, 50);
  }
}

// Two equal peaks, all legs and all wheels: J = the larger of the two counts.
class TwoPeaks final : public sim::Evaluator {
 public:
  std::vector<sim::EvalResult> evaluate(std::span<const sim::EvalJob> jobs, const sim::ProgressFn&) override {
    std::vector<sim::EvalResult> out;
    for (const auto& j : jobs) {
      const auto c = module_counts(j.design);
      out.push_back({static_cast<double>(std::max(c[1], c[2])), sim::StopReason::kTimeUp, 1.0f});
    }
    return out;
  }
  int workers() const override { return 1; }
};

TEST(GaSearch, CrowdingKeepsBothPeaksWhereTheClassicalGaKeepsOne) {
  const Terrain t = terrain_from_seed(1003);
  auto peaks_held = [&](bool crowding, std::uint64_t seed) {
    GaSearchConfig c;
    c.evolution.crowding = crowding;
    TwoPeaks eval;
    Rng rng(seed);
    std::set<std::string> near;  // which peaks have a design within one port of them
    for (const Design& d : ga_search(t, c, eval, rng).final_population.designs) {
      const auto n = module_counts(d);
      if (n[1] >= 5) near.insert("legs");
      if (n[2] >= 5) near.insert("wheels");
    }
    return near.size();
  };
  int crowding_both = 0, ga_both = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    crowding_both += peaks_held(true, seed) == 2;
    ga_both += peaks_held(false, seed) == 2;
  }
  EXPECT_GT(crowding_both, ga_both);
  EXPECT_GE(crowding_both, 7);
}

TEST(PolicyGradient, MatchesFiniteDifferencesOfTheReinforceLoss) {
  Rng rng(7);
  const int n = 6;
  nn::Mat logits(nn::kLogits, n);
  for (Eigen::Index i = 0; i < logits.size(); ++i) logits.data()[i] = rng.normal();
  std::vector<Design> designs;
  std::vector<double> j;
  const std::vector<int> terrain_of{0, 0, 0, 1, 1, 1};
  for (int i = 0; i < n; ++i) {
    designs.push_back(design_from_index(static_cast<int>(rng.below(kDesignCount))));
    j.push_back(rng.uniform(0, 10));
  }
  const nn::Mat d = policy_gradient_dlogits(nn::port_softmax(logits), designs, j, terrain_of);
  // The advantages the function uses, for the loss L = -mean a_i log P(x_i).
  double mean = 0, var = 0;
  for (double x : j) mean += x / n;
  for (double x : j) var += (x - mean) * (x - mean) / n;
  std::vector<double> adv(n);
  for (int i = 0; i < n; ++i) {
    const int t = terrain_of[static_cast<std::size_t>(i)];
    adv[static_cast<std::size_t>(i)] = (j[static_cast<std::size_t>(i)] - (j[3 * t] + j[3 * t + 1] + j[3 * t + 2]) / 3) / (std::sqrt(var) + 1e-6);
  }
  auto loss = [&](const nn::Mat& l) {
    double s = 0;
    for (int i = 0; i < n; ++i) s -= adv[static_cast<std::size_t>(i)] * nn::log_prob(l, i, designs[static_cast<std::size_t>(i)]) / n;
    return s;
  };
  for (Eigen::Index k = 0; k < logits.size(); k += 5) {
    nn::Mat up = logits, down = logits;
    up.data()[k] += 1e-6;
    down.data()[k] -= 1e-6;
    EXPECT_NEAR(d.data()[k], (loss(up) - loss(down)) / 2e-6, 1e-6);
  }
  // Equal J on a terrain: no advantage, no gradient.
  const std::vector<double> flat(n, 4.0);
  EXPECT_LT(policy_gradient_dlogits(nn::port_softmax(logits), designs, flat, terrain_of).norm(), 1e-12);
}

TEST(QLearning, PartialOneHotEncodesOnlyTheFilledPorts) {
  const Design d = *parse_design("lwbnlw");
  const nn::Vec v = partial_one_hot(d, 2);
  EXPECT_EQ(v.sum(), 2.0);
  EXPECT_EQ(v(0 * 4 + 1), 1.0);  // port 0: leg
  EXPECT_EQ(v(1 * 4 + 2), 1.0);  // port 1: wheel
  EXPECT_EQ(partial_one_hot(d, 6).sum(), 6.0);
  EXPECT_EQ(partial_one_hot(d, 0).sum(), 0.0);
}

BaselineConfig tiny(long long budget) {
  BaselineConfig c;
  c.net.feature_dim = 8;
  c.net.conv_channels = 4;
  c.net.hidden = 16;
  c.terrains_per_iteration = 2;
  c.designs_per_terrain = 8;
  c.bgan_samples = 4;
  c.q_minibatch = 16;
  c.q_replay = 256;
  c.budget_evaluations = budget;
  c.adam.lr = 3e-3;
  return c;
}

class EachBaseline : public ::testing::TestWithParam<const char*> {};

TEST_P(EachBaseline, ProposesBetterDesignsAfterTraining) {
  auto m = make_baseline(GetParam(), tiny(1200));
  ASSERT_NE(m, nullptr);
  sim::CachedEvaluator eval(std::make_unique<ToyEvaluator>());
  std::vector<double> means;
  while (!m->finished()) means.push_back(m->step(eval).mean_j_m);
  ASSERT_GT(means.size(), 40u);
  auto avg = [&](std::size_t a, std::size_t b) {
    double s = 0;
    for (std::size_t i = a; i < b; ++i) s += means[i];
    return s / static_cast<double>(b - a);
  };
  // Random designs average 6 x 1/4 of each type's worth; training moves towards the best type.
  EXPECT_GT(avg(means.size() - 10, means.size()), avg(0, 10) + 0.3) << GetParam();
  EXPECT_GE(m->evaluations(), 1200);
}

TEST_P(EachBaseline, ResumedRunReachesTheSameState) {
  sim::CachedEvaluator eval_a(std::make_unique<ToyEvaluator>()), eval_b(std::make_unique<ToyEvaluator>());
  auto a = make_baseline(GetParam(), tiny(100000));
  for (int i = 0; i < 4; ++i) a->step(eval_a);
  auto b = make_baseline(GetParam(), tiny(100000));
  for (int i = 0; i < 2; ++i) b->step(eval_b);
  auto c = make_baseline(GetParam(), tiny(100000));
  c->load(b->save());
  EXPECT_EQ(c->state_digest(), b->state_digest());
  sim::CachedEvaluator eval_c(std::make_unique<ToyEvaluator>());
  for (int i = 0; i < 2; ++i) c->step(eval_c);
  EXPECT_EQ(c->state_digest(), a->state_digest()) << GetParam();
  EXPECT_EQ(c->iteration(), 4);
}

TEST_P(EachBaseline, RefusesDamagedOrForeignCheckpoints) {
  auto m = make_baseline(GetParam(), tiny(1000));
  std::string bytes = m->save();
  bytes[bytes.size() / 2] ^= 0x20;
  EXPECT_THROW(m->load(bytes), std::runtime_error);
  EXPECT_THROW(m->load(bytes.substr(0, 10)), std::runtime_error);
  auto other_budget = make_baseline(GetParam(), tiny(2000));
  EXPECT_THROW(other_budget->load(m->save()), std::runtime_error);
  // A setting other than seed and budget: refused, naming it, rather than resumed under it.
  BaselineConfig more_updates = tiny(1000);
  more_updates.q_updates += 1;
  try {
    make_baseline(GetParam(), more_updates)->load(m->save());
    ADD_FAILURE() << "a checkpoint of other settings was loaded";
  } catch (const std::runtime_error& e) {
    const std::string named = "q_updates " + std::to_string(tiny(1000).q_updates) + ", not " + std::to_string(more_updates.q_updates);
    EXPECT_NE(std::string(e.what()).find(named), std::string::npos) << e.what();
  }
  const char* other = std::string_view(GetParam()) == "molgan" ? "fit2form" : "molgan";
  EXPECT_THROW(make_baseline(other, tiny(1000))->load(m->save()), std::runtime_error);
}

// A format-1 checkpoint recorded no settings, so nothing says it was made under these: refused.
TEST(Baselines, RefusesACheckpointFromBeforeTheSettingsWereRecorded) {
  auto m = make_baseline("q-learning", tiny(1000));
  const std::string saved = m->save();
  const std::string payload(nn::unwrap_container(saved, "RGBL", 2, nullptr));
  try {
    m->load(nn::wrap_container("RGBL", 1, payload));
    ADD_FAILURE() << "a format-1 checkpoint was loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("format 1"), std::string::npos) << e.what();
  }
  m->load(saved);
}

INSTANTIATE_TEST_SUITE_P(Baselines, EachBaseline, ::testing::Values("fit2form", "molgan", "q-learning"));

TEST(QLearning, ProposalsAreDistinctAndWithinTheLimits) {
  auto m = make_baseline("q-learning", tiny(600));
  sim::CachedEvaluator eval(std::make_unique<ToyEvaluator>());
  while (!m->finished()) m->step(eval);
  const HeightMap t = rasterize(terrain_from_seed(1001));
  ModuleLimits limits;
  limits.set(Module::kWheel, 1);
  const auto d = m->propose(t, 10, 3, limits);
  ASSERT_EQ(d.size(), 10u);
  std::set<int> seen;
  for (const Design& x : d) {
    EXPECT_TRUE(satisfies(x, limits)) << to_string(x);
    seen.insert(design_index(x));
  }
  EXPECT_EQ(seen.size(), 10u);
  EXPECT_EQ(m->propose(t, 10, 3, limits), d);  // the seed decides
  EXPECT_EQ(make_baseline("fit2form", tiny(10))->generator() != nullptr, true);
  EXPECT_EQ(m->generator(), nullptr);
}

TEST(Baselines, UnknownNameIsRefused) { EXPECT_EQ(make_baseline("ga-50", tiny(10)), nullptr); }

}  // namespace
}  // namespace robogan::baselines
