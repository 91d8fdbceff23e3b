// The learned controller (issue 17): its network file, its inputs and outputs, its physics
// limits, and the training loop's determinism and resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "control/policy_es.hpp"
#include "robogan/model_format.hpp"
#include "robogan/random.hpp"
#include "sim/evaluator.hpp"
#include "sim/j_identity.hpp"
#include "sim/learned_controller.hpp"
#include "sim/robot_model.hpp"

namespace robogan::sim {
namespace {

// A policy with every parameter random, output layers included: strong, arbitrary corrections.
std::shared_ptr<ModularPolicy> random_policy(std::uint64_t seed, double scale, bool knees = false) {
  auto p = std::make_shared<ModularPolicy>(knees);
  Rng rng(seed);
  for (double& v : p->parameters()) v = scale * rng.normal();
  return p;
}

// A policy file whose payload was edited, with the header's size and CRC made to match it.
std::string with_matching_header(std::string bytes) {
  const std::string_view payload = std::string_view(bytes).substr(16);
  const std::uint32_t size = static_cast<std::uint32_t>(payload.size());
  const std::uint32_t crc = crc32(reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size());
  for (int k = 0; k < 4; ++k) {
    bytes[8 + k] = static_cast<char>((size >> (8 * k)) & 0xFF);
    bytes[12 + k] = static_cast<char>((crc >> (8 * k)) & 0xFF);
  }
  return bytes;
}

TEST(LearnedController, ZeroOutputLayersDriveExactlyAsTheTripod) {
  // A fresh network's output layers are 0: it adds nothing, and training starts at the tripod.
  auto policy = std::make_shared<ModularPolicy>(ModularPolicy::initial(7));
  const Terrain t = terrain_from_seed(1003);
  for (const char* d : {"llllll", "bbbbbb", "wwwbbw", "lnwbnl"}) {
    LearnedController learned(policy);
    TripodController tripod;
    const EvalResult a = simulate(*parse_design(d), t, SimConfig{}, learned);
    const EvalResult b = simulate(*parse_design(d), t, SimConfig{}, tripod);
    EXPECT_EQ(a, b) << d;
  }
}

TEST(LearnedController, PolicyFileRoundTripsAndRefusesDamage) {
  const auto p = random_policy(3, 0.3);
  const std::string bytes = serialize_policy(*p);
  std::string err;
  const auto back = parse_policy(bytes, &err);
  ASSERT_TRUE(back) << err;
  EXPECT_EQ(*back, *p);
  EXPECT_EQ(policy_hash(*back), policy_hash(*p));
  std::string damaged = bytes;
  damaged[100] ^= 1;
  EXPECT_FALSE(parse_policy(damaged, &err));
  EXPECT_NE(err.find("CRC"), std::string::npos) << err;
  EXPECT_FALSE(parse_policy(bytes.substr(0, bytes.size() - 8), &err));
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  // Padded with the header's size and CRC made to match: the payload's size is what is wrong.
  const std::string padded = with_matching_header(bytes + std::string(8, '\0'));
  EXPECT_FALSE(parse_policy(padded, &err));
  EXPECT_NE(err.find("payload of " + std::to_string(padded.size() - 16) + " bytes"), std::string::npos) << err;
  EXPECT_FALSE(parse_policy("RGAN" + bytes.substr(4), &err));
  EXPECT_NE(err.find("not a robogan policy"), std::string::npos) << err;
  std::string version = bytes;
  version[4] = 9;
  EXPECT_FALSE(parse_policy(version, &err));
  EXPECT_NE(err.find("version 9"), std::string::npos) << err;
}

TEST(LearnedController, APolicyThatDrivesTheKneesIsTheSamePolicyWithKneeInputsAndOutputsAtZero) {
  const auto rigid = random_policy(5, 0.3);
  const ModularPolicy knees = rigid->with_knees();
  EXPECT_FALSE(rigid->drives_knees());
  EXPECT_TRUE(knees.drives_knees());
  EXPECT_EQ(knees.parameters().size(), static_cast<std::size_t>(ModularPolicy::parameter_count(true)));
  EXPECT_GT(ModularPolicy::parameter_count(true), ModularPolicy::parameter_count(false));
  // Same inputs, and for the knee policy each leg's knee angle and rate after them: the same
  // J1, J2 and drive outputs, and a zero knee correction.
  const Design d = *parse_design("lwbnlb");
  Rng rng(9);
  std::array<double, PolicyShape::kChassisInputs> chassis{};
  for (double& v : chassis) v = rng.normal();
  std::array<ModularPolicy::NodeVector, kPortCount> in_rigid, in_knees, out_rigid, out_knees;
  for (std::size_t p = 0; p < kPortCount; ++p) {
    in_rigid[p].resize(PolicyShape::inputs(d.ports[p]));
    in_knees[p].resize(PolicyShape::inputs(d.ports[p], true));
    for (int k = 0; k < in_knees[p].size(); ++k) {
      const double v = rng.normal();
      if (k < in_rigid[p].size()) in_rigid[p][k] = v;
      in_knees[p][k] = v;
    }
  }
  rigid->forward(d, chassis, in_rigid, out_rigid);
  knees.forward(d, chassis, in_knees, out_knees);
  for (std::size_t p = 0; p < kPortCount; ++p) {
    const bool legged = d.ports[p] == Module::kLeg || d.ports[p] == Module::kLegWheel;
    ASSERT_EQ(out_knees[p].size(), out_rigid[p].size() + (legged ? 1 : 0)) << p;
    for (int k = 0; k < out_rigid[p].size(); ++k) EXPECT_EQ(out_knees[p][k], out_rigid[p][k]) << p;
    if (legged) {
      EXPECT_EQ(out_knees[p][out_rigid[p].size()], 0.0) << p;
    }
  }
  // Its knees are servos: the simulator builds them as joints, not rigid.
  EXPECT_TRUE(LearnedController(rigid).holds_knees_fixed());
  EXPECT_FALSE(LearnedController(std::make_shared<ModularPolicy>(knees)).holds_knees_fixed());
  EXPECT_FALSE(ModularPolicy::from_parameters(std::vector<double>(7)));
  EXPECT_EQ(*ModularPolicy::from_parameters(knees.parameters()), knees);
}

TEST(LearnedController, APolicyFileSaysWhetherThePolicyDrivesTheKnees) {
  const auto rigid = random_policy(6, 0.3);
  const ModularPolicy knees = rigid->with_knees();
  std::string err;
  const auto a = parse_policy(serialize_policy(*rigid), &err);
  ASSERT_TRUE(a) << err;
  EXPECT_FALSE(a->drives_knees());
  EXPECT_EQ(*a, *rigid);
  const auto b = parse_policy(serialize_policy(knees), &err);
  ASSERT_TRUE(b) << err;
  EXPECT_TRUE(b->drives_knees());
  EXPECT_EQ(*b, knees);
  EXPECT_NE(policy_hash(knees), policy_hash(*rigid));
  // A file of neither shape is refused by its shape.
  std::string other = serialize_policy(*rigid);
  other[16 + 4 * 4] = 3;  // leg inputs
  EXPECT_FALSE(parse_policy(with_matching_header(other), &err));
  EXPECT_NE(err.find("network shape differs from this build's (field 4 of the rigid shape)"), std::string::npos) << err;
  // A knee file with one field of its own wrong is named by the knee shape's field, not by the
  // first field where it differs from the rigid shape (its leg inputs).
  std::string knee_other = serialize_policy(knees);
  knee_other[16 + 4 * 8] = 9;  // wheel outputs
  EXPECT_FALSE(parse_policy(with_matching_header(knee_other), &err));
  EXPECT_NE(err.find("network shape differs from this build's (field 8 of the knee shape)"), std::string::npos) << err;
}

TEST(LearnedController, KneeCorrectionsStayInsideTheKneesRange) {
  PortCommand prior;
  prior.q_target_rad = {kLegJ1Neutral_rad, 0.0, kLegJ3Neutral_rad};
  for (double raw : {-1e6, -3.0, -0.5, 0.0, 0.5, 3.0, 1e6}) {
    ModularPolicy::NodeVector leg(3);
    leg << 0.0, 0.0, raw;
    const PortCommand c = corrected_command(prior, Module::kLeg, leg);
    EXPECT_GE(c.q_target_rad[2], kLegJ3.lo_rad);
    EXPECT_LE(c.q_target_rad[2], kLegJ3.hi_rad);
    EXPECT_NEAR(c.q_target_rad[2], kLegJ3Neutral_rad + kMaxKneeCorrection_rad * std::tanh(raw), 1e-3);
    EXPECT_EQ(c.q_target_rad[0], kLegJ1Neutral_rad);
  }
  ModularPolicy::NodeVector leg_wheel(4);
  leg_wheel << 0.0, 0.0, 0.0, 1e6;
  EXPECT_NEAR(corrected_command(prior, Module::kLegWheel, leg_wheel).q_target_rad[2], kLegJ3Neutral_rad + kMaxKneeCorrection_rad, 1e-12);
  // From a target at either end of the range, a correction beyond it stops at the end.
  for (const double edge : {kLegJ3.lo_rad + 0.1, kLegJ3.hi_rad - 0.1}) {
    prior.q_target_rad[2] = edge;
    ModularPolicy::NodeVector leg(3);
    leg << 0.0, 0.0, edge < kLegJ3Neutral_rad ? -3.0 : 3.0;
    EXPECT_EQ(corrected_command(prior, Module::kLeg, leg).q_target_rad[2], edge < kLegJ3Neutral_rad ? kLegJ3.lo_rad : kLegJ3.hi_rad);
  }
}

TEST(LearnedController, JIdentityNamesThePolicy) {
  SimConfig a, b;
  use_learned_policy(a, random_policy(1, 0.3));
  use_learned_policy(b, random_policy(2, 0.3));
  EXPECT_NE(j_identity(a), j_identity(b));
  EXPECT_NE(j_identity(a).find("learned 1 policy "), std::string::npos) << j_identity(a);
  EXPECT_EQ(j_identity(SimConfig{}).find("policy"), std::string::npos);
  // Servo knees have a physics version of their own: a knee policy's J names it, a rigid one's not.
  EXPECT_EQ(j_identity(a).find("servo knees"), std::string::npos) << j_identity(a);
  SimConfig k;
  use_learned_policy(k, random_policy(3, 0.3, true));
  EXPECT_NE(j_identity(k).find(", servo knees " + std::to_string(kServoKneeVersion) + ","), std::string::npos) << j_identity(k);
  use_learned_policy(b, random_policy(2, 0.3));
  // b's policy is registered now: a simulation under a's identity is refused.
  EXPECT_THROW(make_controller(a), std::runtime_error);
  EXPECT_NO_THROW(make_controller(b));
}

TEST(LearnedController, AJOfTwoOrMoreEpisodesIsMirrorSymmetricAndOneOfOneIsNot) {
  // What head-train reads from its data's identity before it adds mirrored terrains.
  for (int episodes : {1, 2, 4, 8}) {
    SimConfig c;
    set_episodes(c, episodes);
    ASSERT_EQ(episodes_of(c), episodes);
    EXPECT_EQ(mirror_symmetric(j_identity(c)), episodes >= 2) << j_identity(c);
    SimConfig k;
    use_learned_policy(k, random_policy(3, 0.3, true));
    set_episodes(k, episodes);
    EXPECT_EQ(mirror_symmetric(j_identity(k)), episodes >= 2) << j_identity(k);
  }
  EXPECT_FALSE(mirror_symmetric("garbage"));
}

TEST(LearnedController, CorrectionsStayInsideJointRangesAndSpeeds) {
  PortCommand prior;
  prior.q_target_rad = {kLegJ1.hi_rad - 0.1, kLegJ2.lo_rad + 0.1, kLegJ3Neutral_rad};
  prior.wheel_rate_rad_s = kWheelDrive.speed_rad_s;
  for (double raw : {-1e6, -3.0, 0.0, 3.0, 1e6}) {
    ModularPolicy::NodeVector out(3);
    out << raw, -raw, raw;
    const PortCommand c = corrected_command(prior, Module::kLegWheel, out);
    EXPECT_GE(c.q_target_rad[0], kLegJ1.lo_rad);
    EXPECT_LE(c.q_target_rad[0], kLegJ1.hi_rad);
    EXPECT_GE(c.q_target_rad[1], kLegJ2.lo_rad);
    EXPECT_LE(c.q_target_rad[1], kLegJ2.hi_rad);
    EXPECT_EQ(c.q_target_rad[2], kLegJ3Neutral_rad);
    EXPECT_LE(std::abs(c.wheel_rate_rad_s), kWheelDrive.speed_rad_s);
    EXPECT_LE(std::abs(c.q_target_rad[0] - prior.q_target_rad[0]), kMaxLegCorrection_rad + 1e-12);
  }
}

TEST(LearnedController, GroundHeightIsTheHighestBlockUnderAPoint) {
  Terrain t;
  t.blocks = {{2.0, 0.0, 0.4, 0.4, 0.1}, {2.1, 0.0, 0.2, 0.2, 0.15}, {5.0, 1.0, 0.6, 0.2, 0.05}};
  GroundHeight g;
  g.set(t);
  EXPECT_EQ(g.at(0.0, 0.0), 0.0);
  EXPECT_EQ(g.at(1.85, 0.0), 0.1);
  EXPECT_EQ(g.at(2.15, 0.05), 0.15);
  EXPECT_EQ(g.at(5.29, 1.09), 0.05);
  EXPECT_EQ(g.at(5.31, 1.0), 0.0);
}

// The ground with a wall 0.6-0.8 m ahead, 0.1 m high: the front ports' far probes land on it.
GroundHeight wall_ahead() {
  Terrain t;
  t.blocks = {{0.7, 0.0, 0.2, 2.0, 0.1}};
  GroundHeight g;
  g.set(t);
  return g;
}

TEST(LearnedController, InputsSeeTheStepAheadOfEachPort) {
  const GroundHeight g = wall_ahead();
  RobotState s;
  s.chassis_pos_m = {0.0, 0.0, 0.2};
  const Design d = *parse_design("lwbnlw");
  const PolicyInputs in = policy_inputs(d, s, TripodGait{}, 0.0, g);
  for (std::size_t p = 0; p < kPortCount; ++p) {
    ASSERT_EQ(in.limbs[p].size(), PolicyShape::inputs(d.ports[p])) << p;
    if (d.ports[p] == Module::kNone) continue;
    const auto& v = in.limbs[p];
    const double near = v[v.size() - 2], far = v[v.size() - 1];
    EXPECT_EQ(near, 0.0) << p;
    // The far probe of the front ports (x = 0.15 + 0.5) lands on the wall; the back ports' do not.
    EXPECT_EQ(far, p % 3 == 0 ? 0.1 / kInputHeightScale_m : 0.0) << p;
  }
  EXPECT_DOUBLE_EQ(in.chassis[8], 0.2 / kInputHeightScale_m);
}

TEST(LearnedController, AKneePolicysLimbsSeeTheirKneeLastAndTheGroundAheadBeforeIt) {
  const GroundHeight g = wall_ahead();
  RobotState s;
  s.chassis_pos_m = {0.0, 0.0, 0.2};
  for (std::size_t p = 0; p < kPortCount; ++p) {
    s.ports[p].q_rad[2] = kLegJ3Neutral_rad + 0.1 * static_cast<double>(p + 1);
    s.ports[p].qd_rad_s[2] = -0.5 * static_cast<double>(p + 1);
  }
  const Design d = *parse_design("lwbnlw");
  const PolicyInputs rigid = policy_inputs(d, s, TripodGait{}, 0.0, g, false);
  const PolicyInputs knees = policy_inputs(d, s, TripodGait{}, 0.0, g, true);
  EXPECT_EQ(knees.chassis, rigid.chassis);
  for (std::size_t p = 0; p < kPortCount; ++p) {
    const Module m = d.ports[p];
    const auto& v = knees.limbs[p];
    ASSERT_EQ(v.size(), PolicyShape::inputs(m, true)) << p;
    if (m != Module::kLeg && m != Module::kLegWheel) {
      EXPECT_TRUE(v == rigid.limbs[p]) << p;  // wheels and empty ports have no knee
      continue;
    }
    ASSERT_EQ(v.size(), rigid.limbs[p].size() + 2) << p;
    const Eigen::Index n = v.size();
    // The rigid inputs first, unchanged (the ground probes among them), then the knee.
    for (Eigen::Index k = 0; k < n - 2; ++k) EXPECT_EQ(v[k], rigid.limbs[p][k]) << p << " " << k;
    EXPECT_NEAR(v[n - 2], 0.1 * static_cast<double>(p + 1), 1e-12) << p;  // from the neutral angle
    EXPECT_DOUBLE_EQ(v[n - 1], -0.5 * static_cast<double>(p + 1) / kLegJ3.speed_rad_s) << p;
    EXPECT_EQ(v[n - 3], p % 3 == 0 ? 0.1 / kInputHeightScale_m : 0.0) << p;  // the far probe
  }
}

// Wraps a controller and checks every command and the state it answers.
class CheckingController final : public Controller {
 public:
  explicit CheckingController(Controller& inner) : inner_(inner) {}
  void set_terrain(const Terrain& t) override { inner_.set_terrain(t); }
  void reset(const Design& d) override {
    design_ = d;
    inner_.reset(d);
  }
  bool holds_knees_fixed() const override { return inner_.holds_knees_fixed(); }
  void command(const RobotState& s, std::array<PortCommand, kPortCount>& out) override {
    inner_.command(s, out);
    for (std::size_t p = 0; p < kPortCount; ++p) {
      const Module m = design_.ports[p];
      if (m == Module::kLeg || m == Module::kLegWheel) {
        const std::array<JointSpec, 3> spec{kLegJ1, kLegJ2, kLegJ3};
        for (std::size_t k = 0; k < 3; ++k) {
          bad_target += out[p].q_target_rad[k] < spec[k].lo_rad || out[p].q_target_rad[k] > spec[k].hi_rad;
          // ODE's stops are soft: a joint may overshoot its range by a little under load (the
          // weak knee, back-driven into its stop, by a little more).
          const double slack_rad = k == 2 ? 0.1 : 0.05;
          bad_angle += s.ports[p].q_rad[k] < spec[k].lo_rad - slack_rad || s.ports[p].q_rad[k] > spec[k].hi_rad + slack_rad;
          // The servo never commands more than the joint's speed; a foot striking a block can
          // still back-drive a joint for a step, so only the rate over 1.5x is counted. The knee's
          // X5-9 holds 10.4 N m, less than a leg's load can put on it, so it is counted apart.
          const bool fast = std::abs(s.ports[p].qd_rad_s[k]) > spec[k].speed_rad_s * 1.5;
          if (k == 2) {
            knee_fast += fast;
            ++knee_samples;
          } else {
            bad_speed += fast;
            ++joint_samples;
          }
        }
      }
      if (m == Module::kWheel || m == Module::kLegWheel) bad_target += std::abs(out[p].wheel_rate_rad_s) > kWheelDrive.speed_rad_s;
    }
    ++commands;
  }
  long commands = 0, joint_samples = 0, bad_target = 0, bad_angle = 0, bad_speed = 0, knee_samples = 0, knee_fast = 0;

 private:
  Controller& inner_;
  Design design_;
};

TEST(LearnedController, RandomPoliciesKeepEveryJointInsideItsLimits) {
  // Strong random policies on random designs and terrains: targets within range, joints within
  // range and speed (the servo's clamp; torque is the motor's force limit), no explosion.
  Rng rng(11);
  long commands = 0;
  for (int i = 0; i < 16; ++i) {
    // Every fourth drives the knees too (servo knees, their targets corrected).
    LearnedController learned(random_policy(100 + static_cast<std::uint64_t>(i), 1.0, i % 4 == 3));
    CheckingController check(learned);
    const Design d = design_from_index(static_cast<int>(rng.below(kDesignCount)));
    SimConfig cfg;
    cfg.duration_s = 8;
    const EvalResult r = simulate_episode(d, terrain_from_seed(rng.next_u64() | (1ull << 63)), cfg, check);
    EXPECT_NE(r.reason, StopReason::kExploded) << to_string(d);
    EXPECT_EQ(check.bad_target, 0) << to_string(d);
    EXPECT_EQ(check.bad_angle, 0) << to_string(d);
    EXPECT_LE(check.bad_speed, check.joint_samples / 200) << to_string(d);
    // Rigid knees never move; a policy's servo knees are back-driven at most now and then.
    if (i % 4 != 3) {
      EXPECT_EQ(check.knee_fast, 0) << to_string(d);
    }
    EXPECT_LE(check.knee_fast, check.knee_samples / 10) << to_string(d);
    commands += check.commands;
  }
  EXPECT_GT(commands, 1000);
}

TEST(LearnedController, JIsMirrorSymmetricAndTheSameInAnyWorkerCount) {
  for (bool knees : {false, true}) {  // rigid knees, and the servo knees of a policy that drives them
    SimConfig cfg;
    use_learned_policy(cfg, random_policy(5, 0.5, knees));
    const Terrain t = terrain_from_seed(1007), tm = mirror(t);
    std::vector<EvalJob> jobs;
    for (const char* d : {"lwbnlw", "bbllww", "llllll"}) {
      jobs.push_back({*parse_design(d), &t});
      jobs.push_back({mirror(*parse_design(d)), &tm});
    }
    SerialEvaluator serial(cfg);
    ProcessPoolEvaluator pool(cfg, 2);
    const auto a = serial.evaluate(jobs), b = pool.evaluate(jobs);
    EXPECT_EQ(a, b) << knees;
    for (std::size_t i = 0; i < a.size(); i += 2) EXPECT_EQ(a[i].distance_m, a[i + 1].distance_m) << knees;
  }
}

// A job's own policy drives it, in any evaluator, as that policy registered for the process would;
// jobs without one keep the evaluator's controller. The cache refuses them: no key names a policy.
TEST(LearnedController, AJobsOwnPolicyDrivesItInEveryEvaluator) {
  const auto p = random_policy(6, 0.5), q = random_policy(8, 0.5);
  const Terrain t = terrain_from_seed(1003);
  SimConfig cfg;
  cfg.duration_s = 4;
  SimConfig with_p = cfg;
  use_learned_policy(with_p, p);
  const Design d = *parse_design("bblwbb");
  const EvalResult by_p = simulate(d, t, with_p), tripod = simulate(d, t, cfg);
  std::vector<EvalJob> jobs{{d, &t, p.get()}, {d, &t, q.get()}, {d, &t}};
  SerialEvaluator serial(cfg);
  ProcessPoolEvaluator pool(cfg, 2);
  const auto a = serial.evaluate(jobs), b = pool.evaluate(jobs);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[0], by_p);
  EXPECT_NE(a[1].distance_m, a[0].distance_m);
  EXPECT_EQ(a[2], tripod);
  CachedEvaluator cached(std::make_unique<SerialEvaluator>(cfg));
  EXPECT_THROW(cached.evaluate(jobs), std::invalid_argument);
}

}  // namespace
}  // namespace robogan::sim

namespace robogan::control {
namespace {

EsConfig small_config() {
  EsConfig c;
  c.seed = 3;
  c.pairs = 3;
  c.episode_s = 2.0;
  c.validate_every = 2;
  c.validation_tasks = 2;
  return c;
}

// The evaluators of a run: in this process, or on `workers` forked processes.
struct Evaluators {
  std::unique_ptr<sim::Evaluator> training, validation;
  explicit Evaluators(const EsConfig& c, int workers) {
    if (workers == 1) {
      training = std::make_unique<sim::SerialEvaluator>(training_sim_config(c));
      validation = std::make_unique<sim::SerialEvaluator>(sim::SimConfig{});
    } else {
      training = std::make_unique<sim::ProcessPoolEvaluator>(training_sim_config(c), workers);
      validation = std::make_unique<sim::ProcessPoolEvaluator>(sim::SimConfig{}, workers);
    }
  }
  EsEvaluators operator()() { return {*training, *validation}; }
};

TEST(PolicyEs, IterationsDoNotDependOnTheWorkerCount) {
  EsState a = initial_state(small_config()), b = a;
  Evaluators one(small_config(), 1), two(small_config(), 2);
  for (int i = 0; i < 2; ++i) {
    es_iteration(a, one());
    es_iteration(b, two());
  }
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_NE(a.theta, initial_state(small_config()).theta);
  EXPECT_EQ(a.best_theta, b.best_theta);
}

TEST(PolicyEs, ARunThatAddsTheKneesStartsFromItsPolicyAndResumesAsOne) {
  const sim::ModularPolicy start = sim::ModularPolicy::initial(99);
  EsState s = initial_state(small_config(), &start, {}, true);
  EXPECT_EQ(s.theta, start.with_knees().parameters());
  EXPECT_EQ(s.config.init_policy_crc, sim::policy_crc(start));
  EXPECT_TRUE(policy_of(s.theta).drives_knees());
  EXPECT_TRUE(policy_of(initial_state(small_config(), nullptr, {}, true).theta).drives_knees());
  Evaluators two(small_config(), 2);
  es_iteration(s, two());
  EsState resumed;
  std::string err;
  ASSERT_TRUE(parse_state(serialize_state(s), &resumed, &err)) << err;
  EXPECT_EQ(resumed.theta, s.theta);
  EXPECT_EQ(resumed.adam_v, s.adam_v);
  es_iteration(resumed, two());
  es_iteration(s, two());
  EXPECT_EQ(resumed.theta, s.theta);
  EXPECT_NE(s.theta, start.with_knees().parameters());
}

TEST(PolicyEs, ResumingFromACheckpointContinuesExactly) {
  Evaluators two(small_config(), 2);
  EsState straight = initial_state(small_config());
  for (int i = 0; i < 4; ++i) es_iteration(straight, two());
  EsState first = initial_state(small_config());
  for (int i = 0; i < 2; ++i) es_iteration(first, two());
  EsState resumed;
  std::string err;
  ASSERT_TRUE(parse_state(serialize_state(first), &resumed, &err)) << err;
  for (int i = 0; i < 2; ++i) es_iteration(resumed, two());
  EXPECT_EQ(resumed.theta, straight.theta);
  EXPECT_EQ(resumed.adam_m, straight.adam_m);
  EXPECT_EQ(resumed.adam_v, straight.adam_v);
  EXPECT_EQ(resumed.best_theta, straight.best_theta);
  EXPECT_EQ(resumed.best_validation_m, straight.best_validation_m);
  EXPECT_EQ(resumed.episodes, straight.episodes);
  std::string bytes = serialize_state(first);
  bytes[bytes.size() / 2] ^= 4;
  EXPECT_FALSE(parse_state(bytes, &resumed, &err));
  EXPECT_NE(err.find("CRC"), std::string::npos) << err;

  // A checkpoint cut short, or with bytes after it, is refused and says which.
  const std::string whole = serialize_state(first);
  EsState refused;
  EXPECT_FALSE(parse_state(whole.substr(0, whole.size() - 2), &refused, &err));
  EXPECT_NE(err.find("truncated checkpoint"), std::string::npos) << err;
  EXPECT_FALSE(parse_state(whole + "xx", &refused, &err));
  EXPECT_NE(err.find("longer than its header says"), std::string::npos) << err;
}

TEST(PolicyEs, TasksCoverEveryModuleTypeAndEmptyPorts) {
  int count[kModuleTypeCount] = {};
  int rough = 0;
  const EsConfig c;
  for (int i = 0; i < 200; ++i) {
    const Task t = training_task(c, 1 + i / 24, i % 24);
    EXPECT_TRUE(t.terrain_seed >> 63) << i;
    rough += draw_terrain_params(t.terrain_seed).max_height_m >= TerrainDistribution::kMaxHeightCeiling_m / 2;
    for (Module m : t.design.ports) ++count[static_cast<int>(m)];
  }
  for (int m = 0; m < kModuleTypeCount; ++m) EXPECT_GT(count[m], 50) << m;
  // rough_fraction 0.5 on top of the distribution's own half: about 3/4.
  EXPECT_GT(rough, 130);
  EXPECT_LT(rough, 170);
}

TEST(PolicyEs, MixFractionDrawsTwoTypeMixesAndLeavesValidationAlone) {
  EsConfig c;
  c.mix_fraction = 0.5;
  const EsConfig plain;
  int mixes = 0;
  for (int i = 0; i < 400; ++i) {
    const Task t = training_task(c, 1 + i / 40, i % 40);
    int types[kModuleTypeCount] = {};
    for (Module m : t.design.ports) ++types[static_cast<int>(m)];
    // Exactly two limb types, at least two of each: what a uniform or one-type draw rarely gives.
    int present = 0, twice = 0;
    for (int m = 1; m < kModuleTypeCount; ++m) {
      present += types[m] > 0;
      twice += types[m] >= 2;
    }
    mixes += present == 2 && twice == 2;
    EXPECT_TRUE(t.terrain_seed >> 63) << i;
  }
  EXPECT_GT(mixes, 120);  // of the ~200 mixed draws, those with two of each type
  // Validation tasks do not depend on the mix, so runs with different mixes compare.
  for (int i = 0; i < 8; ++i) EXPECT_EQ(validation_task(c.seed, i).design, validation_task(plain.seed, i).design);
}

TEST(PolicyEs, StartsFromAGivenPolicyAndTheCheckpointRecordsItAndTheMix) {
  EsConfig c = small_config();
  c.mix_fraction = 0.25;
  sim::ModularPolicy start = sim::ModularPolicy::initial(99);
  start.parameters()[start.parameters().size() - 1] = 0.5;  // an output weight: not the tripod
  const EsState s = initial_state(c, &start);
  EXPECT_EQ(s.config.init_policy_crc, sim::policy_crc(start));
  c.init_policy_crc = sim::policy_crc(start);
  EXPECT_EQ(s.theta, start.parameters());
  EXPECT_NE(s.theta, initial_state(small_config()).theta);
  EsState back;
  std::string err;
  ASSERT_TRUE(parse_state(serialize_state(s), &back, &err)) << err;
  EXPECT_EQ(back.config, c);
  EXPECT_EQ(back.theta, s.theta);

  // Checkpoints of versions 1 and 2 (runs from before the mix and before the elites, e.g. the
  // shipped policy's stages) still resume: the same bytes without the newer fields read as mix 0
  // from the tripod, without elites.
  const EsState old_state = initial_state(small_config());
  const std::string v3 = serialize_state(old_state);
  constexpr std::size_t kHeader = 16, kFieldsBefore = 64, kMixFields = 12, kEliteFraction = 8, kEmptyEliteLists = 16;
  for (std::uint32_t version : {1u, 2u}) {
    std::string payload = v3.substr(kHeader, v3.size() - kHeader - kEmptyEliteLists);
    payload.erase(kFieldsBefore + (version == 2 ? kMixFields : 0), (version == 2 ? 0 : kMixFields) + kEliteFraction);
    std::string old(kHeader, '\0');
    auto* h = reinterpret_cast<std::uint8_t*>(old.data());
    std::memcpy(h, v3.data(), 4);
    write_le32(h + 4, version);
    write_le32(h + 8, static_cast<std::uint32_t>(payload.size()));
    write_le32(h + 12, crc32(reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size()));
    ASSERT_TRUE(parse_state(old + payload, &back, &err)) << version << ": " << err;
    EXPECT_EQ(back.config, small_config()) << version;
    EXPECT_EQ(back.theta, old_state.theta) << version;
    EXPECT_TRUE(back.elites.training.empty() && back.elites.validation.empty()) << version;
  }
}

// 16 terrains of 5 sampled designs each, J known: terrain k's design i travels k + i m, but for
// design 2, which travels the most.
struct Samples {
  std::vector<std::uint64_t> seeds;
  std::vector<std::vector<Design>> designs;
  std::vector<std::vector<double>> j_m;
  Samples() {
    for (int k = 0; k < 16; ++k) {
      seeds.push_back((1ull << 63) | static_cast<std::uint64_t>(1000 + k));
      designs.emplace_back();
      j_m.emplace_back();
      for (int i = 0; i < 5; ++i) {
        designs.back().push_back(design_from_index(100 * k + i));
        j_m.back().push_back(i == 2 ? 50.0 : k + i);
      }
    }
  }
};

TEST(PolicyEs, ElitesAreEachTerrainsBestDesignsWithOneTerrainInEightHeldOutForValidation) {
  const Samples d;
  const Elites e = elites_from_samples(d.seeds, d.designs, d.j_m, 3);
  ASSERT_EQ(e.training.size(), 14u * 3);
  ASSERT_EQ(e.validation.size(), 2u * 3);
  // Best first: design 2, then 4 and 3.
  EXPECT_EQ(e.training[0], (Task{design_from_index(2), d.seeds[0]}));
  EXPECT_EQ(e.training[1], (Task{design_from_index(4), d.seeds[0]}));
  EXPECT_EQ(e.training[2], (Task{design_from_index(3), d.seeds[0]}));
  for (const Task& t : e.validation) EXPECT_TRUE(t.terrain_seed == d.seeds[7] || t.terrain_seed == d.seeds[15]);
  for (const Task& t : e.training) EXPECT_TRUE(t.terrain_seed != d.seeds[7] && t.terrain_seed != d.seeds[15]);
}

// J under a policy that prefers designs of low index; records what it was asked to run (the
// terrain by its seed: the jobs' terrains live only as long as the call).
class LowIndexFirst final : public sim::Evaluator {
 public:
  struct Seen {
    Design design;
    std::uint64_t terrain_seed;
    const sim::ModularPolicy* policy;
  };
  std::vector<Seen> seen;
  std::vector<sim::EvalResult> evaluate(std::span<const sim::EvalJob> jobs, const sim::ProgressFn& progress) override {
    std::vector<sim::EvalResult> out;
    for (const sim::EvalJob& j : jobs) {
      seen.push_back({j.design, j.terrain->params.seed, j.policy});
      out.push_back({1000.0 - design_index(j.design), sim::StopReason::kTimeUp, 20.0f});
    }
    if (progress) progress(jobs.size(), jobs.size());
    return out;
  }
  int workers() const override { return 1; }
};

TEST(PolicyEs, RescoredElitesAreTheBestUnderThePolicyAmongEachTerrainsBestSamples) {
  const Samples d;
  const sim::ModularPolicy policy = sim::ModularPolicy::initial(3);
  LowIndexFirst full_j;
  std::uint64_t episodes = 0;
  const Elites e = rescored_elites(d.seeds, d.designs, d.j_m, 4, 3, policy, full_j, &episodes);
  // Each training terrain's 4 best samples (designs 2, 4, 3, 1), each run once under the policy,
  // on its own terrain; the two validation terrains not at all.
  ASSERT_EQ(full_j.seen.size(), 14u * 4);
  EXPECT_EQ(episodes, 2u * 14 * 4);
  for (const LowIndexFirst::Seen& j : full_j.seen) {
    EXPECT_EQ(j.policy, &policy);
    const int k = design_index(j.design) / 100;
    EXPECT_EQ(j.terrain_seed, d.seeds[static_cast<std::size_t>(k)]);
    EXPECT_NE(design_index(j.design) % 100, 0) << "design 0 is not among the 4 best samples";
    EXPECT_TRUE(k != 7 && k != 15) << "validation terrain " << k << " rescored";
  }
  ASSERT_EQ(e.training.size(), 14u * 3);
  ASSERT_EQ(e.validation.size(), 2u * 3);
  // Under the policy, low index first: 1, 2, 3; design 0, which it would rank first, was never a candidate.
  EXPECT_EQ(e.training[0], (Task{design_from_index(1), d.seeds[0]}));
  EXPECT_EQ(e.training[1], (Task{design_from_index(2), d.seeds[0]}));
  EXPECT_EQ(e.training[2], (Task{design_from_index(3), d.seeds[0]}));
  // Validation elites are the samples' own best, unbiased towards the policy that picked the others.
  EXPECT_EQ(e.validation, elites_from_samples(d.seeds, d.designs, d.j_m, 3).validation);
  // With as many candidates as elites the rescoring changes only their order, not who they are.
  LowIndexFirst again;
  const Elites same = rescored_elites(d.seeds, d.designs, d.j_m, 3, 3, policy, again);
  const Elites plain = elites_from_samples(d.seeds, d.designs, d.j_m, 3);
  for (std::size_t k = 0; k < same.training.size(); k += 3) {
    std::vector<int> a, b;
    for (std::size_t r = k; r < k + 3; ++r) {
      a.push_back(design_index(same.training[r].design));
      b.push_back(design_index(plain.training[r].design));
    }
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << k;
  }
}

TEST(PolicyEs, EliteFractionDrawsTrainingAndValidationTasksFromTheirElitesAndTheCheckpointKeepsThem) {
  const Samples d;
  const Elites e = elites_from_samples(d.seeds, d.designs, d.j_m, 3);
  EsConfig c = small_config();
  c.elite_fraction = 0.5;
  c.rough_fraction = 0.0;
  auto in = [](const std::vector<Task>& list, const Task& t) { return std::find(list.begin(), list.end(), t) != list.end(); };
  int from_elites = 0;
  for (int i = 0; i < 400; ++i) {
    const Task t = training_task(c, 1 + i / 40, i % 40, e.training);
    from_elites += in(e.training, t);
    EXPECT_FALSE(in(e.validation, t)) << i;
  }
  EXPECT_GT(from_elites, 160);
  EXPECT_LT(from_elites, 240);
  int validation_elites = 0;
  for (int i = 0; i < 200; ++i) validation_elites += in(e.validation, validation_task(c.seed, i, c.elite_fraction, e.validation));
  EXPECT_GT(validation_elites, 70);
  EXPECT_LT(validation_elites, 130);
  // Without a share the draws are the runs' of before, elites or none.
  const EsConfig plain = small_config();
  for (int i = 0; i < 20; ++i) EXPECT_EQ(training_task(plain, 1, i, e.training), training_task(plain, 1, i));

  const EsState s = initial_state(c, nullptr, e);
  EsState back;
  std::string err;
  ASSERT_TRUE(parse_state(serialize_state(s), &back, &err)) << err;
  EXPECT_EQ(back.config, c);
  EXPECT_EQ(back.elites.training, e.training);
  EXPECT_EQ(back.elites.validation, e.validation);
}

}  // namespace
}  // namespace robogan::control
