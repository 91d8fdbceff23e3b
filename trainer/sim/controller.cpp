#include "controller.hpp"

#include <algorithm>
#include <cmath>

#include "robot_model.hpp"

namespace robogan::sim {

PortCommand tripod_command(const TripodGait& gait, int port, Module module, double t_s) {
  PortCommand c;
  const double ramp = gait.ramp_s > 0 ? std::clamp(t_s / gait.ramp_s, 0.0, 1.0) : 1.0;
  if (module == Module::kLeg || module == Module::kLegWheel) {
    const bool tripod_a = port == 0 || port == 2 || port == 4;
    const double phase = 2 * kPi * t_s / gait.period_s + (tripod_a ? 0.0 : kPi);
    // "Forward" sweep of the foot: a left leg moves its foot forward by yawing clockwise
    // (seen from above), a right leg counter-clockwise.
    const double forward_sign = port_is_left(port) ? -1.0 : 1.0;
    // Corner legs splay towards the side: front legs swept back, back legs swept forward.
    const double base_forward = gait.base_offset_rad * port_row(port);
    const double sweep = gait.amplitude_rad * ramp * std::sin(phase);
    c.q_target_rad[0] = kLegJ1Neutral_rad + forward_sign * (base_forward + sweep);
    // Lift while the foot swings forward (d sweep / dt > 0); level while it pushes back, so the
    // stance tripod carries the chassis at a steady height.
    c.q_target_rad[1] = gait.amplitude_rad * ramp * std::max(0.0, std::cos(phase));
    c.q_target_rad[2] = kLegJ3Neutral_rad;
  }
  if (module == Module::kWheel || module == Module::kLegWheel) c.wheel_rate_rad_s = gait.wheel_rate_rad_s * ramp;
  return c;
}

void TripodController::command(const RobotState& state, std::array<PortCommand, kPortCount>& out) {
  for (int p = 0; p < kPortCount; ++p) {
    out[static_cast<std::size_t>(p)] = tripod_command(gait_, p, design_.ports[static_cast<std::size_t>(p)], state.t_s);
  }
}

std::optional<ControllerKind> parse_controller(std::string_view name) {
  if (name == "tripod") return ControllerKind::kTripod;
  return std::nullopt;
}

const char* controller_name(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kTripod: return "tripod";
  }
  return "?";
}

std::unique_ptr<Controller> make_controller(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kTripod: return std::make_unique<TripodController>();
  }
  return nullptr;
}

}  // namespace robogan::sim
