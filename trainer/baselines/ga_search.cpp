#include "baselines/ga_search.hpp"

#include <set>

#include "baselines/random_search.hpp"
#include "gan/trainer.hpp"

namespace robogan::baselines {

GaSearchResult ga_search(const Terrain& terrain, const GaSearchConfig& config, sim::Evaluator& evaluator, Rng& rng) {
  GaSearchResult r;
  std::set<int> seen;
  auto j_of = [&](const std::vector<Design>& designs) {
    const std::vector<int> zero(designs.size(), 0);
    r.evaluations += static_cast<long long>(designs.size());
    for (const Design& d : designs) r.distinct_evaluations += seen.insert(design_index(d)).second;
    return gan::score(evaluator, designs, zero, {&terrain, 1}).j_m;
  };
  gan::Population pop;
  pop.designs = random_designs(config.population, rng);
  pop.fitness = j_of(pop.designs);
  for (int it = 0; it < config.iterations; ++it) {
    const gan::Offspring kids = gan::propose_offspring(pop, config.evolution, rng);
    pop = gan::select_survivors(pop, kids, j_of(kids.designs), config.evolution);
  }
  r.final_population = std::move(pop);
  return r;
}

}  // namespace robogan::baselines
