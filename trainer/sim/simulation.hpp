// One episode of one design on one terrain in its own ODE world: J = forward displacement.
#pragma once

#include <cstdint>
#include <string>

#include "controller.hpp"
#include "robot_model.hpp"
#include "robogan/design.hpp"
#include "robogan/terrain.hpp"

namespace robogan::sim {

enum class Stepper : std::uint8_t { kQuick = 0, kAccurate = 1 };  // dWorldQuickStep, dWorldStep

struct SimConfig {
  double duration_s = 20.0;
  double dt_s = 0.02;               // physics step (validated against dt/4: fidelity command)
  // dWorldStep: QuickStep's iterative solution ranked designs differently from the exact one
  // (Spearman 0.90 against 0.96 on the fidelity terrains), and speed may not buy a ranking.
  Stepper stepper = Stepper::kAccurate;
  int quick_iterations = 20;
  double servo_gain_1_s = 12.0;     // joint velocity target = gain * position error
  double torque_scale = kTorqueScale;
  bool early_stops = true;
  // J is the mean of the episode and its mirror image (mirrored design on the mirrored terrain).
  // Contact-rich episodes are chaotic: the mirrored episode, which differs in contact order and
  // tripod phase, can end metres apart. Averaging the pair makes J exactly mirror-symmetric and
  // halves its variance (the authors averaged 3 environments per design).
  bool mirror_average = true;
  // And over starts shifted sideways by +-k * start_spacing_m, k = 1..start_pairs (0 pairs: one
  // start on the centre line). The default J is the pair alone (2 episodes): what every command
  // uses unless told otherwise (README, Simulation: the J).
  int start_pairs = 0;
  double start_spacing_m = 0.05;
  ControllerKind controller = ControllerKind::kTripod;  // what simulate(design, terrain, config) drives with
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

struct EvalResult {
  double distance_m = 0;  // forward (x) displacement of the chassis; 0 on failure
  StopReason reason = StopReason::kTimeUp;
  float sim_time_s = 0;   // simulated time when the episode ended
  friend bool operator==(const EvalResult&, const EvalResult&) = default;
};

// Call once per process before any simulation (idempotent).
void init_physics();

// One episode, J = forward displacement, whatever mirror_average says.
EvalResult simulate_episode(const Design& design, const Terrain& terrain, const SimConfig& config, Controller& controller);

// Deterministic: the same design, terrain and config give a bit-identical result in any
// process, in any order (ODE's global random state is reset at the start of each episode).
// Not thread-safe: use one process per concurrent evaluation (see evaluator.hpp).
EvalResult simulate(const Design& design, const Terrain& terrain, const SimConfig& config, Controller& controller);
EvalResult simulate(const Design& design, const Terrain& terrain, const SimConfig& config = {});

}  // namespace robogan::sim
