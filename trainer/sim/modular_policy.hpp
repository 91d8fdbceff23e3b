// The learned modular controller's network (issue 17, after the paper's [19]; FACTS §7): one set
// of weights per module type, a star graph through the chassis with one message head per port,
// two message rounds per control step, no memory across steps. One policy drives all 4096
// designs; an empty port is no node and sends the chassis a zero message.
//
// Sized for a 2-core machine (FACTS §7.4): state 16, message 8, tanh layers in place of [19]'s
// LSTM-and-MLP update (reset every step, the LSTM is a gated layer across the two rounds). About
// 4,110 parameters and 4 k multiply-adds per control step: far below the physics' cost.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "robogan/design.hpp"

namespace robogan::sim {

// Inputs and outputs per node (learned_controller.hpp fills and reads them; units there).
struct PolicyShape {
  static constexpr int kState = 16;
  static constexpr int kMessage = 8;
  static constexpr int kRounds = 2;
  static constexpr int kChassisInputs = 9;
  // Limb inputs: its joints, then 4 shared by every limb type: the clock (2) and the ground ahead (2).
  static constexpr int kLimbCommonInputs = 4;
  static constexpr int kLegInputs = 4 + kLimbCommonInputs;       // J1, J2 angle and rate
  static constexpr int kWheelInputs = 1 + kLimbCommonInputs;     // drive rate
  static constexpr int kLegWheelInputs = 5 + kLimbCommonInputs;  // both
  static constexpr int kLegOutputs = 2;       // J1, J2 corrections
  static constexpr int kWheelOutputs = 1;     // drive-rate correction
  static constexpr int kLegWheelOutputs = 3;  // both
  // A policy that drives the knees too (ModularPolicy::drives_knees) has, for legs and
  // leg-wheels, the knee's angle and rate as its last two inputs and its correction as the last output.
  static constexpr int kKneeInputs = 2;
  static constexpr int kKneeOutputs = 1;
  static constexpr int kMaxNodeValues = 16;  // ModularPolicy::NodeVector's fixed capacity
  static int inputs(Module m, bool knees = false);
  static int outputs(Module m, bool knees = false);
};

static_assert(PolicyShape::kLegInputs + PolicyShape::kKneeInputs <= PolicyShape::kMaxNodeValues &&
              PolicyShape::kLegWheelInputs + PolicyShape::kKneeInputs <= PolicyShape::kMaxNodeValues &&
              PolicyShape::kWheelInputs <= PolicyShape::kMaxNodeValues);

// The three limb types in weight order.
inline constexpr std::array<Module, 3> kLimbTypes{Module::kLeg, Module::kWheel, Module::kLegWheel};
int limb_type_index(Module m);  // 0, 1, 2; -1 for kNone

class ModularPolicy {
 public:
  // Zero parameters (so the output layers start at 0: the policy adds nothing to its prior).
  // knees: the policy drives the knees (J3) too, so the simulator builds them as servos, not rigid.
  explicit ModularPolicy(bool knees = false);
  // Hidden layers drawn N(0, 1/fan_in) from seed; output layers 0.
  static ModularPolicy initial(std::uint64_t seed, bool knees = false);
  // A policy of either shape from its parameters (their count says which); nullopt if neither.
  static std::optional<ModularPolicy> from_parameters(std::vector<double> theta);
  // This policy with knee inputs and outputs added at zero weight: its J1, J2 and drive commands
  // are as before, its knees are held at the prior's pi/2, by servos that yield under load.
  ModularPolicy with_knees() const;

  static int parameter_count(bool knees = false);
  // Which shape the parameters have (their count differs).
  bool drives_knees() const { return theta_.size() == static_cast<std::size_t>(parameter_count(true)); }
  const std::vector<double>& parameters() const { return theta_; }
  std::vector<double>& parameters() { return theta_; }

  // One control step. inputs[p] holds PolicyShape::inputs(design[p]) values (ignored for empty
  // ports); outputs[p] receives PolicyShape::outputs(design[p]) raw values (unbounded: the
  // controller squashes them).
  using NodeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, PolicyShape::kMaxNodeValues, 1>;  // no heap
  void forward(const Design& design, const std::array<double, PolicyShape::kChassisInputs>& chassis_inputs,
               const std::array<NodeVector, kPortCount>& inputs, std::array<NodeVector, kPortCount>& outputs) const;

  friend bool operator==(const ModularPolicy& a, const ModularPolicy& b) { return a.theta_ == b.theta_; }

 private:
  std::vector<double> theta_;
};

// The policy file (.rgc): "RGC1", format version, payload bytes, CRC32 of the payload (all
// little-endian u32), then the payload: the shape numbers and the parameters as f64. The shape
// numbers say whether the policy drives the knees (a build from before knees refuses such a file
// by its shape).
inline constexpr int kPolicyFormatVersion = 1;
std::string serialize_policy(const ModularPolicy& policy);
// nullopt with *error naming what is wrong (not a policy file, version, CRC, shape).
std::optional<ModularPolicy> parse_policy(std::string_view bytes, std::string* error);
std::optional<ModularPolicy> load_policy_file(const std::string& path, std::string* error);
bool save_policy_file(const std::string& path, const ModularPolicy& policy, std::string* error);
// The payload's CRC32, and as 8 hex digits: what the J identity names a policy by.
std::uint32_t policy_crc(const ModularPolicy& policy);
std::string policy_hash(const ModularPolicy& policy);

}  // namespace robogan::sim
