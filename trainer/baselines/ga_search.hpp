// Evolutionary search from scratch on one terrain (paper §V-C, Table II): the classical GA of
// trainer/gan/METHOD.md (GA-20, GA-50) or deterministic crowding (GA-crowding), started from uniform random
// designs, for `iterations` generations. The same operators the trainer's data creation uses.
#pragma once

#include "gan/evolution.hpp"
#include "sim/evaluator.hpp"

namespace robogan::baselines {

struct GaSearchConfig {
  int population = 50;
  int iterations = 50;
  gan::EvolutionConfig evolution;  // crowding flag, crossover and mutation rates
};

struct GaSearchResult {
  gan::Population final_population;  // J of each, m
  long long evaluations = 0;           // designs sent to the evaluator
  long long distinct_evaluations = 0;  // different designs among them: what a memoising search simulates
};

GaSearchResult ga_search(const Terrain& terrain, const GaSearchConfig& config, sim::Evaluator& evaluator, Rng& rng);

}  // namespace robogan::baselines
