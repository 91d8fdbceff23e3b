// A modular robot design: one chassis with six ports, each carrying one module type.
//
// Port order (forward is +x, left is +y; seen from above):
//
//            front (+x)
//         0 /‾‾‾‾‾‾\ 3
//          |        |
//        1 | chassis| 4
//          |        |
//         2 \______/ 5
//            back
//   left (+y)        right (-y)
//
// Ports 0-2 are the left side front to back, ports 3-5 the right side front to back, so the
// left/right mirror of port i is port (i + 3) mod 6.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace robogan {

enum class Module : std::uint8_t { kNone = 0, kLeg = 1, kWheel = 2, kLegWheel = 3 };

inline constexpr int kPortCount = 6;
inline constexpr int kModuleTypeCount = 4;
inline constexpr int kDesignCount = 4096;  // kModuleTypeCount ^ kPortCount

struct Design {
  std::array<Module, kPortCount> ports{};
  // Spelled out (not `= default`) so that the C++17 runtime can include this header.
  friend bool operator==(const Design& a, const Design& b) { return a.ports == b.ports; }
  friend bool operator!=(const Design& a, const Design& b) { return !(a == b); }
};

// Letter of a module in the text form: n, l, w, b (b = leg-wheel, "both").
char module_letter(Module m);
// Human name: none, leg, wheel, legwheel.
const char* module_name(Module m);

// Parses six letters of n, l, w, b. On failure returns nullopt and, when `error` is given,
// a one-line message such as: design "lwq": expected 6 letters from n, l, w, b
std::optional<Design> parse_design(std::string_view text, std::string* error = nullptr);
std::string to_string(const Design& d);

// Dense index in [0, 4096): port 0 is the most significant base-4 digit. Inline: the runtime's
// sampler uses them and links nothing of shared/.
inline int design_index(const Design& d) {
  int index = 0;
  for (Module m : d.ports) index = index * kModuleTypeCount + static_cast<int>(m);
  return index;
}
inline Design design_from_index(int index) {
  Design d;
  for (int i = kPortCount - 1; i >= 0; --i) {
    d.ports[static_cast<std::size_t>(i)] = static_cast<Module>(index % kModuleTypeCount);
    index /= kModuleTypeCount;
  }
  return d;
}

// Left/right mirror image: swaps port i with port (i + 3) mod 6.
Design mirror(const Design& d);
// The smaller index of a design and its mirror: one representative per mirror pair.
int canonical_mirror_index(const Design& d);

// Module counts by type, indexed by Module.
std::array<int, kModuleTypeCount> module_counts(const Design& d);

// The validity rule of the authors' simulator: at most two empty ports and none on
// the corner ports 0, 2, 3, 5. Off by default everywhere; callers opt in.
bool satisfies_corner_rule(const Design& d);

}  // namespace robogan
