// A design as URDF, for ROS, RViz and Gazebo: the chassis and each port's module with the
// geometry, masses, inertias, joint limits and joint losses of robot_model.hpp, computed the way
// the simulator builds its bodies (simulation.cpp: ODE's box, capsule and cylinder inertias), so
// that describe_robot() and the URDF agree to rounding (tests/unit/urdf_test.cpp).
//
// Frames: every link's frame sits at the joint that carries it, axes along the chassis' at zero
// joint angles (x forward, y left, z up); the chassis frame at its centre. Zero joint angles are
// the simulator's build pose: legs straight out of their ports (J1 = pi/2 in the module's
// convention), upper links level, lower links vertical (J3 = pi/2). Joint angle q, in the URDF
// convention (the child turns by +q about the axis), is the module angle minus that neutral.
// Per leg, J1 and J2 are the simulator's one universal joint: two revolute joints with a
// massless link (portN_hip) between them, as URDF has no universal joint. Joint efforts are
// the actuators' torque limits times kTorqueScale, what the simulator applies. Wheel steers are
// held by the controller, so the simulator makes them rigid (their actuator's mass is the
// chassis'): the wheel's drive joint hangs from the chassis. Collision shapes are the
// simulator's: the chassis box, sphere feet, wheels as spheres of their radius; visuals show the
// links (cylinders) and the wheels as discs.
#pragma once

#include <string>

#include "robogan/design.hpp"

namespace robogan::sim {

std::string design_urdf(const Design& design);

// The design's mass: the chassis and its modules, as in the URDF.
double design_mass_kg(const Design& design);

}  // namespace robogan::sim
