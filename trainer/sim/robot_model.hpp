// The robot's physical description in one place: the HEBI-module robot of the paper's authors'
// simulator, each number's source in PHYSICS.md. Their numbers are kept exactly; shapes are
// simplified (boxes, capsules, spheres, cylinders). Values the source does not give are marked
// "assumed".
#pragma once

#include <array>
#include <cmath>

#include "robogan/design.hpp"
#include "robogan/hardware.hpp"

namespace robogan::sim {

// Bumped whenever a number or shape below changes what a design scores (j_identity.hpp).
// Version 2: the URDF's masses, hip height, leg-wheel lower link and axle, wheel mount, losses.
inline constexpr int kRobotModelVersion = 2;
// The servo knees of a policy that drives them, versioned apart so that rigid-knee J stay.
// Version 2: their stops' fudge factor (simulation.cpp).
inline constexpr int kServoKneeVersion = 2;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kGravity_m_s2 = 9.81;

// Chassis: a box standing in for the hexagonal plate; ports sit on its rim.
inline constexpr double kChassisMass_kg = 3.4;
inline constexpr double kChassisSizeX_m = 0.33;   // assumed: spans the corner ports at x = +-0.1524
inline constexpr double kChassisSizeY_m = 0.36;   // assumed: spans the middle ports at y = +-0.176
inline constexpr double kChassisSizeZ_m = 0.06;   // assumed
inline constexpr double kPortZ_m = 0.0095;        // port height above the chassis centre

// Port mounts (the authors' code) in design port order (design.hpp: 0-2 left front to back, 3-5 right).
struct PortMount {
  double x_m, y_m;
  double outward_rad;  // direction from chassis centre to the port, about +z from +x
};
inline constexpr std::array<PortMount, kPortCount> kPorts{{
    {0.1524, 0.0880, kPi / 6},        // 0 front-left
    {0.0, 0.1760, kPi / 2},           // 1 middle-left
    {-0.1524, 0.0880, 5 * kPi / 6},   // 2 back-left
    {0.1524, -0.0880, -kPi / 6},      // 3 front-right
    {0.0, -0.1760, -kPi / 2},         // 4 middle-right
    {-0.1524, -0.0880, -5 * kPi / 6}, // 5 back-right
}};
inline constexpr bool port_is_left(int port) { return port < 3; }
// -1 front, 0 middle, +1 back
inline constexpr int port_row(int port) { return port % 3 - 1; }

// A joint as the authors' URDF gives it: range in the module's own convention, torque and speed
// limits, and the HEBI actuator that drives it (robogan/hardware.hpp, checked below).
struct JointSpec {
  double lo_rad, hi_rad;
  double torque_Nm;
  double speed_rad_s;
  HebiActuator actuator;
};
// Leg joints. J1 yaws the leg about the vertical (pi/2 = straight out of the port), J2 pitches it
// (0 = upper link level, + lifts the foot), J3 is the knee (pi/2 = lower link vertical,
// + opens the knee outward).
inline constexpr JointSpec kLegJ1{kPi / 6, 5 * kPi / 6, 20.0, 3.14, HebiActuator::kX8_9};
inline constexpr JointSpec kLegJ2{-kPi / 4, kPi / 4, 38.0, 1.571, HebiActuator::kX8_16};
inline constexpr JointSpec kLegJ3{0.785, 2.356, 13.0, 1.466, HebiActuator::kX5_9};
inline constexpr double kLegJ1Neutral_rad = kPi / 2;
// The farthest J1 turns a leg from its port's direction, either way (J1's limit about neutral).
inline constexpr double kLegJ1Splay_rad = kPi / 3;
static_assert((kLegJ1Neutral_rad - kLegJ1.lo_rad - kLegJ1Splay_rad) * (kLegJ1Neutral_rad - kLegJ1.lo_rad - kLegJ1Splay_rad) < 1e-24 &&
              (kLegJ1.hi_rad - kLegJ1Neutral_rad - kLegJ1Splay_rad) * (kLegJ1.hi_rad - kLegJ1Neutral_rad - kLegJ1Splay_rad) < 1e-24);
inline constexpr double kLegJ3Neutral_rad = kPi / 2;
// Geometry and masses read from the authors' URDF (urdf/llllll.urdf, bbbbbb.urdf, wwwwww.urdf of
// JiahengHu/simulator_full_legwheel): J1's output and the shoulder bracket put the J2 axis 0.10 m
// above the port; the leg's upper link and lower link are 0.275 m, the leg-wheel's lower link
// 0.175 m (then the wheel's axle). Masses per module: leg 2.329 kg, leg-wheel 3.237 kg, wheel
// 1.533 kg, so llllll weighs 17.37 kg, bbbbbb 22.82 kg, wwwwww 12.60 kg with the 3.4-kg chassis.
inline constexpr double kHipAbovePort_m = 0.10;
inline constexpr double kLegLink_m = 0.275;           // upper link, and a leg's lower link
inline constexpr double kLegWheelLowerLink_m = 0.175; // knee to wheel axle
inline constexpr double kLegLinkRadius_m = 0.02;      // assumed (collision-free capsules)
inline constexpr double kHipActuatorMass_kg = 0.48;   // X8-9 (J1), on the chassis at the port
inline constexpr double kUpperLinkMass_kg = 0.215 + 0.50 + 0.382;  // bracket, X8-16 (J2), tube
inline constexpr double kLowerLinkMass_kg = 0.36 + 0.382 + 0.01;   // X5-9 (J3), tube, foot
inline constexpr double kLegWheelLowerLinkMass_kg = 0.36 + 0.342 + 0.46;  // X5-9, tube, X8-3 drive
inline constexpr double kFootRadius_m = 0.02;
inline constexpr double kFootFriction = 1.2;
// A leg's or a leg-wheel's lower link (the simulator's bodies and the URDF share these).
constexpr double lower_link_m(bool with_wheel) { return with_wheel ? kLegWheelLowerLink_m : kLegLink_m; }
constexpr double lower_link_mass_kg(bool with_wheel) { return with_wheel ? kLegWheelLowerLinkMass_kg : kLowerLinkMass_kg; }

// Wheel module. The hand-crafted controller holds the steer joint (X5-9, +-pi/3, 13 Nm) at the
// angle that points the wheel forward (-pi/3, 0, pi/3 by port position, as the authors' code), so the
// steer is modelled as rigid there: every wheel's axle lies along the chassis y axis.
inline constexpr JointSpec kWheelDrive{-1e9, 1e9, 7.0, 8.796, HebiActuator::kX8_3};  // continuous
// The steer the controller holds (rigid in the simulator: its mass is the chassis'; the URDF
// makes it a fixed joint). Speed as the X5-9 knee.
inline constexpr JointSpec kWheelSteer{-kPi / 3, kPi / 3, 13.0, 1.466, HebiActuator::kX5_9};
inline constexpr double kWheelRadius_m = 0.105;
inline constexpr double kWheelWidth_m = 0.0254;
inline constexpr double kWheelMass_kg = 0.498;
inline constexpr double kWheelSteerMass_kg = 0.36 + 0.215 + 0.46;  // X5-9, bracket, X8-3: on the chassis
inline constexpr double kWheelOutward_m = 0.0975;    // URDF: port to wheel centre, outward
inline constexpr double kWheelDrop_m = 0.086;        // URDF: port to wheel centre, downward
// Anisotropic friction [0.8, 0.8, 1.8]: rolling direction 0.8, along the axle 1.8.
inline constexpr double kWheelFrictionRolling = 0.8;
inline constexpr double kWheelFrictionAxial = 1.8;

// The chassis body: the plate, and the parts of modules that the simulator fixes to it (each leg's
// J1 actuator, each wheel's steer).
inline double chassis_mass_kg(const Design& design) {
  double m = kChassisMass_kg;
  for (Module mod : design.ports) {
    if (mod == Module::kWheel) m += kWheelSteerMass_kg;
    if (mod == Module::kLeg || mod == Module::kLegWheel) m += kHipActuatorMass_kg;
  }
  return m;
}

inline constexpr double kGroundFriction = 0.8;
inline constexpr double kBlockFriction = 0.7;
inline constexpr double kChassisFriction = 0.5;      // assumed
inline constexpr double kTorqueScale = 0.8;          // the authors' simulator scales limits by 0.8
// Every joint is a velocity servo: its target speed is this gain times its position error.
inline constexpr double kServoGain_1_s = 12.0;

// Contact and joint softness as a physical spring-damper (simulation.cpp converts them per step
// size to ODE's ERP and CFM, so that changing dt keeps the same physics). Contacts are compliant
// (4 kN/m: a 17-kg six-legged robot sinks about 1.4 cm on a tripod, like rubber feet on soil);
// at 1 kN/m the URDF-weight robots sank 7 cm, and stiffer contacts made the design ranking depend
// on the step size (fidelity command).
inline constexpr double kContactStiffness_N_m = 4.0e3;
inline constexpr double kContactDamping_Ns_m = 3.0e2;
inline constexpr double kJointStiffness_N_m = 1.0e6;
inline constexpr double kJointDamping_Ns_m = 1.0e4;

// Joint damping (N m s/rad) and Coulomb friction (N m) of the URDF's <dynamics>: 0.5 on X8
// actuators (J1, J2, wheel drive), 0.1 on X5 (J3, wheel steer). They take their share of the
// actuator's torque: at the drive's top speed damping alone costs 4.4 of its 5.6 N m.
struct JointLosses {
  double damping_Nms_rad;
  double friction_Nm;
};
inline constexpr JointLosses kX8Losses{0.5, 0.5};
inline constexpr JointLosses kX5Losses{0.1, 0.1};

// The same actuators as the assembly sheet's table (robogan/hardware.hpp), joint by joint.
static_assert(module_hardware(Module::kLeg).joints[0].actuator == kLegJ1.actuator &&
              module_hardware(Module::kLeg).joints[1].actuator == kLegJ2.actuator &&
              module_hardware(Module::kLeg).joints[2].actuator == kLegJ3.actuator);
static_assert(module_hardware(Module::kLegWheel).joints[0].actuator == kLegJ1.actuator &&
              module_hardware(Module::kLegWheel).joints[1].actuator == kLegJ2.actuator &&
              module_hardware(Module::kLegWheel).joints[2].actuator == kLegJ3.actuator &&
              module_hardware(Module::kLegWheel).joints[3].actuator == kWheelDrive.actuator);
static_assert(module_hardware(Module::kWheel).joints[0].actuator == kWheelSteer.actuator &&
              module_hardware(Module::kWheel).joints[1].actuator == kWheelDrive.actuator);

}  // namespace robogan::sim
