#include "learned_controller.hpp"

#include <algorithm>
#include <cmath>

#include "robot_model.hpp"

namespace robogan::sim {

void GroundHeight::set(const Terrain& terrain) {
  blocks_ = terrain.blocks;
  std::sort(blocks_.begin(), blocks_.end(), [](const Block& a, const Block& b) { return a.x_m < b.x_m; });
  reach_m_ = 0;
  for (const Block& b : blocks_) reach_m_ = std::max({reach_m_, b.size_x_m / 2, b.size_y_m / 2});
}

double GroundHeight::at(double x_m, double y_m) const {
  auto it = std::lower_bound(blocks_.begin(), blocks_.end(), x_m - reach_m_,
                             [](const Block& b, double x) { return b.x_m < x; });
  double h = 0;
  for (; it != blocks_.end() && it->x_m <= x_m + reach_m_; ++it) {
    if (std::abs(x_m - it->x_m) <= it->size_x_m / 2 && std::abs(y_m - it->y_m) <= it->size_y_m / 2)
      h = std::max(h, it->height_m);
  }
  return h;
}

PolicyInputs policy_inputs(const Design& design, const RobotState& state, const TripodGait& gait,
                           double forward_speed_m_s, const GroundHeight& ground, bool knees) {
  PolicyInputs in;
  const double x = state.chassis_pos_m[0], y = state.chassis_pos_m[1], yaw = state.chassis_yaw_rad;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const auto& w = state.chassis_omega_body_rad_s;
  const double clearance_m = state.chassis_pos_m[2] - ground.at(x, y);
  in.chassis = {state.chassis_roll_rad, state.chassis_pitch_rad, w[0] / kInputRateScale_rad_s,
                w[1] / kInputRateScale_rad_s, w[2] / kInputRateScale_rad_s, yaw, y, forward_speed_m_s,
                clearance_m / kInputHeightScale_m};
  for (std::size_t p = 0; p < kPortCount; ++p) {
    const Module m = design.ports[p];
    auto& v = in.limbs[p];
    v.resize(PolicyShape::inputs(m, knees));
    if (m == Module::kNone) continue;
    int k = 0;
    const PortState& ps = state.ports[p];
    if (m == Module::kLeg || m == Module::kLegWheel) {
      v[k++] = ps.q_rad[0] - kLegJ1Neutral_rad;
      v[k++] = ps.q_rad[1];
      v[k++] = ps.qd_rad_s[0] / kLegJ1.speed_rad_s;
      v[k++] = ps.qd_rad_s[1] / kLegJ2.speed_rad_s;
    }
    if (m == Module::kWheel || m == Module::kLegWheel) v[k++] = ps.wheel_rate_rad_s / kWheelDrive.speed_rad_s;
    // The tripod's clock at this port.
    const double phase_rad = 2 * kPi * tripod_clock_cycles(gait, static_cast<int>(p), state.t_s);
    v[k++] = std::sin(phase_rad);
    v[k++] = std::cos(phase_rad);
    // The ground ahead of the port, relative to the ground at the port.
    const PortMount& pm = kPorts[p];
    const double px = x + c * pm.x_m - s * pm.y_m, py = y + s * pm.x_m + c * pm.y_m;
    const double here_m = ground.at(px, py);
    v[k++] = (ground.at(px + c * kGroundProbeNear_m, py + s * kGroundProbeNear_m) - here_m) / kInputHeightScale_m;
    v[k++] = (ground.at(px + c * kGroundProbeFar_m, py + s * kGroundProbeFar_m) - here_m) / kInputHeightScale_m;
    if (knees && (m == Module::kLeg || m == Module::kLegWheel)) {
      v[k++] = ps.q_rad[2] - kLegJ3Neutral_rad;
      v[k++] = ps.qd_rad_s[2] / kLegJ3.speed_rad_s;
    }
  }
  return in;
}

PortCommand corrected_command(const PortCommand& prior, Module module, const ModularPolicy::NodeVector& raw) {
  PortCommand c = prior;
  int k = 0;
  if (module == Module::kLeg || module == Module::kLegWheel) {
    c.q_target_rad[0] = std::clamp(prior.q_target_rad[0] + kMaxLegCorrection_rad * std::tanh(raw[k++]), kLegJ1.lo_rad,
                                   kLegJ1.hi_rad);
    c.q_target_rad[1] = std::clamp(prior.q_target_rad[1] + kMaxLegCorrection_rad * std::tanh(raw[k++]), kLegJ2.lo_rad,
                                   kLegJ2.hi_rad);
  }
  if (module == Module::kWheel || module == Module::kLegWheel) {
    const double vmax = kWheelDrive.speed_rad_s;
    c.wheel_rate_rad_s = std::clamp(prior.wheel_rate_rad_s + vmax * std::tanh(raw[k++]), -vmax, vmax);
  }
  // A policy that drives the knees gives their correction last.
  if ((module == Module::kLeg || module == Module::kLegWheel) && k < raw.size())
    c.q_target_rad[2] = std::clamp(prior.q_target_rad[2] + kMaxKneeCorrection_rad * std::tanh(raw[k++]), kLegJ3.lo_rad,
                                   kLegJ3.hi_rad);
  return c;
}

LearnedController::LearnedController(std::shared_ptr<const ModularPolicy> policy, TripodGait gait)
    : policy_(std::move(policy)), gait_(gait), tripod_(gait) {}

void LearnedController::reset(const Design& design) {
  design_ = design;
  tripod_.reset(design);
  next_policy_t_s_ = 0;
  for (std::size_t p = 0; p < kPortCount; ++p) raw_[p] = ModularPolicy::NodeVector::Zero(PolicyShape::outputs(design.ports[p], policy_->drives_knees()));
}

void LearnedController::command(const RobotState& state, std::array<PortCommand, kPortCount>& out) {
  tripod_.command(state, out);
  if (state.t_s + kPolicyClockSlack_s >= next_policy_t_s_) {
    const PolicyInputs in = policy_inputs(design_, state, gait_, tripod_.forward_speed_m_s(), ground_, policy_->drives_knees());
    policy_->forward(design_, in.chassis, in.limbs, raw_);
    next_policy_t_s_ += kPolicyPeriod_s;
  }
  for (std::size_t p = 0; p < kPortCount; ++p)
    if (design_.ports[p] != Module::kNone) out[p] = corrected_command(out[p], design_.ports[p], raw_[p]);
}

}  // namespace robogan::sim
