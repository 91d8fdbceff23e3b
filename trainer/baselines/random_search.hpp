// Random sampling (paper §V-C): each port's module type drawn uniformly, i.e. a uniform design.
#pragma once

#include <vector>

#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/random.hpp"

namespace robogan::baselines {

std::vector<Design> random_designs(int n, Rng& rng);
// A random design within the limits: uniform by rejection, and after 256 rejected draws (tight
// limits) drawn port by port among the types still allowed, which is no longer uniform. The
// paper's fallback when a method proposes nothing that satisfies an emergency constraint.
Design random_feasible_design(const ModuleLimits& limits, Rng& rng);

}  // namespace robogan::baselines
