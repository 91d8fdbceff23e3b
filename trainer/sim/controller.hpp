// What drives the joints. The simulator reads the robot's state each physics step, asks a
// Controller for targets and applies them with force-limited servos; a learned controller
// implements the same interface.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string_view>

#include "robogan/design.hpp"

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
  virtual void command(const RobotState& state, std::array<PortCommand, kPortCount>& out) = 0;
  // True when every command keeps the knees (J3) at their neutral pi/2: the simulator then
  // builds them rigid, which is cheaper and gives the same motion.
  virtual bool holds_knees_fixed() const { return false; }
};

// The paper's §V-D hand-crafted controller (FACTS §1): alternating tripod gait for legs
// (amplitude pi/12, period 1 s, corner legs splayed by pi/8), wheels driven forward, leg-wheels
// both. Tripod A = ports {0, 2, 4}, tripod B = {1, 3, 5}, half a period apart.
struct TripodGait {
  double amplitude_rad = 3.14159265358979323846 / 12;
  double period_s = 1.0;
  double base_offset_rad = 3.14159265358979323846 / 8;
  double wheel_rate_rad_s = 8.796;  // the X8-3 drive's top speed: 0.92 m/s on a 0.105 m wheel
  double ramp_s = 0.5;            // amplitudes ramp up from zero to avoid a jolt at t = 0
};

// Pure function of the gait, port, module and time: the whole controller.
PortCommand tripod_command(const TripodGait& gait, int port, Module module, double t_s);

class TripodController final : public Controller {
 public:
  explicit TripodController(TripodGait gait = {}) : gait_(gait) {}
  void reset(const Design& design) override { design_ = design; }
  void command(const RobotState& state, std::array<PortCommand, kPortCount>& out) override;
  bool holds_knees_fixed() const override { return true; }

 private:
  TripodGait gait_;
  Design design_;
};

// The controllers a simulation can run, by name (SimConfig::controller; the experiment suite's
// --controller, paper §V-D). A learned controller is one more entry here.
enum class ControllerKind : std::uint8_t { kTripod };
std::optional<ControllerKind> parse_controller(std::string_view name);
const char* controller_name(ControllerKind kind);
std::unique_ptr<Controller> make_controller(ControllerKind kind);

}  // namespace robogan::sim
