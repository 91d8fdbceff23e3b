// Self-guided data creation (paper §IV-C): the generator's batch for one terrain is an EA
// population; n generations of a classical GA or of a deterministic-crowding GA turn it into the
// "real" data. Each generation is split into propose (needs the parents' fitness) and select
// (needs the offspring's), so the trainer can evaluate every terrain's offspring in one batch.
//
// Classical GA (as the paper's first author's code, METHOD.md): keep the top 50 %; children from rank-roulette parents, uniform
// crossover (each port from either parent with p = 0.5), per-port mutation with rate 0.1 to a
// uniformly drawn module type.
// Deterministic crowding (Mahfoud): random pairs; two children per pair by the same crossover and
// mutation; each child is matched with the parent it is closer to (min of d11 + d22 and
// d12 + d21, Hamming distance over ports) and replaces it only when strictly fitter.
//
// Type swap (ours, off in the paper's method): with probability type_swap_rate a child then has
// every port of one module type it holds changed to another type, keeping the port pattern.
// Per-port mutation walks one port at a time, and one foreign module in an otherwise uniform
// design was often much worse than either on terrain version 1, where this default was chosen
// (J of bbbbbb 13.7 m, of wbbbbb 3.5 m on its terrain 1001), so the GA alone rarely crossed from
// one module family to another.
#pragma once

#include <vector>

#include "robogan/design.hpp"
#include "robogan/random.hpp"

namespace robogan::gan {

struct EvolutionConfig {
  bool crowding = false;
  double crossover_p = 0.5;
  double mutation_rate = 0.1;
  int generations = 1;
  double type_swap_rate = 0.0;
};

struct Population {
  std::vector<Design> designs;
  std::vector<double> fitness;  // J, m; same order
};

struct Offspring {
  std::vector<Design> designs;
  // Crowding: the parent each child competes with. GA: unused.
  std::vector<int> rival;
};

int hamming(const Design& a, const Design& b);
Design uniform_crossover(const Design& a, const Design& b, double p, Rng& rng);
void mutate(Design& d, double rate, Rng& rng);
// Every port holding a type drawn from those in d changes to a different drawn type.
void swap_module_type(Design& d, Rng& rng);

// Parents' indices, best first (ties by index, so the order is a function of the values).
std::vector<int> rank_order(const std::vector<double>& fitness);

Offspring propose_offspring(const Population& parents, const EvolutionConfig& config, Rng& rng);
Population select_survivors(const Population& parents, const Offspring& offspring,
                            const std::vector<double>& offspring_fitness, const EvolutionConfig& config);

}  // namespace robogan::gan
