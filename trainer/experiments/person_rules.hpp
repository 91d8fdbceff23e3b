// Two answers a person could give without robogan when modules run short, the yardsticks of the
// inventory-conditioned model (`robogan-train quality --limits`):
//   fill_most_plentiful: every port from the most plentiful type on hand (ties: wheel, then
//                        leg-wheel, then leg), then the next, in mirror pairs front, back, middle;
//   drop_missing:        the unconstrained answer with the modules not on hand taken off
//                        (right side first, back to front), leaving those ports empty.
#pragma once

#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"

namespace robogan::experiments {

Design fill_most_plentiful(const ModuleLimits& limits);
Design drop_missing(const Design& unconstrained, const ModuleLimits& limits);

}  // namespace robogan::experiments
