#include "experiments/landscape.hpp"

#include <algorithm>
#include <cmath>

#include "experiments/solution_metrics.hpp"

namespace robogan::experiments {

std::string module_family(const Design& d) {
  const auto count = module_counts(d);
  const auto most = std::max_element(count.begin() + 1, count.end());  // index 0 is "none"
  if (*most == 0) return "none";
  if (std::count(count.begin() + 1, count.end(), *most) > 1) return "mixed";
  return module_name(static_cast<Module>(most - count.begin()));
}

double expected_best_of_random(std::span<const double> j_m, int k) {
  std::vector<double> sorted(j_m.begin(), j_m.end());
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(sorted.size());
  double e = 0;
  // P(best of k is the i-th smallest) = (i/n)^k - ((i-1)/n)^k.
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double p = std::pow((static_cast<double>(i) + 1) / n, k) - std::pow(static_cast<double>(i) / n, k);
    e += p * sorted[i];
  }
  return e;
}

TerrainLandscape terrain_landscape(std::span<const double> j_m) {
  TerrainLandscape t;
  t.optimum_index = static_cast<int>(std::max_element(j_m.begin(), j_m.end()) - j_m.begin());
  t.optimum_m = j_m[static_cast<std::size_t>(t.optimum_index)];
  t.random_best_of_10_m = expected_best_of_random(j_m, 10);
  t.near_optimal = count_near_optimal(j_m, t.optimum_m);
  return t;
}

LandscapeSummary summarize_landscape(const std::vector<std::vector<double>>& tables) {
  LandscapeSummary s;
  if (tables.empty()) return s;
  const std::size_t designs = tables.front().size();
  std::vector<double> ratio_sum(designs, 0.0);
  for (const auto& table : tables) {
    const TerrainLandscape t = terrain_landscape(table);
    s.terrains.push_back(t);
    const double opt = std::max(t.optimum_m, 1e-9);
    for (std::size_t i = 0; i < designs; ++i) ratio_sum[i] += std::max(table[i], 0.0) / opt;
    s.random_best_of_10_mean_ratio += std::max(t.random_best_of_10_m, 0.0) / opt;
    const std::string family = module_family(design_from_index(t.optimum_index));
    auto it = std::find_if(s.family_histogram.begin(), s.family_histogram.end(), [&](const auto& e) { return e.first == family; });
    if (it == s.family_histogram.end()) s.family_histogram.emplace_back(family, 1);
    else ++it->second;
  }
  const double n = static_cast<double>(tables.size());
  s.best_fixed_index = static_cast<int>(std::max_element(ratio_sum.begin(), ratio_sum.end()) - ratio_sum.begin());
  s.best_fixed_mean_ratio = ratio_sum[static_cast<std::size_t>(s.best_fixed_index)] / n;
  s.random_best_of_10_mean_ratio /= n;
  std::sort(s.family_histogram.begin(), s.family_histogram.end());
  return s;
}

}  // namespace robogan::experiments
