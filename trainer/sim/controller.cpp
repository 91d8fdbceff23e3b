#include "controller.hpp"

#include <algorithm>
#include <cmath>

#include "learned_controller.hpp"
#include "robot_model.hpp"

#include <stdexcept>

namespace robogan::sim {

double steering_turn(const TripodGait& gait, double yaw_rad, double y_m) {
  const double error_rad = yaw_rad + gait.lateral_gain_rad_m * y_m;
  return std::clamp(-gait.heading_gain_1_rad * error_rad, -gait.max_turn, gait.max_turn);
}

double stall_amount(const TripodGait& gait, double forward_speed_m_s) {
  return std::clamp(1.0 - forward_speed_m_s / gait.stall_speed_m_s, 0.0, 1.0);
}

PortCommand tripod_command(const TripodGait& gait, int port, Module module, double t_s, double turn, double stall) {
  PortCommand c;
  const double ramp = gait.ramp_s > 0 ? std::clamp(t_s / gait.ramp_s, 0.0, 1.0) : 1.0;
  // Turning left slows the left side, turning right the right side.
  const double side = 1.0 - std::max(0.0, port_is_left(port) ? turn : -turn);
  if (module == Module::kLeg || module == Module::kLegWheel) {
    double u = tripod_clock_cycles(gait, port, t_s);
    u -= std::floor(u);
    // sweep runs -1 -> +1 (back to front) during the swing and back during the stance; lift is
    // 0 in stance and reaches 1 a third of the way into the swing (J2's speed smooths it).
    double sweep = 0, lift = 0;
    if (u < gait.swing_fraction) {
      const double s = u / gait.swing_fraction;
      sweep = -std::cos(kPi * s);
      lift = std::min(1.0, 2.0 * std::sin(kPi * s));
    } else {
      sweep = std::cos(kPi * (u - gait.swing_fraction) / (1.0 - gait.swing_fraction));
    }
    // "Forward" sweep of the foot: a left leg moves its foot forward by yawing clockwise
    // (seen from above), a right leg counter-clockwise.
    const double forward_sign = port_is_left(port) ? -1.0 : 1.0;
    // Corner legs splay towards the side: front legs swept back, back legs swept forward.
    // A leg-wheel's axle lies along its leg, so it rolls forward only with the leg pointing
    // sideways: corner legs at J1's limit, pi/3 from their port's direction. As rolling stalls
    // it turns into a leg: splayed, sweeping and lifting like one (with the legs sideways the
    // wheelbase is 0.3 m, and stalled drives pitch the chassis over backwards).
    const bool rolls = module == Module::kLegWheel;
    const double base_rad =
        rolls ? kLegJ1Splay_rad + (gait.base_offset_rad - kLegJ1Splay_rad) * stall : gait.base_offset_rad;
    const double base_forward = base_rad * port_row(port);
    const double sweep_rad = rolls ? gait.sweep_rad * stall : gait.sweep_rad;
    const double j1 = kLegJ1Neutral_rad + forward_sign * (base_forward + sweep_rad * side * ramp * sweep);
    c.q_target_rad[0] = std::clamp(j1, kLegJ1.lo_rad, kLegJ1.hi_rad);
    const double lift_rad = rolls ? gait.stance_rad + (gait.lift_rad - gait.stance_rad) * stall : gait.lift_rad;
    c.q_target_rad[1] = ramp * (gait.stance_rad + (lift_rad - gait.stance_rad) * lift);
    c.q_target_rad[2] = kLegJ3Neutral_rad;
  }
  if (module == Module::kWheel) c.wheel_rate_rad_s = gait.wheel_rate_rad_s * side * ramp;
  // A walking leg-wheel holds its wheel, which then stands like a foot.
  if (module == Module::kLegWheel) c.wheel_rate_rad_s = gait.wheel_rate_rad_s * side * ramp * (1.0 - stall);
  return c;
}

void TripodController::command(const RobotState& state, std::array<PortCommand, kPortCount>& out) {
  const double turn = steering_turn(gait_, state.chassis_yaw_rad, state.chassis_pos_m[1]);
  const double dt_s = state.t_s - last_t_s_;
  if (dt_s > 0) {
    const double a = std::min(1.0, dt_s / gait_.speed_filter_s);
    speed_m_s_ += a * ((state.chassis_pos_m[0] - last_x_m_) / dt_s - speed_m_s_);
  }
  last_x_m_ = state.chassis_pos_m[0];
  last_t_s_ = state.t_s;
  const double stall = stall_amount(gait_, speed_m_s_);
  for (int p = 0; p < kPortCount; ++p) {
    out[static_cast<std::size_t>(p)] =
        tripod_command(gait_, p, design_.ports[static_cast<std::size_t>(p)], state.t_s, turn, stall);
  }
}

std::optional<ControllerKind> parse_controller(std::string_view name) {
  if (name == "tripod") return ControllerKind::kTripod;
  if (name == "learned") return ControllerKind::kLearned;
  return std::nullopt;
}

const char* controller_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kTripod: return "tripod";
    case ControllerKind::kLearned: return "learned";
  }
  return "?";
}

int controller_version(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kTripod: return 2;
    case ControllerKind::kLearned: return 1;
  }
  return 0;
}

namespace {
struct Registered {
  std::shared_ptr<const ModularPolicy> policy;
  std::string hash;  // policy_hash(*policy), computed once: every J's controller checks it
};
Registered& registered() {
  static Registered r;
  return r;
}
}  // namespace

void set_learned_policy(std::shared_ptr<const ModularPolicy> policy) {
  registered().hash = policy ? policy_hash(*policy) : "";
  registered().policy = std::move(policy);
}
std::shared_ptr<const ModularPolicy> learned_policy() { return registered().policy; }
const std::string& learned_policy_hash() { return registered().hash; }

std::unique_ptr<Controller> make_controller(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kTripod: return std::make_unique<TripodController>();
    case ControllerKind::kLearned:
      if (!registered().policy) throw std::runtime_error("the learned controller has no policy loaded (--controller learned=FILE)");
      return std::make_unique<LearnedController>(registered().policy);
  }
  return nullptr;
}

}  // namespace robogan::sim
