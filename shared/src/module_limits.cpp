#include "robogan/module_limits.hpp"

namespace robogan {

std::string format_limits(const ModuleLimits& limits, LimitsStyle style) {
  const bool prose = style == LimitsStyle::kProse;
  std::string s;
  for (Module m : {Module::kLeg, Module::kWheel, Module::kLegWheel}) {
    if (style != LimitsStyle::kCounts && limits.limit(m) >= ModuleLimits::kUnlimited) continue;
    if (!s.empty()) s += prose ? ", " : ",";
    s += std::string(module_name(m)) + (prose ? " <= " : "=") + std::to_string(limits.limit(m));
  }
  return prose && s.empty() ? "none" : s;
}

}  // namespace robogan
