// One episode of one design on one terrain in its own ODE world: J = forward displacement.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "controller.hpp"
#include "robot_model.hpp"
#include "robogan/design.hpp"
#include "robogan/terrain.hpp"

struct dxWorld;

namespace robogan::sim {

inline constexpr double kStartSpacing_m = 0.05;  // between side-shifted starts (--episodes 4, 8)

enum class Stepper : std::uint8_t { kQuick = 0, kAccurate = 1 };  // dWorldQuickStep, dWorldStep

struct SimConfig {
  double duration_s = 20.0;
  double dt_s = 0.02;               // physics step (validated against dt/4: fidelity command)
  // dWorldStep: QuickStep's iterative solution ranked designs differently from the exact one
  // (Spearman 0.90 against 0.96 on the fidelity terrains), and speed may not buy a ranking.
  Stepper stepper = Stepper::kAccurate;
  int quick_iterations = 20;
  double torque_scale = kTorqueScale;
  bool early_stops = true;
  // J is the mean of the episode and its mirror image (mirrored design on the mirrored terrain).
  // Contact-rich episodes are chaotic: the mirrored episode, which differs in contact order and
  // tripod phase, can end metres apart. Averaging the pair makes J exactly mirror-symmetric and
  // halves its variance (the authors averaged 3 environments per design).
  bool mirror_average = true;
  // And over starts shifted sideways by +-k * kStartSpacing_m, k = 1..start_pairs (0 pairs: one
  // start on the centre line). The default J is the pair alone (2 episodes): what every command
  // uses unless told otherwise (README, Simulation: the J).
  int start_pairs = 0;
  ControllerKind controller = ControllerKind::kTripod;  // what simulate(design, terrain, config) drives with
  // kLearned: policy_hash of the registered policy (controller.hpp), for the J identity; a
  // simulation refuses to run when they differ. Plain chars keep SimConfig trivially copyable.
  std::array<char, 9> policy_hash{};
};

// The --episodes N convention: 1 (one start), 2 (with the mirror image), 4 or 8 (and 1 or 2
// pairs of side-shifted starts).
inline void set_episodes(SimConfig& c, int episodes) {
  c.mirror_average = episodes >= 2;
  c.start_pairs = episodes / 4;
}

enum class StopReason : std::uint8_t {
  kTimeUp = 0,    // ran the full duration
  kFlipped,       // chassis z axis . up < 0.1
  kOffCourse,     // |y| > 2 m
  kStuck,         // moved < 0.02 m over 2 s
  kExploded,      // non-finite or absurd state: the score is set to 0
  kWorkerFailed,  // the evaluating process died or timed out (batch evaluator): score 0
};
const char* stop_reason_name(StopReason r);
inline bool is_failure(StopReason r) { return r == StopReason::kExploded || r == StopReason::kWorkerFailed; }

// No episode gets this far in J's 20 s (an explosion stops at 30 m/s): a J read from a file
// beyond it, or not finite, marks a damaged file.
inline constexpr double kMaxPlausibleJ_m = 1000.0;

struct EvalResult {
  double distance_m = 0;  // forward (x) displacement of the chassis; 0 on failure
  StopReason reason = StopReason::kTimeUp;
  float sim_time_s = 0;   // simulated time when the episode ended
  friend bool operator==(const EvalResult&, const EvalResult&) = default;
};

// The simulator's bodies and joints of a design at its build pose, read back from ODE: what the
// URDF of design_urdf (urdf.hpp) must equal. Positions relative to the chassis' centre, axes
// and inertias in the chassis' (= world) axes. Names as the URDF's: chassis, portN_upper,
// portN_lower (portN_leg when the knee is rigid), portN_wheel; joints portN_j1, _j2, _j3, _drive.
struct BodyDescription {
  std::string name;
  double mass_kg = 0;
  std::array<double, 3> com_m{};
  std::array<double, 6> inertia_kg_m2{};  // ixx ixy ixz iyy iyz izz about the centre of mass
};
struct JointDescription {
  std::string name, parent, child;       // bodies
  std::array<double, 3> anchor_m{}, axis{};
  bool limited = false;                   // revolute with stops, else continuous
  double lower_rad = 0, upper_rad = 0;    // URDF convention: the child turns by +q about axis
  double effort_Nm = 0, velocity_rad_s = 0, damping_Nms_rad = 0, friction_Nm = 0;
};
struct RobotDescription {
  std::vector<BodyDescription> bodies;
  std::vector<JointDescription> joints;
};
RobotDescription describe_robot(const Design& design);

// Call once per process before any simulation (idempotent).
void init_physics();

// What an episode looked like, for pictures (robogan-train render): the chassis' path at every
// step and, every snapshot_every_s, the robot's key points. Recording only reads the state after
// each step: an episode with a trace ends exactly as one without (tests/unit/simulation_test.cpp).
struct TracePoint {
  int port = 0;
  Module module = Module::kNone;
  enum Kind : std::uint8_t { kHip, kKnee, kFoot, kWheel } kind = kHip;
};
struct TraceSnapshot {
  double t_s = 0;
  std::array<double, 3> chassis_m{};
  std::array<double, 9> chassis_rotation{};  // row-major, body axes in the columns
  std::vector<std::array<double, 3>> points_m;  // as EpisodeTrace::points
};
struct EpisodeTrace {
  double snapshot_every_s = 1.0;
  std::vector<TracePoint> points;                 // what each snapshot's points_m are
  std::vector<std::array<double, 4>> path;        // t_s, x_m, y_m, z_m of the chassis, every step
  std::vector<TraceSnapshot> snapshots;           // at t = 0, every snapshot_every_s, and at the end
  EvalResult result;
};

// One physics step of an ODE world (dxWorld* is ODE's dWorldID). std::runtime_error when ODE
// cannot allocate the step's memory: ODE then leaves every body where it was while the
// controller's clock runs on, so a J read after it would be wrong with no sign of it (ulimit -v
// on a batch machine, strict overcommit).
void step_physics(dxWorld* world, double dt_s, Stepper stepper);

// One episode, J = forward displacement, whatever mirror_average says; recorded into *trace
// when given.
EvalResult simulate_episode(const Design& design, const Terrain& terrain, const SimConfig& config, Controller& controller,
                            EpisodeTrace* trace = nullptr);

// Deterministic: the same design, terrain and config give a bit-identical result in any
// process, in any order (ODE's global random state is reset at the start of each episode).
// Not thread-safe: use one process per concurrent evaluation (see evaluator.hpp).
EvalResult simulate(const Design& design, const Terrain& terrain, const SimConfig& config, Controller& controller);
EvalResult simulate(const Design& design, const Terrain& terrain, const SimConfig& config = {});

// The controller config names; std::runtime_error when it names a learned policy other than the
// registered one.
std::unique_ptr<Controller> make_controller(const SimConfig& config);
// Registers policy (controller.hpp) and makes config drive with it.
void use_learned_policy(SimConfig& config, std::shared_ptr<const ModularPolicy> policy);

}  // namespace robogan::sim
