#include "j_identity.hpp"

#include <cstdio>

#include "controller.hpp"
#include "modular_policy.hpp"
#include "robogan/terrain.hpp"

namespace robogan::sim {

int episodes_of(const SimConfig& c) {
  const int starts = c.start_pairs > 0 ? 2 * c.start_pairs : 1;
  return starts * (c.mirror_average ? 2 : 1);
}

std::string j_identity(const SimConfig& c) {
  char line[240];
  // A learned controller is also named by its policy file's hash: tables of two policies never mix.
  std::string controller = std::string(controller_name(c.controller)) + " " + std::to_string(controller_version(c.controller));
  if (c.controller == ControllerKind::kLearned) {
    controller += std::string(" policy ") + c.policy_hash.data();
    // A policy that drives the knees runs on servo knees, whose physics has its own version: the
    // hash names the policy, not the simulator it was measured on. (A J of a policy other than the
    // registered one never runs: make_controller refuses it.)
    const auto policy = learned_policy();
    if (policy && policy->drives_knees() && learned_policy_hash() == c.policy_hash.data())
      controller += ", servo knees " + std::to_string(kServoKneeVersion);
  }
  std::snprintf(line, sizeof line, "terrain %d, robot %d, %s, %d episodes x %g s, dt %g s, %s%s", kTerrainVersion,
                kRobotModelVersion, controller.c_str(), episodes_of(c),
                c.duration_s, c.dt_s, c.stepper == Stepper::kQuick ? "quick" : "exact",
                c.early_stops ? "" : ", no early stops");
  return line;
}

bool mirror_symmetric(const std::string& identity) {
  int episodes = 0;
  const auto at = identity.find(" episodes x ");
  if (at == std::string::npos) return false;
  const auto start = identity.rfind(' ', at - 1);
  std::sscanf(identity.c_str() + (start == std::string::npos ? 0 : start + 1), "%d", &episodes);
  return episodes >= 2;
}

}  // namespace robogan::sim
