#include "experiments/person_rules.hpp"

#include <array>

namespace robogan::experiments {

Design fill_most_plentiful(const ModuleLimits& limits) {
  // Mirror pairs front (0, 3), back (2, 5), middle (1, 4): a symmetric robot as far as counts allow.
  constexpr std::array<int, kPortCount> kFillOrder{0, 3, 2, 5, 1, 4};
  constexpr std::array<Module, 3> kTieOrder{Module::kWheel, Module::kLegWheel, Module::kLeg};
  std::array<int, kModuleTypeCount> left = limits.max;
  Design d;  // all none
  int port = 0;
  while (port < kPortCount) {
    Module best = Module::kNone;
    for (Module m : kTieOrder)
      if (left[static_cast<int>(m)] > 0 && (best == Module::kNone || left[static_cast<int>(m)] > left[static_cast<int>(best)]))
        best = m;
    if (best == Module::kNone) break;
    for (; port < kPortCount && left[static_cast<int>(best)] > 0; ++port, --left[static_cast<int>(best)])
      d.ports[static_cast<std::size_t>(kFillOrder[static_cast<std::size_t>(port)])] = best;
  }
  return d;
}

Design drop_missing(const Design& unconstrained, const ModuleLimits& limits) {
  constexpr std::array<int, kPortCount> kDropOrder{5, 4, 3, 2, 1, 0};
  Design d = unconstrained;
  std::array<int, kModuleTypeCount> used = module_counts(d);
  for (int p : kDropOrder) {
    const int t = static_cast<int>(d.ports[static_cast<std::size_t>(p)]);
    if (t != 0 && used[t] > limits.max[t]) {
      --used[t];
      d.ports[static_cast<std::size_t>(p)] = Module::kNone;
    }
  }
  return d;
}

}  // namespace robogan::experiments
