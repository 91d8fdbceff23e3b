// The paper's §V-A metrics on a method's candidate designs, as small pure functions.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/random.hpp"

namespace robogan::experiments {

// Near-optimal: J within this of the best (the paper's epsilon: the accuracy level of the CEC 2013
// niching benchmark's how_many_goptima).
inline constexpr double kNearOptimal_m = 0.5;

// Designs among j_m (J of distinct designs, e.g. a terrain's exhaustive table) with
// J >= best_j_m - within_m: the one count of near-optimal designs.
int count_near_optimal(std::span<const double> j_m, double best_j_m, double within_m = kNearOptimal_m);

// Distinct solutions (the CEC 2013 niching benchmark's how_many_goptima): candidates sorted best
// first; a candidate becomes a seed when its Hamming distance to every seed so far is at least
// delta; the count is of near-optimal seeds. With best_j_m the set's own best this is the paper's
// figure; with a terrain's optimum it counts the near-optimal designs found.
int distinct_solutions(std::span<const Design> designs, std::span<const double> j_m, double best_j_m,
                       double epsilon_m = kNearOptimal_m, int delta = 1);

// Random emergency constraints (paper §V-A): one module type, drawn uniformly from leg, wheel and
// leg-wheel, limited to a count drawn uniformly from 0..3; the other types stay unlimited.
ModuleLimits random_emergency_limits(Rng& rng);
std::string limits_text(const ModuleLimits& limits);  // "leg=2"; "" when unlimited

// The paper's emergency protocol for a candidate set: the candidates within the limits; when none
// is, one uniformly random design within them (random_feasible_design).
std::vector<Design> filter_or_fallback(std::span<const Design> candidates, const ModuleLimits& limits, Rng& rng);

}  // namespace robogan::experiments
