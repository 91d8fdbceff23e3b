#include "simulation.hpp"

#include "modular_policy.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace robogan::sim {

const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::kTimeUp: return "time_up";
    case StopReason::kFlipped: return "flipped";
    case StopReason::kOffCourse: return "off_course";
    case StopReason::kStuck: return "stuck";
    case StopReason::kExploded: return "exploded";
    case StopReason::kWorkerFailed: return "worker_failed";
  }
  return "?";
}

namespace {

// ODE prints LCP warnings for near-singular steps; the explosion check below is what decides.
void quiet_handler(int, const char*, va_list) {}

void init_once() {
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  dSetMessageHandler(quiet_handler);
}

// A spring-damper (robot_model.hpp) as ODE's ERP and CFM at step h (ODE's manual).
double erp(double h_s, double kp_N_m, double kd_Ns_m) { return h_s * kp_N_m / (h_s * kp_N_m + kd_Ns_m); }
double cfm(double h_s, double kp_N_m, double kd_Ns_m) { return 1.0 / (h_s * kp_N_m + kd_Ns_m); }

constexpr int kMaxContactsPerPair = 4;
constexpr double kStuckWindow_s = 2.0;     // the authors' 25 control steps of 1/12 s
constexpr double kStuckDistance_m = 0.02;
constexpr double kFlipUpDot = 0.1;
constexpr double kCourseHalfWidth_m = 2.0;
constexpr double kMaxSpeed_m_s = 30.0;     // anything faster is an explosion
constexpr double kMaxPosition_m = 1000.0;  // and anything farther than this from the start
constexpr double kStartClearance_m = 0.005;  // the robot's lowest point above the ground at t = 0
constexpr double kMaxSpin_rad_s = 200.0;
// ODE's dParamFudgeFactor (default 1): a motor driving a joint off its stop overshoots for one
// step (ODE manual). A servo knee's light lower link, pressed to its stop by the load while the
// servo pulls it away, blew up in one 20-ms step (lwblnw on 1012 under knees-fbafd4df: 216 rad/s).
// Only servo knees get it, so every rigid-knee J (every committed table but the knee policy's) stays.
constexpr double kServoKneeStopFudge = 0.1;

enum class Surface : std::uint8_t { kGround, kBlock, kChassis, kFoot, kWheel };
struct GeomInfo {
  Surface surface;
};
const GeomInfo kGroundInfo{Surface::kGround}, kBlockInfo{Surface::kBlock}, kChassisInfo{Surface::kChassis},
    kFootInfo{Surface::kFoot}, kWheelInfo{Surface::kWheel};

double surface_friction(Surface s) {
  switch (s) {
    case Surface::kGround: return kGroundFriction;
    case Surface::kBlock: return kBlockFriction;
    case Surface::kChassis: return kChassisFriction;
    case Surface::kFoot: return kFootFriction;
    case Surface::kWheel: return kWheelFrictionRolling;
  }
  return 1.0;
}

struct Joint1 {  // a position- or velocity-servoed joint axis
  dJointID joint = nullptr;
  int axis = 0;             // universal joints have two motorised axes
  double sign = 1.0;        // module convention angle = neutral + sign * ODE angle
  double neutral_rad = 0.0;
  double max_torque_Nm = 0, max_speed_rad_s = 0;
  JointLosses losses{0, 0};
};

double joint_angle(const Joint1& j) {
  if (dJointGetType(j.joint) == dJointTypeUniversal)
    return j.axis == 0 ? dJointGetUniversalAngle1(j.joint) : dJointGetUniversalAngle2(j.joint);
  return dJointGetHingeAngle(j.joint);
}
double joint_rate(const Joint1& j) {
  if (dJointGetType(j.joint) == dJointTypeUniversal)
    return j.axis == 0 ? dJointGetUniversalAngle1Rate(j.joint) : dJointGetUniversalAngle2Rate(j.joint);
  return dJointGetHingeAngleRate(j.joint);
}
// Sets an ODE joint parameter on the joint's axis (ODE numbers axis 2's copy dParamX + dParamGroup).
void set_param(const Joint1& j, int param, double value) {
  const int p = param + (j.axis == 0 ? 0 : dParamGroup);
  if (dJointGetType(j.joint) == dJointTypeUniversal) dJointSetUniversalParam(j.joint, p, value);
  else dJointSetHingeParam(j.joint, p, value);
}
void set_motor(const Joint1& j, double ode_velocity, double fmax) {
  set_param(j, dParamVel, ode_velocity);
  set_param(j, dParamFMax, fmax);
}
// What the actuator has left for the load: its limit minus the joint's damping at the current
// rate and its Coulomb friction (the URDF's <dynamics>). Taken from the limit rather than applied
// as an explicit torque, which would be unstable for the light wheel at a 20 ms step.
double servo_torque_Nm(const Joint1& j, double rate_rad_s, double torque_scale) {
  const double loss = j.losses.damping_Nms_rad * std::abs(rate_rad_s) + j.losses.friction_Nm;
  return std::max(0.0, j.max_torque_Nm * torque_scale - loss);
}
void set_stops(const Joint1& j, const JointSpec& spec) {
  // Module range [lo, hi] -> ODE range, flipped when the ODE angle runs the other way.
  double lo = (spec.lo_rad - j.neutral_rad) * j.sign, hi = (spec.hi_rad - j.neutral_rad) * j.sign;
  if (lo > hi) std::swap(lo, hi);
  set_param(j, dParamLoStop, lo);
  set_param(j, dParamHiStop, hi);
}

struct PortParts {
  Module module = Module::kNone;
  std::array<Joint1, 3> leg{};  // J1 yaw, J2 pitch (one universal joint), J3 knee (hinge)
  Joint1 drive{};               // wheel drive hinge
};

// Everything one episode owns; destroyed with the episode.
class World {
 public:
  World(const Design& design, const Terrain& terrain, const SimConfig& cfg, bool rigid_knees);
  ~World() {
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(robot_space_);
    dSpaceDestroy(terrain_space_);
    dWorldDestroy(world_);
  }
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  EvalResult run(Controller& controller, EpisodeTrace* trace);
  RobotDescription describe() const;

 private:
  dBodyID add_body(const dMass& m, double x, double y, double z);
  void build_leg(int port, bool with_wheel);
  void build_wheel(int port);
  // Drive hinge along the chassis y axis turned by yaw_rad about +z.
  Joint1 add_wheel(dBodyID parent, double x, double y, double z, double yaw_rad);
  void read_state(double t, RobotState* s) const;
  void apply(const RobotState& state, const std::array<PortCommand, kPortCount>& cmd);
  bool state_is_sane() const;
  void snapshot(double t, EpisodeTrace* trace) const;
  void collide();
  static void near_callback(void* data, dGeomID a, dGeomID b);

  const Design design_;
  const SimConfig cfg_;
  dWorldID world_;
  dSpaceID robot_space_, terrain_space_;
  // Broad phase against the terrain: static axis-aligned blocks sorted by their back edge, so
  // each robot geom meets only the few blocks its bounding box overlaps (ODE's space-vs-space
  // collide2 tests every block).
  struct TerrainBox {
    double x_min_m, x_max_m, y_min_m, y_max_m, z_max_m;
    dGeomID geom;
  };
  std::vector<TerrainBox> boxes_;
  double longest_box_x_m_ = 0;
  dGeomID ground_ = nullptr;
  std::vector<dGeomID> robot_geoms_;
  dJointGroupID contacts_;
  dBodyID chassis_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::array<PortParts, kPortCount> parts_{};
  double chassis_z0_m_ = 0;
  // Points fixed to bodies (offsets in the body's frame) that a trace records: hips, knees,
  // feet, wheel centres.
  struct BodyPoint {
    dBodyID body;
    std::array<double, 3> offset_m;
    TracePoint what;
  };
  std::vector<BodyPoint> points_;
  void add_point(dBodyID body, double x, double y, double z, int port, TracePoint::Kind kind);
  double contact_erp_ = 0, contact_cfm_ = 0;
  bool rigid_knees_ = false;
};

// Depth of a module's lowest point below its port at the neutral pose.
double module_depth_m(Module m) {
  switch (m) {
    case Module::kNone: return 0.0;
    case Module::kLeg: return kLegLink_m + kFootRadius_m - kHipAbovePort_m;
    case Module::kWheel: return kWheelDrop_m + kWheelRadius_m;
    case Module::kLegWheel: return kLegWheelLowerLink_m + kWheelRadius_m - kHipAbovePort_m;
  }
  return 0.0;
}

World::World(const Design& design, const Terrain& terrain, const SimConfig& cfg, bool rigid_knees)
    : design_(design), cfg_(cfg), rigid_knees_(rigid_knees) {
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -kGravity_m_s2);
  dWorldSetERP(world_, erp(cfg.dt_s, kJointStiffness_N_m, kJointDamping_Ns_m));
  dWorldSetCFM(world_, cfm(cfg.dt_s, kJointStiffness_N_m, kJointDamping_Ns_m));
  dWorldSetQuickStepNumIterations(world_, cfg.quick_iterations);
  dWorldSetAutoDisableFlag(world_, 0);
  contact_erp_ = erp(cfg.dt_s, kContactStiffness_N_m, kContactDamping_Ns_m);
  contact_cfm_ = cfm(cfg.dt_s, kContactStiffness_N_m, kContactDamping_Ns_m);
  robot_space_ = dSimpleSpaceCreate(nullptr);
  // The spaces only own the geoms; collide() pairs robot geoms with nearby blocks itself.
  terrain_space_ = dSimpleSpaceCreate(nullptr);
  contacts_ = dJointGroupCreate(0);

  ground_ = dCreatePlane(terrain_space_, 0, 0, 1, 0);
  dGeomSetData(ground_, const_cast<GeomInfo*>(&kGroundInfo));
  for (const Block& b : terrain.blocks) {
    if (b.height_m <= 0) continue;
    dGeomID g = dCreateBox(terrain_space_, b.size_x_m, b.size_y_m, b.height_m);
    dGeomSetPosition(g, b.x_m, b.y_m, b.height_m / 2);
    dGeomSetData(g, const_cast<GeomInfo*>(&kBlockInfo));
    boxes_.push_back({b.x_m - b.size_x_m / 2, b.x_m + b.size_x_m / 2, b.y_m - b.size_y_m / 2, b.y_m + b.size_y_m / 2,
                      b.height_m, g});
    longest_box_x_m_ = std::max(longest_box_x_m_, b.size_x_m);
  }
  // Stable: blocks with equal back edges keep file order, the same in a mirrored terrain.
  std::stable_sort(boxes_.begin(), boxes_.end(), [](const TerrainBox& a, const TerrainBox& b) { return a.x_min_m < b.x_min_m; });

  double depth_m = kChassisSizeZ_m / 2;
  for (Module m : design.ports) depth_m = std::max(depth_m, module_depth_m(m) - kPortZ_m);
  chassis_z0_m_ = depth_m + kStartClearance_m;
  dMass m;
  dMassSetBoxTotal(&m, chassis_mass_kg(design), kChassisSizeX_m, kChassisSizeY_m, kChassisSizeZ_m);
  chassis_ = add_body(m, 0, 0, chassis_z0_m_);
  dGeomID cg = dCreateBox(robot_space_, kChassisSizeX_m, kChassisSizeY_m, kChassisSizeZ_m);
  dGeomSetBody(cg, chassis_);
  dGeomSetData(cg, const_cast<GeomInfo*>(&kChassisInfo));
  robot_geoms_.push_back(cg);

  for (int p = 0; p < kPortCount; ++p) {
    const Module mod = design.ports[static_cast<std::size_t>(p)];
    parts_[static_cast<std::size_t>(p)].module = mod;
    if (mod == Module::kLeg) build_leg(p, false);
    if (mod == Module::kLegWheel) build_leg(p, true);
    if (mod == Module::kWheel) build_wheel(p);
  }
}

dBodyID World::add_body(const dMass& m, double x, double y, double z) {
  dBodyID b = dBodyCreate(world_);
  dBodySetMass(b, &m);
  dBodySetPosition(b, x, y, z);
  bodies_.push_back(b);
  return b;
}

void World::build_leg(int port, bool with_wheel) {
  const PortMount& pm = kPorts[static_cast<std::size_t>(port)];
  PortParts& parts = parts_[static_cast<std::size_t>(port)];
  const double ux = std::cos(pm.outward_rad), uy = std::sin(pm.outward_rad);
  const double hx = pm.x_m, hy = pm.y_m, hz = chassis_z0_m_ + kPortZ_m + kHipAbovePort_m;
  const double L = kLegLink_m;
  const double L2 = lower_link_m(with_wheel);
  const double lower_mass_kg = lower_link_mass_kg(with_wheel);

  // Upper link level, straight out of the port (J1 = pi/2, J2 = 0); lower link vertical,
  // hanging from the knee (J3 = pi/2). A knee the controller never moves is built rigid: the two
  // links become one body, which halves a legged robot's step cost.
  dMass upper_m, lower_m;
  dMassSetCapsuleTotal(&upper_m, kUpperLinkMass_kg, 1, kLegLinkRadius_m, L);  // along body x
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, pm.outward_rad);
  dMassRotate(&upper_m, R);
  dMassSetCapsuleTotal(&lower_m, lower_mass_kg, 3, kLegLinkRadius_m, L2);
  dBodyID upper, lower;
  if (rigid_knees_) {
    dMassTranslate(&upper_m, ux * L / 2, uy * L / 2, 0);
    dMassTranslate(&lower_m, ux * L, uy * L, -L2 / 2);
    dMassAdd(&upper_m, &lower_m);
    const double cx = upper_m.c[0], cy = upper_m.c[1], cz = upper_m.c[2];
    dMassTranslate(&upper_m, -cx, -cy, -cz);  // ODE wants the centre of mass at the body origin
    upper = lower = add_body(upper_m, hx + cx, hy + cy, hz + cz);
  } else {
    upper = add_body(upper_m, hx + ux * L / 2, hy + uy * L / 2, hz);
    lower = add_body(lower_m, hx + ux * L, hy + uy * L, hz - L2 / 2);
  }

  // J1 (yaw, about +z) and J2 (pitch, about the horizontal axis across the leg) share the hip
  // in one universal joint: one body fewer per leg than two hinges, same motion.
  dJointID hip = dJointCreateUniversal(world_, nullptr);
  dJointAttach(hip, chassis_, upper);
  dJointSetUniversalAnchor(hip, hx, hy, hz);
  dJointSetUniversalAxis1(hip, 0, 0, 1);
  dJointSetUniversalAxis2(hip, uy, -ux, 0);  // u x z: + lifts the foot
  dJointID knee = nullptr;
  if (!rigid_knees_) {
    knee = dJointCreateHinge(world_, nullptr);
    dJointAttach(knee, upper, lower);
    dJointSetHingeAnchor(knee, hx + ux * L, hy + uy * L, hz);
    dJointSetHingeAxis(knee, uy, -ux, 0);  // + swings the foot outward (opens the knee)
  }

  parts.leg[0] = {hip, 0, -1.0, kLegJ1Neutral_rad, kLegJ1.torque_Nm, kLegJ1.speed_rad_s, kX8Losses};
  parts.leg[1] = {hip, 1, -1.0, 0.0, kLegJ2.torque_Nm, kLegJ2.speed_rad_s, kX8Losses};
  parts.leg[2] = {knee, 0, -1.0, kLegJ3Neutral_rad, kLegJ3.torque_Nm, kLegJ3.speed_rad_s, kX5Losses};
  set_stops(parts.leg[0], kLegJ1);
  set_stops(parts.leg[1], kLegJ2);
  if (knee) {
    set_stops(parts.leg[2], kLegJ3);
    set_param(parts.leg[2], dParamFudgeFactor, kServoKneeStopFudge);
  }

  const double foot_x = hx + ux * L, foot_y = hy + uy * L, foot_z = hz - L2;
  add_point(upper, hx, hy, hz, port, TracePoint::kHip);
  add_point(upper, hx + ux * L, hy + uy * L, hz, port, TracePoint::kKnee);
  add_point(lower, foot_x, foot_y, foot_z, port, with_wheel ? TracePoint::kWheel : TracePoint::kFoot);
  if (!with_wheel) {
    dGeomID foot = dCreateSphere(robot_space_, kFootRadius_m);
    dGeomSetBody(foot, lower);
    const double* lp = dBodyGetPosition(lower);  // body frames start aligned with the world
    dGeomSetOffsetPosition(foot, foot_x - lp[0], foot_y - lp[1], foot_z - lp[2]);
    dGeomSetData(foot, const_cast<GeomInfo*>(&kFootInfo));
    robot_geoms_.push_back(foot);
    return;
  }
  // The leg-wheel's axle is the lower link's, along the leg (URDF): it rolls across the leg's
  // direction, so it rolls forward only when J1 points the leg sideways.
  parts.drive = add_wheel(lower, foot_x, foot_y, foot_z, pm.outward_rad - kPi / 2);
  if (!port_is_left(port)) parts.drive.sign = -1.0;  // a right leg's axle points the other way
}

void World::build_wheel(int port) {
  const PortMount& pm = kPorts[static_cast<std::size_t>(port)];
  const double ux = std::cos(pm.outward_rad), uy = std::sin(pm.outward_rad);
  const double x = pm.x_m + ux * kWheelOutward_m, y = pm.y_m + uy * kWheelOutward_m;
  const double z = chassis_z0_m_ + kPortZ_m - kWheelDrop_m;
  parts_[static_cast<std::size_t>(port)].drive = add_wheel(chassis_, x, y, z, 0.0);
  add_point(chassis_, pm.x_m, pm.y_m, chassis_z0_m_ + kPortZ_m, port, TracePoint::kHip);
  add_point(chassis_, x, y, z, port, TracePoint::kWheel);
}

void World::add_point(dBodyID body, double x, double y, double z, int port, TracePoint::Kind kind) {
  // Body frames start aligned with the world (wheels, turned about their centre, get none here).
  const double* p = dBodyGetPosition(body);
  points_.push_back({body, {x - p[0], y - p[1], z - p[2]}, {port, design_.ports[static_cast<std::size_t>(port)], kind}});
}

void World::snapshot(double t, EpisodeTrace* trace) const {
  TraceSnapshot s;
  s.t_s = t;
  const double* p = dBodyGetPosition(chassis_);
  const double* R = dBodyGetRotation(chassis_);
  s.chassis_m = {p[0], p[1], p[2]};
  s.chassis_rotation = {R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10]};
  for (const BodyPoint& bp : points_) {
    dVector3 w;
    dBodyGetRelPointPos(bp.body, bp.offset_m[0], bp.offset_m[1], bp.offset_m[2], w);
    s.points_m.push_back({w[0], w[1], w[2]});
  }
  trace->snapshots.push_back(std::move(s));
}

Joint1 World::add_wheel(dBodyID parent, double x, double y, double z, double yaw_rad) {
  dMass m;
  dMassSetCylinderTotal(&m, kWheelMass_kg, 2, kWheelRadius_m, kWheelWidth_m);  // inertia of the disc, axle along body y
  dBodyID wheel = add_body(m, x, y, z);
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, yaw_rad);
  dBodySetRotation(wheel, R);
  // Collides as a sphere of the wheel's radius: exact single-point contacts with the ground and
  // block edges, where ODE's cylinder contacts jitter and cost more solver rows.
  dGeomID g = dCreateSphere(robot_space_, kWheelRadius_m);
  dGeomSetBody(g, wheel);
  dGeomSetData(g, const_cast<GeomInfo*>(&kWheelInfo));
  robot_geoms_.push_back(g);
  dJointID drive = dJointCreateHinge(world_, nullptr);
  dJointAttach(drive, wheel, parent);
  dJointSetHingeAnchor(drive, x, y, z);
  dJointSetHingeAxis(drive, -std::sin(yaw_rad), std::cos(yaw_rad), 0);
  return {drive, 0, 1.0, 0.0, kWheelDrive.torque_Nm, kWheelDrive.speed_rad_s, kX8Losses};
}

void World::collide() {
  for (dGeomID g : robot_geoms_) {
    dReal aabb[6];  // min x, max x, min y, max y, min z, max z
    dGeomGetAABB(g, aabb);
    if (aabb[4] <= 0) near_callback(this, g, ground_);
    // Blocks whose back edge lies in [min x - longest block, max x] can overlap in x.
    auto it = std::lower_bound(boxes_.begin(), boxes_.end(), aabb[0] - longest_box_x_m_,
                               [](const TerrainBox& b, double x) { return b.x_min_m < x; });
    for (; it != boxes_.end() && it->x_min_m <= aabb[1]; ++it) {
      if (it->x_max_m < aabb[0] || it->y_max_m < aabb[2] || it->y_min_m > aabb[3] || it->z_max_m < aabb[4]) continue;
      near_callback(this, g, it->geom);
    }
  }
}

void World::near_callback(void* data, dGeomID a, dGeomID b) {
  World* w = static_cast<World*>(data);
  std::array<dContact, kMaxContactsPerPair> c{};
  const int n = dCollide(a, b, kMaxContactsPerPair, &c[0].geom, sizeof(dContact));
  if (n == 0) return;
  const auto* ia = static_cast<const GeomInfo*>(dGeomGetData(a));
  const auto* ib = static_cast<const GeomInfo*>(dGeomGetData(b));
  // Friction coefficients multiply, as in the authors' PyBullet setup.
  const double mu = surface_friction(ia->surface) * surface_friction(ib->surface);
  const bool wheel = ia->surface == Surface::kWheel || ib->surface == Surface::kWheel;
  const double mu_axial = mu / kWheelFrictionRolling * kWheelFrictionAxial;
  for (int i = 0; i < n; ++i) {
    dContact& ct = c[static_cast<std::size_t>(i)];
    ct.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    ct.surface.mu = mu;
    ct.surface.soft_erp = w->contact_erp_;
    ct.surface.soft_cfm = w->contact_cfm_;
    if (wheel) {
      // fdir1 along the axle (chassis y, projected into the contact plane): grips sideways.
      dBodyID wb = dGeomGetBody(ia->surface == Surface::kWheel ? a : b);
      dVector3 axle;
      dBodyVectorToWorld(wb, 0, 1, 0, axle);
      const double* nrm = ct.geom.normal;
      const double dn = axle[0] * nrm[0] + axle[1] * nrm[1] + axle[2] * nrm[2];
      double f[3] = {axle[0] - dn * nrm[0], axle[1] - dn * nrm[1], axle[2] - dn * nrm[2]};
      const double len = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
      if (len > 1e-6) {
        ct.surface.mode |= dContactMu2 | dContactFDir1;
        ct.surface.mu = mu_axial;
        ct.surface.mu2 = mu;
        for (int k = 0; k < 3; ++k) ct.fdir1[k] = f[k] / len;
      }
    }
    dJointID j = dJointCreateContact(w->world_, w->contacts_, &ct);
    dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
  }
}

void World::read_state(double t, RobotState* s) const {
  s->t_s = t;
  const double* p = dBodyGetPosition(chassis_);
  s->chassis_pos_m = {p[0], p[1], p[2]};
  const double* R = dBodyGetRotation(chassis_);  // row-major 3x4: body x axis is column 0
  s->chassis_yaw_rad = std::atan2(R[4], R[0]);
  s->chassis_pitch_rad = std::asin(std::clamp(-R[8], -1.0, 1.0));
  s->chassis_roll_rad = std::atan2(R[9], R[10]);
  const double* w = dBodyGetAngularVel(chassis_);
  for (int i = 0; i < 3; ++i) s->chassis_omega_body_rad_s[static_cast<std::size_t>(i)] = R[i] * w[0] + R[4 + i] * w[1] + R[8 + i] * w[2];
  for (std::size_t i = 0; i < kPortCount; ++i) {
    const PortParts& parts = parts_[i];
    PortState& ps = s->ports[i];
    ps.module = parts.module;
    if (parts.module == Module::kLeg || parts.module == Module::kLegWheel) {
      for (std::size_t k = 0; k < 3; ++k) {
        const Joint1& j = parts.leg[k];
        ps.q_rad[k] = j.neutral_rad + (j.joint ? j.sign * joint_angle(j) : 0.0);
        ps.qd_rad_s[k] = j.joint ? j.sign * joint_rate(j) : 0.0;
      }
    }
    if (parts.drive.joint) ps.wheel_rate_rad_s = parts.drive.sign * joint_rate(parts.drive);
  }
}

void World::apply(const RobotState& state, const std::array<PortCommand, kPortCount>& cmd) {
  for (std::size_t i = 0; i < kPortCount; ++i) {
    const PortParts& parts = parts_[i];
    if (parts.module == Module::kLeg || parts.module == Module::kLegWheel) {
      for (std::size_t k = 0; k < 3; ++k) {
        const Joint1& j = parts.leg[k];
        if (!j.joint) continue;
        const double q = state.ports[i].q_rad[k];  // read this step by read_state
        const double v = std::clamp(kServoGain_1_s * (cmd[i].q_target_rad[k] - q), -j.max_speed_rad_s,
                                    j.max_speed_rad_s);
        set_motor(j, j.sign * v, servo_torque_Nm(j, state.ports[i].qd_rad_s[k], cfg_.torque_scale));
      }
    }
    if (parts.drive.joint) {
      const Joint1& j = parts.drive;
      const double v = std::clamp(cmd[i].wheel_rate_rad_s, -j.max_speed_rad_s, j.max_speed_rad_s);
      set_motor(j, j.sign * v, servo_torque_Nm(j, state.ports[i].wheel_rate_rad_s, cfg_.torque_scale));
    }
  }
}

bool World::state_is_sane() const {
  for (dBodyID b : bodies_) {
    const double* p = dBodyGetPosition(b);
    const double* v = dBodyGetLinearVel(b);
    const double* w = dBodyGetAngularVel(b);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k]) || !std::isfinite(v[k]) || !std::isfinite(w[k])) return false;
      if (std::abs(p[k]) > kMaxPosition_m) return false;
    }
    if (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > kMaxSpeed_m_s * kMaxSpeed_m_s) return false;
    if (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] > kMaxSpin_rad_s * kMaxSpin_rad_s) return false;
  }
  return true;
}

EvalResult World::run(Controller& controller, EpisodeTrace* trace) {
  controller.reset(design_);
  RobotState state;
  std::array<PortCommand, kPortCount> cmd{};
  const long steps = std::lround(cfg_.duration_s / cfg_.dt_s);
  const long stuck_steps = std::max(1L, std::lround(kStuckWindow_s / cfg_.dt_s));
  const long snapshot_steps = trace ? std::max(1L, std::lround(trace->snapshot_every_s / cfg_.dt_s)) : 0;
  // Reads the state after a step; changes nothing the next step sees.
  auto record = [&](long done) {
    const double* p = dBodyGetPosition(chassis_);
    const double t = static_cast<double>(done) * cfg_.dt_s;
    trace->path.push_back({t, p[0], p[1], p[2]});
    if (done % snapshot_steps == 0) snapshot(t, trace);
  };
  if (trace) {
    for (const BodyPoint& bp : points_) trace->points.push_back(bp.what);
    record(0);
  }
  double window_x_m = 0, window_y_m = 0;
  EvalResult r;
  long step = 0;
  for (; step < steps; ++step) {
    const double t = static_cast<double>(step) * cfg_.dt_s;
    read_state(t, &state);
    controller.command(state, cmd);
    apply(state, cmd);
    collide();
    step_physics(world_, cfg_.dt_s, cfg_.stepper);
    dJointGroupEmpty(contacts_);
    if (!state_is_sane()) {
      r = {0.0, StopReason::kExploded, static_cast<float>(static_cast<double>(step + 1) * cfg_.dt_s)};
      if (trace) trace->result = r;
      return r;
    }
    if (trace) record(step + 1);
    if (!cfg_.early_stops) continue;
    const double* p = dBodyGetPosition(chassis_);
    const double* R = dBodyGetRotation(chassis_);  // row-major 3x4; body z axis is column 2
    if (R[10] < kFlipUpDot) { r.reason = StopReason::kFlipped; ++step; break; }
    if (std::abs(p[1]) > kCourseHalfWidth_m) { r.reason = StopReason::kOffCourse; ++step; break; }
    if ((step + 1) % stuck_steps == 0) {
      const double dx = p[0] - window_x_m, dy = p[1] - window_y_m;
      if (step + 1 > stuck_steps && dx * dx + dy * dy < kStuckDistance_m * kStuckDistance_m) {
        r.reason = StopReason::kStuck; ++step; break;
      }
      window_x_m = p[0];
      window_y_m = p[1];
    }
  }
  r.distance_m = dBodyGetPosition(chassis_)[0];
  r.sim_time_s = static_cast<float>(static_cast<double>(step) * cfg_.dt_s);
  if (trace) {
    if (trace->snapshots.empty() || trace->snapshots.back().t_s != static_cast<double>(step) * cfg_.dt_s)
      snapshot(static_cast<double>(step) * cfg_.dt_s, trace);
    trace->result = r;
  }
  return r;
}

namespace {

double get_param(const Joint1& j, int param) {
  const int p = param + (j.axis == 0 ? 0 : dParamGroup);
  return dJointGetType(j.joint) == dJointTypeUniversal ? dJointGetUniversalParam(j.joint, p) : dJointGetHingeParam(j.joint, p);
}

// +1 when ODE's angle of j grows as `child` turns positively about `axis` (through `anchor`)
// relative to the other body, -1 otherwise: found by turning the child a little and back.
double urdf_sign(const Joint1& j, dBodyID child, const dVector3 anchor, const dVector3 axis) {
  const double before = joint_angle(j);
  const dVector3 p0 = {dBodyGetPosition(child)[0], dBodyGetPosition(child)[1], dBodyGetPosition(child)[2], 0};
  dMatrix3 R0;
  std::copy(dBodyGetRotation(child), dBodyGetRotation(child) + 12, R0);
  constexpr double kTurn_rad = 1e-3;
  dMatrix3 D, R1;
  dRFromAxisAndAngle(D, axis[0], axis[1], axis[2], kTurn_rad);
  dMultiply0_333(R1, D, R0);
  const dVector3 rel = {p0[0] - anchor[0], p0[1] - anchor[1], p0[2] - anchor[2], 0};
  dVector3 moved;
  dMultiply0_331(moved, D, rel);
  dBodySetRotation(child, R1);
  dBodySetPosition(child, anchor[0] + moved[0], anchor[1] + moved[1], anchor[2] + moved[2]);
  const double after = joint_angle(j);
  dBodySetRotation(child, R0);
  dBodySetPosition(child, p0[0], p0[1], p0[2]);
  return after > before ? 1.0 : -1.0;
}

}  // namespace

RobotDescription World::describe() const {
  RobotDescription d;
  const double* c0 = dBodyGetPosition(chassis_);
  auto body = [&](dBodyID b, const std::string& name) {
    dMass m;
    dBodyGetMass(b, &m);
    const double* R = dBodyGetRotation(b);
    // World inertia R I R^T (ODE matrices: rows of 4).
    double I[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double v = 0;
        for (int a = 0; a < 3; ++a)
          for (int k = 0; k < 3; ++k) v += R[r * 4 + a] * m.I[a * 4 + k] * R[c * 4 + k];
        I[r][c] = v;
      }
    const double* p = dBodyGetPosition(b);
    d.bodies.push_back({name, m.mass, {p[0] - c0[0], p[1] - c0[1], p[2] - c0[2]}, {I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2]}});
  };
  auto joint = [&](const Joint1& j, const std::string& name, const std::string& parent, const std::string& child, dBodyID child_body) {
    JointDescription jd;
    jd.name = name;
    jd.parent = parent;
    jd.child = child;
    dVector3 anchor, axis;
    if (dJointGetType(j.joint) == dJointTypeUniversal) {
      dJointGetUniversalAnchor(j.joint, anchor);
      if (j.axis == 0) dJointGetUniversalAxis1(j.joint, axis);
      else dJointGetUniversalAxis2(j.joint, axis);
    } else {
      dJointGetHingeAnchor(j.joint, anchor);
      dJointGetHingeAxis(j.joint, axis);
    }
    jd.anchor_m = {anchor[0] - c0[0], anchor[1] - c0[1], anchor[2] - c0[2]};
    jd.axis = {axis[0], axis[1], axis[2]};
    const double lo = get_param(j, dParamLoStop), hi = get_param(j, dParamHiStop);
    jd.limited = std::isfinite(lo) && std::isfinite(hi);
    if (jd.limited) {
      const double sign = urdf_sign(j, child_body, anchor, axis);
      jd.lower_rad = std::min(sign * lo, sign * hi);
      jd.upper_rad = std::max(sign * lo, sign * hi);
    }
    jd.effort_Nm = j.max_torque_Nm * cfg_.torque_scale;
    jd.velocity_rad_s = j.max_speed_rad_s;
    jd.damping_Nms_rad = j.losses.damping_Nms_rad;
    jd.friction_Nm = j.losses.friction_Nm;
    d.joints.push_back(jd);
  };
  body(chassis_, "chassis");
  for (int port = 0; port < kPortCount; ++port) {
    const PortParts& parts = parts_[static_cast<std::size_t>(port)];
    const std::string p = "port" + std::to_string(port) + "_";
    if (parts.module == Module::kLeg || parts.module == Module::kLegWheel) {
      const dBodyID upper = dJointGetBody(parts.leg[0].joint, 1);
      const std::string upper_name = rigid_knees_ ? p + "leg" : p + "upper";
      body(upper, upper_name);
      joint(parts.leg[0], p + "j1", "chassis", upper_name, upper);
      joint(parts.leg[1], p + "j2", "chassis", upper_name, upper);
      std::string lower_name = upper_name;
      if (parts.leg[2].joint) {
        const dBodyID lower = dJointGetBody(parts.leg[2].joint, 1);
        lower_name = p + "lower";
        body(lower, lower_name);
        joint(parts.leg[2], p + "j3", upper_name, lower_name, lower);
      }
      if (parts.module == Module::kLegWheel) {
        const dBodyID wheel = dJointGetBody(parts.drive.joint, 0);
        body(wheel, p + "wheel");
        joint(parts.drive, p + "drive", lower_name, p + "wheel", wheel);
      }
    } else if (parts.module == Module::kWheel) {
      const dBodyID wheel = dJointGetBody(parts.drive.joint, 0);
      body(wheel, p + "wheel");
      joint(parts.drive, p + "drive", "chassis", p + "wheel", wheel);
    }
  }
  return d;
}

}  // namespace

void step_physics(dWorldID world, double dt_s, Stepper stepper) {
  const int stepped = stepper == Stepper::kQuick ? dWorldQuickStep(world, dt_s) : dWorldStep(world, dt_s);
  if (!stepped) throw std::runtime_error("out of memory: ODE could not allocate the memory of a physics step");
}

void init_physics() {
  static std::once_flag once;
  std::call_once(once, init_once);
}

EvalResult simulate_episode(const Design& design, const Terrain& terrain, const SimConfig& config, Controller& controller,
                            EpisodeTrace* trace) {
  init_physics();
  dRandSetSeed(0);  // QuickStep shuffles rows with the global dRand: same start, same result
  World world(design, terrain, config, controller.holds_knees_fixed());
  controller.set_terrain(terrain);
  return world.run(controller, trace);
}

RobotDescription describe_robot(const Design& design) {
  init_physics();
  const World world(design, Terrain{}, SimConfig{}, false);
  return world.describe();
}

EvalResult simulate(const Design& design, const Terrain& terrain, const SimConfig& config, Controller& controller) {
  // The ensemble: each start offset, for the design and (if asked) for its mirror image on the
  // mirrored terrain. Starting dy to the left is the terrain moved dy to the right.
  std::vector<double> starts_m;
  for (int k = 1; k <= config.start_pairs; ++k) {
    starts_m.push_back(-k * kStartSpacing_m);
    starts_m.push_back(k * kStartSpacing_m);
  }
  if (starts_m.empty()) starts_m.push_back(0.0);
  std::vector<EvalResult> runs;
  for (double dy : starts_m) {
    Terrain t = terrain;
    for (Block& b : t.blocks) b.y_m -= dy;
    runs.push_back(simulate_episode(design, t, config, controller));
    if (is_failure(runs.back().reason)) return runs.back();
    if (!config.mirror_average) continue;
    runs.push_back(simulate_episode(mirror(design), mirror(t), config, controller));
    if (is_failure(runs.back().reason)) return runs.back();
  }
  const std::size_t n = runs.size();
  // Summed in sorted order, so J(d, T) == J(mirror d, mirror T) bit for bit: both see the same
  // multiset of episodes. The reported stop reason is the worst episode's.
  std::sort(runs.begin(), runs.end(), [](const EvalResult& a, const EvalResult& b) {
    return a.distance_m < b.distance_m || (a.distance_m == b.distance_m && a.reason < b.reason);
  });
  EvalResult r = runs[0];
  double sum_m = 0, sum_s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum_m += runs[i].distance_m;
    sum_s += runs[i].sim_time_s;
  }
  r.distance_m = sum_m / static_cast<double>(n);
  r.sim_time_s = static_cast<float>(sum_s / static_cast<double>(n));
  return r;
}

std::unique_ptr<Controller> make_controller(const SimConfig& config) {
  if (config.controller == ControllerKind::kLearned) {
    const std::string& loaded = learned_policy_hash();
    if (!config.policy_hash[0]) throw std::runtime_error("the learned controller has no policy loaded (--controller learned=FILE)");
    if (!loaded.empty() && loaded != config.policy_hash.data())
      throw std::runtime_error("the learned policy loaded (" + loaded + ") is not the one this J names (" +
                               std::string(config.policy_hash.data()) + ")");
  }
  return make_controller(config.controller);
}

void use_learned_policy(SimConfig& config, std::shared_ptr<const ModularPolicy> policy) {
  config.controller = ControllerKind::kLearned;
  set_learned_policy(std::move(policy));
  const std::string& hash = learned_policy_hash();
  std::copy(hash.begin(), hash.end(), config.policy_hash.begin());
  config.policy_hash[hash.size()] = '\0';
}

EvalResult simulate(const Design& design, const Terrain& terrain, const SimConfig& config) {
  const std::unique_ptr<Controller> controller = make_controller(config);
  return simulate(design, terrain, config, *controller);
}

}  // namespace robogan::sim
