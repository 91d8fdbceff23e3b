// Live module counts as the constraints of a design request (robogan::ModuleLimits): the one
// place where robogan_can meets the design types of shared/.
#pragma once

#include "robogan/can/tracker.hpp"
#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"

namespace robogan::can {

static_assert(static_cast<int>(ModuleType::kLeg) == static_cast<int>(Module::kLeg) &&
              static_cast<int>(ModuleType::kWheel) == static_cast<int>(Module::kWheel) &&
              static_cast<int>(ModuleType::kLegWheel) == static_cast<int>(Module::kLegWheel) &&
              kTypeCount == kModuleTypeCount);

inline Module to_module(ModuleType t) { return static_cast<Module>(t); }

// At most as many modules of each type as are available (a design has six ports at most).
inline ModuleLimits to_module_limits(const TypeCounts& available) {
  ModuleLimits limits;
  for (int t = 1; t < kTypeCount; ++t)
    limits.set(static_cast<Module>(t), available[t] < ModuleLimits::kUnlimited ? available[t] : ModuleLimits::kUnlimited);
  return limits;
}

}  // namespace robogan::can
