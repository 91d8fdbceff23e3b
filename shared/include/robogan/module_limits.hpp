// Emergency module-inventory limits: at most max[type] modules of each type on a design.
// Used by the runtime's constrained sampler, by the CAN inventory tracker (live counts become
// limits) and by the trainer's experiments. C++17; all header-only and allocation-free except
// format_limits (shared/src/module_limits.cpp, robogan_shared), which the field runtime never calls.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "robogan/design.hpp"

namespace robogan {

struct ModuleLimits {
  static constexpr int kUnlimited = kPortCount;
  // Indexed by Module; max[kNone] is always kUnlimited (empty ports are never short).
  std::array<int, kModuleTypeCount> max{kUnlimited, kUnlimited, kUnlimited, kUnlimited};

  int limit(Module m) const { return max[static_cast<int>(m)]; }
  void set(Module m, int count) { max[static_cast<int>(m)] = count; }
  bool unlimited() const {
    for (int v : max)
      if (v < kUnlimited) return false;
    return true;
  }
  // Only the empty chassis is within them: nothing a team can build and drive.
  bool none_left() const {
    for (int t = 1; t < kModuleTypeCount; ++t)
      if (max[t] > 0) return false;
    return true;
  }
};

inline bool satisfies(const Design& d, const ModuleLimits& limits) {
  std::array<int, kModuleTypeCount> used{};
  for (Module m : d.ports) ++used[static_cast<int>(m)];
  for (int t = 1; t < kModuleTypeCount; ++t)
    if (used[t] > limits.max[t]) return false;
  return true;
}

enum class LimitsParseError : std::uint8_t { kOk, kSyntax, kUnknownModule, kBadCount, kNoneNotLimitable, kRepeated };

// What is wrong, for an error message that also quotes the offending item.
inline const char* limits_error_reason(LimitsParseError e) {
  switch (e) {
    case LimitsParseError::kOk: return "no error";
    case LimitsParseError::kSyntax: return "expected TYPE=COUNT items separated by commas, e.g. leg=2,wheel=4,legwheel=0";
    case LimitsParseError::kUnknownModule: return "unknown module type (types: leg, wheel, legwheel)";
    case LimitsParseError::kBadCount: return "count must be a whole number of modules (6 or more: no limit)";
    case LimitsParseError::kNoneNotLimitable: return "empty ports (none) cannot be limited";
    case LimitsParseError::kRepeated: return "this module type is limited twice";
  }
  return "cannot parse";
}

// Parses "leg=2,wheel=4,legwheel=0" (types: leg, wheel, legwheel; types not named stay
// unlimited; a type named twice is an error). A count is the modules on hand: 6 or more is no
// limit on a six-port design, as a CAN inventory of 8 legs is (can/limits.hpp). On error,
// `where` is the offending item of the text.
inline LimitsParseError parse_module_limits(std::string_view text, ModuleLimits* out, std::string_view* where) {
  ModuleLimits limits;
  bool named[kModuleTypeCount] = {};
  bool more = !text.empty();  // an item follows: at the start, and after every comma
  while (more) {
    const std::size_t comma = text.find(',');
    const std::string_view item = text.substr(0, comma);
    more = comma != std::string_view::npos;
    text = more ? text.substr(comma + 1) : std::string_view();
    if (where) *where = item;
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0 || eq + 1 == item.size()) return LimitsParseError::kSyntax;
    const std::string_view name = item.substr(0, eq);
    const std::string_view count = item.substr(eq + 1);
    Module m;
    if (name == "leg") m = Module::kLeg;
    else if (name == "wheel") m = Module::kWheel;
    else if (name == "legwheel") m = Module::kLegWheel;
    else if (name == "none") return LimitsParseError::kNoneNotLimitable;
    else return LimitsParseError::kUnknownModule;
    int value = 0;
    if (count.size() > 9) return LimitsParseError::kBadCount;  // more digits than any box holds
    for (char c : count) {
      if (c < '0' || c > '9') return LimitsParseError::kBadCount;
      value = value * 10 + (c - '0');
    }
    if (value > kPortCount) value = kPortCount;
    if (named[static_cast<int>(m)]) return LimitsParseError::kRepeated;
    named[static_cast<int>(m)] = true;
    limits.set(m, value);
  }
  *out = limits;
  return LimitsParseError::kOk;
}

// The text forms of limits; types in the order leg, wheel, legwheel.
enum class LimitsStyle : std::uint8_t {
  kArgument,  // "leg=2,wheel=4": what parse_module_limits() reads; unlimited types left out, "" if all are
  kCounts,    // "leg=4,wheel=2,legwheel=6": every type, unlimited as its count 6 (modules on hand)
  kProse,     // "leg <= 2, wheel <= 4": unlimited types left out, "none" if all are
};
std::string format_limits(const ModuleLimits& limits, LimitsStyle style);

}  // namespace robogan

namespace robogan {

// The inventory as an inventory-conditioned generator's input (the model file's inventory_dim):
// for leg, wheel and legwheel in that order, min(limit, 6) / 6, so every module available is
// (1, 1, 1) and a type that ran out is 0.
inline constexpr int kInventoryInputs = kModuleTypeCount - 1;
inline void inventory_code(const ModuleLimits& limits, float out[kInventoryInputs]) {
  for (int t = 1; t < kModuleTypeCount; ++t)
    out[t - 1] = static_cast<float>(limits.max[t] < kPortCount ? limits.max[t] : kPortCount) / kPortCount;
}

}  // namespace robogan
