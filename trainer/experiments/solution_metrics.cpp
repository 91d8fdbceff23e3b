#include "experiments/solution_metrics.hpp"

#include <algorithm>
#include <numeric>

#include "baselines/random_search.hpp"
#include "gan/evolution.hpp"

namespace robogan::experiments {

int count_near_optimal(std::span<const double> j_m, double best_j_m, double within_m) {
  return static_cast<int>(std::count_if(j_m.begin(), j_m.end(), [&](double j) { return j >= best_j_m - within_m; }));
}

int distinct_solutions(std::span<const Design> designs, std::span<const double> j_m, double best_j_m, double epsilon_m,
                       int delta) {
  std::vector<std::size_t> order(designs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return j_m[a] > j_m[b]; });
  std::vector<std::size_t> seeds;
  std::vector<double> seed_j_m;
  for (std::size_t i : order) {
    const bool far = std::all_of(seeds.begin(), seeds.end(), [&](std::size_t s) { return gan::hamming(designs[i], designs[s]) >= delta; });
    if (far) seeds.push_back(i), seed_j_m.push_back(j_m[i]);
  }
  return count_near_optimal(seed_j_m, best_j_m, epsilon_m);
}

ModuleLimits random_emergency_limits(Rng& rng) {
  ModuleLimits limits;
  const auto type = static_cast<Module>(1 + rng.below(3));
  limits.set(type, static_cast<int>(rng.below(4)));
  return limits;
}

std::string limits_text(const ModuleLimits& limits) { return format_limits(limits, LimitsStyle::kArgument); }

std::vector<Design> filter_or_fallback(std::span<const Design> candidates, const ModuleLimits& limits, Rng& rng) {
  std::vector<Design> kept;
  for (const Design& d : candidates)
    if (satisfies(d, limits)) kept.push_back(d);
  if (kept.empty()) kept.push_back(baselines::random_feasible_design(limits, rng));
  return kept;
}

}  // namespace robogan::experiments
