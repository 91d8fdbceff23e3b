// What a set of exhaustive tables says about the task: does the best design depend on the
// terrain? (README, Terrains.) Pure functions of J by design index.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "robogan/design.hpp"

namespace robogan::experiments {

// A design's module family: the type on most of its non-empty ports ("leg", "wheel",
// "legwheel"); "mixed" when two types tie for most, "none" for the empty chassis.
std::string module_family(const Design& d);

// E[best of k designs drawn uniformly with replacement] from a table of J by design index:
// exact, from the sorted table (no sampling).
double expected_best_of_random(std::span<const double> j_m, int k);

struct TerrainLandscape {
  int optimum_index = 0;       // design index of the best design
  double optimum_m = 0;
  double random_best_of_10_m = 0;
  int near_optimal = 0;        // designs within kNearOptimal_m (solution_metrics.hpp) of the optimum, the optimum included
};
TerrainLandscape terrain_landscape(std::span<const double> j_m);

struct LandscapeSummary {
  std::vector<TerrainLandscape> terrains;
  std::vector<std::pair<std::string, int>> family_histogram;  // of the optima, by family name
  int best_fixed_index = 0;          // the one design with the highest mean ratio to the optima
  double best_fixed_mean_ratio = 0;  // mean over terrains of max(J, 0) / optimum
  double random_best_of_10_mean_ratio = 0;
};
// tables[t] is J by design index on terrain t; optima are taken as at least 1e-9 m.
LandscapeSummary summarize_landscape(const std::vector<std::vector<double>>& tables);

}  // namespace robogan::experiments
