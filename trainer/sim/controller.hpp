// What drives the joints. The simulator reads the robot's state each physics step, asks a
// Controller for targets and applies them with force-limited servos; a learned controller
// implements the same interface.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "robogan/design.hpp"
#include "robogan/terrain.hpp"
#include "robot_model.hpp"

namespace robogan::sim {

struct PortState {
  Module module = Module::kNone;
  std::array<double, 3> q_rad{};     // leg joints J1..J3 in the module convention (robot_model.hpp)
  std::array<double, 3> qd_rad_s{};
  double wheel_rate_rad_s = 0;       // drive joint rate, + rolls forward
};

struct RobotState {
  double t_s = 0;
  std::array<double, 3> chassis_pos_m{};
  double chassis_yaw_rad = 0;        // heading about +z, 0 = along +x
  double chassis_roll_rad = 0, chassis_pitch_rad = 0;  // Z-Y-X Euler angles with the yaw; + pitch = nose down
  std::array<double, 3> chassis_omega_body_rad_s{};    // angular velocity in the chassis' axes
  std::array<PortState, kPortCount> ports{};
};

struct PortCommand {
  std::array<double, 3> q_target_rad{};  // leg joints J1..J3 position targets
  double wheel_rate_rad_s = 0;           // drive joint velocity target, + forward
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once before an episode, and for each port's command before the first step.
  virtual void reset(const Design& design) = 0;
  // Called before reset with the terrain of the episode (for controllers that look ahead).
  virtual void set_terrain(const Terrain& /*terrain*/) {}
  virtual void command(const RobotState& state, std::array<PortCommand, kPortCount>& out) = 0;
  // True when every command keeps the knees (J3) at their neutral pi/2: the simulator then
  // builds them rigid, which is cheaper and gives the same motion.
  virtual bool holds_knees_fixed() const { return false; }
};

// The paper's §V-D hand-crafted controller: an alternating tripod for legs, wheels driven
// forward, leg-wheels both. Tripod A = ports {0, 2, 4}, tripod B = {1, 3, 5}, half a period apart.
// Unlike the authors' pi/12 sine (a 7-cm foot lift), the swing raises J2 towards 0.55 rad and the
// stance holds it below level so the chassis rides higher: legs step onto blocks that stop a
// 0.105-m wheel (README, Terrains, has the figures). Slower swings that reach the full lift
// walked worse over random block fields than this quick one (a probe over period, sweep, lift).
struct TripodGait {
  double period_s = 1.2;
  double swing_fraction = 0.35;      // of the period, per leg; the tripods' swings alternate
  double sweep_rad = 0.6;          // J1 amplitude about the leg's base direction
  double base_offset_rad = kPi / 8;  // corner legs splayed
  double lift_rad = 0.55;         // J2 at the top of the swing
  double stance_rad = -0.2;         // J2 while the foot carries the chassis (- lowers the foot)
  double wheel_rate_rad_s = kWheelDrive.speed_rad_s;  // the X8-3's top speed: 0.92 m/s on a 0.105 m wheel
  double ramp_s = 0.5;              // amplitudes ramp up from zero to avoid a jolt at t = 0
  // Steering back to the centre line (as the authors' learned policy is asked to): the turn
  // command slows one side's wheels and shortens its strides. Without it a robot keeps whatever
  // heading its first steps or first block gave it, and J measures that luck.
  double heading_gain_1_rad = 3.0;  // turn per rad of heading error
  double lateral_gain_rad_m = 0.5;  // heading error per m off the centre line
  double max_turn = 0.5;            // at most half the speed or stride taken from one side
  // Leg-wheels roll, and step only as far as rolling stalls: stepping at full amplitude below
  // zero forward speed, not at all from stall_speed_m_s up (the chassis' speed, filtered).
  double stall_speed_m_s = 0.4;
  double speed_filter_s = 0.5;
};

// The turn command in [-max_turn, max_turn], + turns left (slows the left side).
double steering_turn(const TripodGait& gait, double yaw_rad, double y_m);

// How much leg-wheels step, in [0, 1], at a forward speed.
double stall_amount(const TripodGait& gait, double forward_speed_m_s);

// The tripod's clock at a port, in periods since t = 0: tripod A (ports 0, 2, 4) starts its swing
// at 0, tripod B (1, 3, 5) half a period later. The gait and the learned policy's clock input.
inline double tripod_clock_cycles(const TripodGait& gait, int port, double t_s) {
  return t_s / gait.period_s + (port % 2 == 0 ? 0.0 : 0.5);
}

// Pure function of the gait, port, module, time, turn command and stall amount: the whole
// controller but for the two feedbacks above.
PortCommand tripod_command(const TripodGait& gait, int port, Module module, double t_s, double turn = 0.0,
                           double stall = 1.0);

class TripodController final : public Controller {
 public:
  explicit TripodController(TripodGait gait = {}) : gait_(gait) {}
  void reset(const Design& design) override {
    design_ = design;
    last_x_m_ = last_t_s_ = speed_m_s_ = 0;
  }
  void command(const RobotState& state, std::array<PortCommand, kPortCount>& out) override;
  bool holds_knees_fixed() const override { return true; }
  // The chassis' forward speed, low-pass filtered, as of the last command.
  double forward_speed_m_s() const { return speed_m_s_; }

 private:
  TripodGait gait_;
  Design design_;
  double last_x_m_ = 0, last_t_s_ = 0, speed_m_s_ = 0;  // forward speed, low-pass filtered
};

// The controllers a simulation can run, by name (SimConfig::controller; --controller on every
// simulating command, paper §V-D): the tripod, and the learned modular policy
// (learned_controller.hpp) of the policy file registered in this process.
enum class ControllerKind : std::uint8_t { kTripod, kLearned };
std::optional<ControllerKind> parse_controller(std::string_view name);
const char* controller_name(ControllerKind kind);
// Bumped whenever a controller's behaviour changes (j_identity.hpp). Tripod version 2: the
// climbing swing, steering, leg-wheels that walk when rolling stalls. Learned version 1: the
// network of modular_policy.hpp on the tripod prior; which policy, the J identity names by hash.
int controller_version(ControllerKind kind);

class ModularPolicy;
// The learned policy of this process: what ControllerKind::kLearned drives with. Forked workers
// inherit it; MPI ranks receive it with each evaluate() call's context.
void set_learned_policy(std::shared_ptr<const ModularPolicy> policy);
std::shared_ptr<const ModularPolicy> learned_policy();
const std::string& learned_policy_hash();  // its policy_hash, "" when none
// std::runtime_error when kind is kLearned and no policy is registered.
std::unique_ptr<Controller> make_controller(ControllerKind kind);

}  // namespace robogan::sim
