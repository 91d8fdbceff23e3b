#include "baselines/random_search.hpp"

namespace robogan::baselines {

std::vector<Design> random_designs(int n, Rng& rng) {
  std::vector<Design> out;
  for (int i = 0; i < n; ++i) out.push_back(design_from_index(static_cast<int>(rng.below(kDesignCount))));
  return out;
}

Design random_feasible_design(const ModuleLimits& limits, Rng& rng) {
  // At least 1 of 4096 designs qualifies, and the tightest limits (all zero) leave 1/4096:
  // rejection is then slow, so fall back to drawing port by port among allowed types.
  for (int tries = 0; tries < 256; ++tries) {
    const Design d = design_from_index(static_cast<int>(rng.below(kDesignCount)));
    if (satisfies(d, limits)) return d;
  }
  Design d{};
  std::array<int, kModuleTypeCount> used{};
  for (int p = 0; p < kPortCount; ++p) {
    int allowed[kModuleTypeCount], n = 0;
    for (int t = 0; t < kModuleTypeCount; ++t)
      if (t == 0 || used[static_cast<std::size_t>(t)] < limits.max[static_cast<std::size_t>(t)]) allowed[n++] = t;
    const int t = allowed[rng.below(static_cast<std::uint32_t>(n))];
    ++used[static_cast<std::size_t>(t)];
    d.ports[static_cast<std::size_t>(p)] = static_cast<Module>(t);
  }
  return d;
}

}  // namespace robogan::baselines
