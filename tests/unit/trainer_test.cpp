// The RoboGAN training pieces without the simulator: EA operators, configuration, checkpoints,
// and resume equivalence with a cheap stand-in for J.
#include <gtest/gtest.h>

#include <set>

#include "gan/design_ranking.hpp"
#include "gan/evolution.hpp"
#include "gan/train_config.hpp"
#include "gan/trainer.hpp"
#include "nn/serialize.hpp"
#include "sim/j_identity.hpp"
#include "toy_evaluator.hpp"

namespace robogan::gan {
namespace {

using robogan::testing::ToyEvaluator;

TrainConfig tiny_config() {
  TrainConfig c = *preset_config("quick");
  c.net.feature_dim = 8;
  c.net.conv_channels = 4;
  c.net.hidden = 16;
  c.terrains_per_iteration = 2;
  c.designs_per_terrain = 8;
  c.bgan_samples = 4;
  c.iterations = 6;
  return c;
}

TEST(Evolution, GaKeepsTheBetterHalfAndAddsChildren) {
  Population p;
  for (int i = 0; i < 8; ++i) {
    p.designs.push_back(design_from_index(i * 300));
    p.fitness.push_back(i);
  }
  Rng rng(1);
  EvolutionConfig c;
  const Offspring kids = propose_offspring(p, c, rng);
  ASSERT_EQ(kids.designs.size(), 4u);
  const std::vector<double> kid_fit{-1, -1, -1, -1};
  const Population next = select_survivors(p, kids, kid_fit, c);
  ASSERT_EQ(next.designs.size(), 8u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(next.fitness[static_cast<std::size_t>(k)], 7 - k);  // the top half, best first
}

TEST(Evolution, CrowdingChildReplacesItsCloserParentOnlyWhenFitter) {
  Population p;
  p.designs = {*parse_design("llllll"), *parse_design("wwwwww")};
  p.fitness = {1.0, 2.0};
  EvolutionConfig c;
  c.crowding = true;
  c.mutation_rate = 0.0;
  Rng rng(3);
  const Offspring kids = propose_offspring(p, c, rng);
  ASSERT_EQ(kids.designs.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const int rival = kids.rival[k];
    const int other = 1 - rival;
    EXPECT_LE(hamming(kids.designs[k], p.designs[static_cast<std::size_t>(rival)]) + hamming(kids.designs[1 - k], p.designs[static_cast<std::size_t>(other)]),
              hamming(kids.designs[k], p.designs[static_cast<std::size_t>(other)]) + hamming(kids.designs[1 - k], p.designs[static_cast<std::size_t>(rival)]));
  }
  const Population worse = select_survivors(p, kids, {0.5, 0.5}, c);
  EXPECT_EQ(worse.designs, p.designs);
  const Population better = select_survivors(p, kids, {5.0, 6.0}, c);
  EXPECT_EQ(better.fitness[static_cast<std::size_t>(kids.rival[0])], 5.0);
  EXPECT_EQ(better.fitness[static_cast<std::size_t>(kids.rival[1])], 6.0);
}

TEST(Evolution, MutationRateZeroAndOneBehave) {
  Rng rng(4);
  Design d = *parse_design("nnnnnn");
  mutate(d, 0.0, rng);
  EXPECT_EQ(to_string(d), "nnnnnn");
  std::set<std::string> seen;
  for (int i = 0; i < 50; ++i) {
    Design e = *parse_design("nnnnnn");
    mutate(e, 1.0, rng);
    seen.insert(to_string(e));
  }
  EXPECT_GT(seen.size(), 40u);
}

TEST(Evolution, TypeSwapChangesOneWholeModuleTypeAndKeepsThePortPattern) {
  Rng rng(5);
  std::set<std::string> seen;
  for (int i = 0; i < 200; ++i) {
    Design d = *parse_design("wnwwwn");
    swap_module_type(d, rng);
    const std::string s = to_string(d);
    seen.insert(s);
    // Either the four wheels or the two empty ports changed, all alike, to another type.
    const bool wheels_changed = s[0] != 'w';
    for (int p : {0, 2, 3, 4}) EXPECT_EQ(s[static_cast<std::size_t>(p)], wheels_changed ? s[0] : 'w') << s;
    for (int p : {1, 5}) EXPECT_EQ(s[static_cast<std::size_t>(p)], wheels_changed ? 'n' : s[1]) << s;
    EXPECT_NE(s, "wnwwwn");
  }
  // 3 types for the wheels and 3 for the empty ports: all six outcomes appear.
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_TRUE(seen.count("wwwwww"));
  EXPECT_TRUE(seen.count("bnbbbn"));
}

TEST(Evolution, TypeSwapRateAppliesToEveryChildOfBothEAsAndIsAConfigKey) {
  Population p;
  p.designs.assign(8, *parse_design("wnwwwn"));
  p.fitness = {0, 1, 2, 3, 4, 5, 6, 7};
  for (bool crowding : {false, true}) {
    EvolutionConfig c;
    c.crowding = crowding;
    c.mutation_rate = 0;  // children of identical parents are copies until swapped
    Rng rng(9);
    for (const Design& kid : propose_offspring(p, c, rng).designs) EXPECT_EQ(to_string(kid), "wnwwwn");
    c.type_swap_rate = 1.0;
    for (const Design& kid : propose_offspring(p, c, rng).designs) EXPECT_NE(to_string(kid), "wnwwwn");
  }
  TrainConfig t;
  apply_config_json(R"({"type_swap_rate": 0.25})", "x", t);
  EXPECT_EQ(t.evolution.type_swap_rate, 0.25);
  TrainConfig back;
  apply_config_json(config_to_json(t), "round trip", back);
  EXPECT_EQ(back.evolution.type_swap_rate, 0.25);
  EXPECT_THROW(apply_config_json(R"({"type_swap_rate": -0.1})", "x", t), std::runtime_error);
}

// What apply_config_json says of `text` read as my.json ("" when it takes it).
std::string config_error(const std::string& text) {
  TrainConfig t;
  try {
    apply_config_json(text, "my.json", t);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(TrainConfig, PresetsAndConfigErrorsNameTheSourceAndKey) {
  EXPECT_TRUE(preset_config("default"));
  EXPECT_TRUE(preset_config("quick"));
  EXPECT_FALSE(preset_config("fast"));
  TrainConfig c = *preset_config("default");
  apply_config_json(R"({"iterations": 7, "crowding": true})", "x.json", c);
  EXPECT_EQ(c.iterations, 7);
  EXPECT_TRUE(c.evolution.crowding);
  EXPECT_EQ(config_error(R"({"iteratons": 7})"), "my.json: unknown setting \"iteratons\"");
  EXPECT_EQ(config_error(R"({"episodes": 3})"), "my.json: \"episodes\" must be 1, 2, 4 or 8");
  EXPECT_EQ(config_error("{\"iterations\": "), "my.json: not valid JSON (byte 16)");
  EXPECT_EQ(config_error(R"({"iterations": 7, "iterations": 70})"), "my.json: key \"iterations\" appears twice in one object");
  EXPECT_EQ(config_error(R"({"g_lr": "fast"})"), "my.json: \"g_lr\" must be a number");
  EXPECT_EQ(config_error(R"({"designs_per_terrain": 8, "immigrants_per_terrain": 8})"),
            "my.json: \"immigrants_per_terrain\" must be below \"designs_per_terrain\" (8)");
  // Round trip through the JSON the run dir keeps.
  TrainConfig back;
  apply_config_json(config_to_json(c), "round trip", back);
  EXPECT_EQ(config_to_json(back), config_to_json(c));
}

// A run trained with a learned policy names it in its J (checkpoint, tables, model), and its
// config.json reads back to the same J; a tripod run's JSON is as it was before the key existed.
TEST(TrainConfig, TheControllerIsPartOfTheRunsJ) {
  TrainConfig tripod = *preset_config("default");
  EXPECT_EQ(config_to_json(tripod).find("controller"), std::string::npos);
  TrainConfig learned = tripod;
  learned.controller = sim::ControllerKind::kLearned;
  learned.policy_hash = "a92bca62";
  const std::string identity = sim::j_identity(learned.sim_config());
  EXPECT_NE(identity.find("learned 1 policy a92bca62"), std::string::npos) << identity;
  EXPECT_NE(identity, sim::j_identity(tripod.sim_config()));
  TrainConfig back;
  apply_config_json(config_to_json(learned), "round trip", back);
  EXPECT_EQ(back.controller, sim::ControllerKind::kLearned);
  EXPECT_EQ(sim::j_identity(back.sim_config()), identity);
  EXPECT_EQ(config_error(R"({"controller": "learned"})"),
            "my.json: \"policy_hash\" goes with \"controller\": \"learned\", and only with it");
  EXPECT_EQ(config_error(R"({"policy_hash": "a92bca62"})"),
            "my.json: \"policy_hash\" goes with \"controller\": \"learned\", and only with it");
  EXPECT_EQ(config_error(R"({"controller": "neural"})"), "my.json: \"controller\" must be \"tripod\" or \"learned\"");
  EXPECT_EQ(config_error(R"({"controller": "learned", "policy_hash": "A92BCA6"})"), "my.json: \"policy_hash\" must be 8 hex digits");
}

TEST(TrainConfig, TrainingTerrainsNeverCollideWithEvaluationSeeds) {
  for (int it = 0; it < 100; ++it)
    for (int k = 0; k < 4; ++k) EXPECT_GE(training_terrain_seed(1, it, k), 1ull << 63);
  EXPECT_NE(training_terrain_seed(1, 0, 0), training_terrain_seed(1, 0, 1));
  EXPECT_NE(training_terrain_seed(1, 0, 0), training_terrain_seed(2, 0, 0));
}

void expect_resume_equivalence(const TrainConfig& c) {
  sim::CachedEvaluator eval_a(std::make_unique<ToyEvaluator>());
  Trainer straight(c);
  std::atomic<bool> stop{false};
  straight.run(eval_a, stop, {});
  ASSERT_TRUE(straight.finished());

  sim::CachedEvaluator eval_b(std::make_unique<ToyEvaluator>());
  Trainer first(c);
  for (int i = 0; i < 3; ++i) first.step(eval_b);
  const std::string saved = first.save_checkpoint();
  auto resumed = Trainer::load_checkpoint(saved);
  EXPECT_EQ(resumed->iteration(), 3);
  EXPECT_EQ(resumed->state_digest(), first.state_digest());
  sim::CachedEvaluator eval_c(std::make_unique<ToyEvaluator>());  // a fresh cache, as after a restart
  resumed->run(eval_c, stop, {});
  EXPECT_EQ(resumed->state_digest(), straight.state_digest());
  // And the run actually changed the networks.
  EXPECT_NE(Trainer(c).state_digest(), straight.state_digest());
}

TEST(Trainer, ResumedRunEqualsUninterruptedRun) { expect_resume_equivalence(tiny_config()); }

TEST(Trainer, ResumeEquivalenceHoldsWithSeveralUpdatesAndImmigrants) {
  TrainConfig c = tiny_config();
  c.updates_per_iteration = 3;
  c.immigrants_per_terrain = 2;
  expect_resume_equivalence(c);
  // The extra updates and immigrants change the run.
  sim::CachedEvaluator eval_a(std::make_unique<ToyEvaluator>()), eval_b(std::make_unique<ToyEvaluator>());
  std::atomic<bool> stop{false};
  Trainer plain(tiny_config()), more(c);
  plain.run(eval_a, stop, {});
  more.run(eval_b, stop, {});
  EXPECT_NE(plain.state_digest(), more.state_digest());
}

TEST(Trainer, RewardTermRaisesTheGeneratedJAndResumesExactly) {
  TrainConfig c = tiny_config();
  c.reward_weight = 0.5;
  c.iterations = 40;
  expect_resume_equivalence(c);
  // The config round trip keeps it, and out-of-range values are refused.
  TrainConfig back;
  apply_config_json(config_to_json(c), "x", back);
  EXPECT_EQ(back.reward_weight, 0.5);
  EXPECT_THROW(apply_config_json(R"({"reward_weight": 1.5})", "x", back), std::runtime_error);
  // On the toy J the reward term lifts the generated designs above the plain run's.
  auto last_mean = [](TrainConfig config) {
    sim::CachedEvaluator eval(std::make_unique<ToyEvaluator>());
    Trainer t(config);
    double sum = 0;
    for (int i = 0; i < config.iterations; ++i) {
      const IterationMetrics m = t.step(eval);
      if (i >= config.iterations - 10) sum += m.generated_mean_j_m / 10;
    }
    return sum;
  };
  TrainConfig plain = c;
  plain.reward_weight = 0;
  EXPECT_GT(last_mean(c), last_mean(plain));
}

TEST(Trainer, DamagedCheckpointsAreRefused) {
  Trainer t(tiny_config());
  const std::string good = t.save_checkpoint();
  auto error_of = [](const std::string& bytes) {
    try {
      Trainer::load_checkpoint(bytes);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_EQ(error_of(good), "loaded");
  EXPECT_EQ(error_of(good.substr(0, good.size() / 2)).rfind("truncated", 0), 0u);
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_EQ(error_of(flipped), "corrupted (CRC mismatch)");
  EXPECT_EQ(error_of("garbage"), "truncated (7 bytes)");
  EXPECT_EQ(error_of(std::string(64, 'x')), "not a robogan file of this kind (bad magic)");
}

// A checkpoint trained against another J (another terrain version, robot, controller or
// ensemble) is refused with both identities named, never continued on this one.
TEST(Trainer, CheckpointOfAnotherJIsRefused) {
  Trainer t(tiny_config());
  const std::string here = sim::j_identity(tiny_config().sim_config());
  const std::string saved = t.save_checkpoint();
  std::string payload(nn::unwrap_container(saved, "RGCK", 2, nullptr));
  const std::size_t at = payload.find(here);
  ASSERT_NE(at, std::string::npos);
  std::string other = here;
  other[other.find("terrain 2") + 8] = '1';
  payload.replace(at, here.size(), other);
  try {
    Trainer::load_checkpoint(nn::wrap_container("RGCK", 2, payload));
    FAIL() << "loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(other), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(here), std::string::npos) << e.what();
  }
  // Format 1 predates the record: those were all terrain version 1.
  EXPECT_THROW(Trainer::load_checkpoint(nn::wrap_container("RGCK", 1, payload)), std::exception);
}

TEST(Trainer, StopFlagEndsTheRunBetweenIterations) {
  TrainConfig c = tiny_config();
  sim::CachedEvaluator eval(std::make_unique<ToyEvaluator>());
  Trainer t(c);
  std::atomic<bool> stop{false};
  int seen = 0;
  t.run(eval, stop, [&](const IterationMetrics& m) {
    seen = m.iteration;
    if (m.iteration == 2) stop = true;
  });
  EXPECT_EQ(seen, 2);
  EXPECT_EQ(t.iteration(), 2);
  EXPECT_FALSE(t.finished());
}

TEST(DesignRanking, MassSumsToOneAndTopDesignsAreDistinct) {
  Trainer t(tiny_config());
  const Terrain terrain = terrain_from_seed(1001);
  const DesignMass m = design_mass(t.generator(), terrain, 16, 5);
  double sum = 0;
  for (double x : m.mass) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  const auto top = top_designs(m, 10);
  std::set<int> distinct;
  for (const auto& d : top) distinct.insert(design_index(d));
  EXPECT_EQ(distinct.size(), 10u);
  for (std::size_t i = 1; i < top.size(); ++i)
    EXPECT_GE(m.mass[static_cast<std::size_t>(design_index(top[i - 1]))], m.mass[static_cast<std::size_t>(design_index(top[i]))]);
}

}  // namespace
}  // namespace robogan::gan
