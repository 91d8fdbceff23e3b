// The objective must depend on the terrain, or there is nothing for a generator to learn.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "robogan/random.hpp"
#include "sim/evaluator.hpp"

namespace robogan::sim {

TEST(Landscape, BestDesignChangesFromFlatToRough) {
  // 20 terrains of the training distribution; a candidate set of the 64 left/right-symmetric
  // designs plus 36 others drawn at random (the full 4096 is the exhaustive command's job).
  std::vector<int> candidates;
  for (int left = 0; left < 64; ++left) {
    Design d = design_from_index(left * 64);
    for (int p = 0; p < 3; ++p) d.ports[static_cast<std::size_t>(p + 3)] = d.ports[static_cast<std::size_t>(p)];
    candidates.push_back(design_index(d));
  }
  Rng rng(42);
  while (candidates.size() < 100) {
    const int i = static_cast<int>(rng.below(kDesignCount));
    if (std::find(candidates.begin(), candidates.end(), i) == candidates.end()) candidates.push_back(i);
  }
  std::vector<Terrain> terrains;
  for (std::uint64_t s = 100; s < 120; ++s) terrains.push_back(terrain_from_seed(s));
  std::vector<EvalJob> jobs;
  for (const Terrain& t : terrains) {
    for (int i : candidates) jobs.push_back({design_from_index(i), &t});
  }
  const auto res = ProcessPoolEvaluator({}, 0).evaluate(jobs);

  std::set<int> optima;  // mirror images counted once
  std::size_t flattest = 0, roughest = 0;
  std::vector<int> best(terrains.size());
  for (std::size_t k = 0; k < terrains.size(); ++k) {
    std::size_t arg = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const EvalResult& r = res[k * candidates.size() + i];
      EXPECT_FALSE(is_failure(r.reason));
      if (r.distance_m > res[k * candidates.size() + arg].distance_m) arg = i;
      if (candidates[i] == 0) {
        EXPECT_NEAR(r.distance_m, 0.0, 0.05);  // the empty design
      }
    }
    best[k] = candidates[arg];
    std::printf("terrain seed %llu  max height %.3f m  spacing %.2f m  best %s  %.2f m\n",
                static_cast<unsigned long long>(terrains[k].params.seed), terrains[k].params.max_height_m,
                terrains[k].params.min_spacing_m, to_string(design_from_index(best[k])).c_str(),
                res[k * candidates.size() + arg].distance_m);
    optima.insert(canonical_mirror_index(design_from_index(candidates[arg])));
    if (terrains[k].params.max_height_m < terrains[flattest].params.max_height_m) flattest = k;
    if (terrains[k].params.max_height_m > terrains[roughest].params.max_height_m) roughest = k;
  }
  EXPECT_GE(optima.size(), 3u);
  EXPECT_NE(canonical_mirror_index(design_from_index(best[flattest])),
            canonical_mirror_index(design_from_index(best[roughest])))
      << "flat and roughest share the optimum " << to_string(design_from_index(best[flattest]));
}

}  // namespace robogan::sim
