// The learned modular controller (issue 17): the modular network of modular_policy.hpp, run at
// 12.5 Hz, correcting the hand-crafted tripod's targets (controller.hpp). Two additions beyond
// the paper's [19], named as such in the README: the tripod as prior (the network's outputs are
// corrections on its joint targets and drive rates, so a zero network is the tripod and training
// starts from it), and inputs [19] does not have: each limb's tripod clock phase and the ground
// height ahead of its port. Knees stay rigid as under the tripod unless the policy drives them
// (ModularPolicy::drives_knees: then they are servos, and the network corrects their targets
// too, with their angle and rate as inputs, as [19] drives every joint). Every target goes through the
// simulator's servo, which limits speed and torque; position targets are clipped to the ranges.
#pragma once

#include <memory>
#include <vector>

#include "controller.hpp"
#include "modular_policy.hpp"

namespace robogan::sim {

inline constexpr double kPolicyPeriod_s = 0.08;          // 12.5 Hz, [19]'s 1/12 s rounded to physics steps
// The step times are sums of dt, not multiples of the period, in floating point: this much early
// still counts as the policy's turn.
inline constexpr double kPolicyClockSlack_s = 5e-7;
inline constexpr double kMaxLegCorrection_rad = 0.5;     // |correction| of J1 and J2 targets
inline constexpr double kMaxKneeCorrection_rad = 0.785;  // of J3's: its range about pi/2 (FACTS §1: 0.785-2.356)
inline constexpr double kGroundProbeNear_m = 0.25;       // probes ahead of each port, along the heading
inline constexpr double kGroundProbeFar_m = 0.5;
inline constexpr double kInputHeightScale_m = 0.2;       // heights and steps are fed in these units
inline constexpr double kInputRateScale_rad_s = 4.0;      // and the chassis' angular rates in these

// Ground height under (x, y): the highest block there, 0 off the blocks. Blocks sorted by x.
class GroundHeight {
 public:
  void set(const Terrain& terrain);
  double at(double x_m, double y_m) const;

 private:
  std::vector<Block> blocks_;
  double reach_m_ = 0;  // largest half side
};

// The network's inputs for one state (pure: tests call it without a simulator).
struct PolicyInputs {
  std::array<double, PolicyShape::kChassisInputs> chassis{};
  std::array<ModularPolicy::NodeVector, kPortCount> limbs;
};
PolicyInputs policy_inputs(const Design& design, const RobotState& state, const TripodGait& gait,
                           double forward_speed_m_s, const GroundHeight& ground, bool knees = false);

// The tripod's command corrected by the network's raw outputs, clipped to ranges and speeds
// (the knee's too when raw holds its correction, last).
PortCommand corrected_command(const PortCommand& prior, Module module, const ModularPolicy::NodeVector& raw);

class LearnedController final : public Controller {
 public:
  explicit LearnedController(std::shared_ptr<const ModularPolicy> policy, TripodGait gait = {});
  void set_terrain(const Terrain& terrain) override { ground_.set(terrain); }
  void reset(const Design& design) override;
  void command(const RobotState& state, std::array<PortCommand, kPortCount>& out) override;
  bool holds_knees_fixed() const override { return !policy_->drives_knees(); }

 private:
  std::shared_ptr<const ModularPolicy> policy_;
  TripodGait gait_;
  TripodController tripod_;
  GroundHeight ground_;
  Design design_;
  double next_policy_t_s_ = 0;
  std::array<ModularPolicy::NodeVector, kPortCount> raw_{};
};

}  // namespace robogan::sim
