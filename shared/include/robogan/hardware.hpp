// The HEBI actuators each module type is built from (the authors' URDF, PHYSICS.md): what the
// assembly sheet of `robogan design --sheet` lists and what the URDF of `robogan-train urdf`
// names per joint. The joints' physics (ranges, torques, speeds, losses) are in
// trainer/sim/robot_model.hpp, whose JointSpecs carry the same actuator and are checked against
// this table there. Header-only, C++17: the field runtime includes it.
#pragma once

#include <array>
#include <cstdint>

#include "robogan/design.hpp"

namespace robogan {

enum class HebiActuator : std::uint8_t { kX5_9 = 0, kX8_3 = 1, kX8_9 = 2, kX8_16 = 3 };
inline constexpr int kHebiActuatorCount = 4;

inline constexpr const char* hebi_name(HebiActuator a) {
  switch (a) {
    case HebiActuator::kX5_9: return "X5-9";
    case HebiActuator::kX8_3: return "X8-3";
    case HebiActuator::kX8_9: return "X8-9";
    case HebiActuator::kX8_16: return "X8-16";
  }
  return "?";
}

// One actuated joint of a module: its role and the actuator that drives it.
struct ModuleJoint {
  const char* role;  // "J1 hip yaw", "J2 hip pitch", "J3 knee", "steer", "drive"
  HebiActuator actuator;
};

struct ModuleHardware {
  int joint_count = 0;
  std::array<ModuleJoint, 4> joints{};
};

// Leg: J1 yaws (X8-9), J2 pitches (X8-16), J3 is the knee (X5-9). Leg-wheel: the same leg with an
// X8-3 drive at the end of its lower link. Wheel: an X5-9 steer and an X8-3 drive.
inline constexpr ModuleHardware module_hardware(Module m) {
  switch (m) {
    case Module::kLeg:
      return {3, {{{"J1 hip yaw", HebiActuator::kX8_9}, {"J2 hip pitch", HebiActuator::kX8_16}, {"J3 knee", HebiActuator::kX5_9}, {}}}};
    case Module::kLegWheel:
      return {4,
              {{{"J1 hip yaw", HebiActuator::kX8_9},
                {"J2 hip pitch", HebiActuator::kX8_16},
                {"J3 knee", HebiActuator::kX5_9},
                {"drive", HebiActuator::kX8_3}}}};
    case Module::kWheel: return {2, {{{"steer", HebiActuator::kX5_9}, {"drive", HebiActuator::kX8_3}, {}, {}}}};
    case Module::kNone: break;
  }
  return {};
}

// Actuators of a whole design by type (indexed by HebiActuator).
inline std::array<int, kHebiActuatorCount> actuator_counts(const Design& d) {
  std::array<int, kHebiActuatorCount> n{};
  for (Module m : d.ports) {
    const ModuleHardware h = module_hardware(m);
    for (int j = 0; j < h.joint_count; ++j) ++n[static_cast<std::size_t>(h.joints[static_cast<std::size_t>(j)].actuator)];
  }
  return n;
}

// Where a port sits on the chassis (design.hpp's numbering).
inline constexpr const char* port_position_name(int port) {
  constexpr const char* kNames[kPortCount] = {"front-left", "middle-left", "back-left", "front-right", "middle-right", "back-right"};
  return port >= 0 && port < kPortCount ? kNames[port] : "?";
}

}  // namespace robogan
