#include "gan/evolution.hpp"

#include <algorithm>
#include <numeric>

namespace robogan::gan {

int hamming(const Design& a, const Design& b) {
  int d = 0;
  for (int p = 0; p < kPortCount; ++p) d += a.ports[static_cast<std::size_t>(p)] != b.ports[static_cast<std::size_t>(p)];
  return d;
}

Design uniform_crossover(const Design& a, const Design& b, double p, Rng& rng) {
  Design c;
  for (std::size_t i = 0; i < c.ports.size(); ++i) c.ports[i] = rng.bernoulli(p) ? a.ports[i] : b.ports[i];
  return c;
}

void mutate(Design& d, double rate, Rng& rng) {
  for (auto& m : d.ports)
    if (rng.bernoulli(rate)) m = static_cast<Module>(rng.below(kModuleTypeCount));
}

void swap_module_type(Design& d, Rng& rng) {
  const Module from = d.ports[rng.below(kPortCount)];
  auto to = static_cast<Module>(rng.below(kModuleTypeCount - 1));
  if (to >= from) to = static_cast<Module>(static_cast<int>(to) + 1);  // any type but `from`
  for (auto& m : d.ports)
    if (m == from) m = to;
}

std::vector<int> rank_order(const std::vector<double>& fitness) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return fitness[static_cast<std::size_t>(a)] > fitness[static_cast<std::size_t>(b)];
  });
  return order;
}

namespace {

// Per-port mutation, then the type swap; no draw for the swap when its rate is 0, so the
// paper's method keeps its random stream.
void vary(Design& d, const EvolutionConfig& c, Rng& rng) {
  mutate(d, c.mutation_rate, rng);
  if (c.type_swap_rate > 0 && rng.bernoulli(c.type_swap_rate)) swap_module_type(d, rng);
}

// Rank roulette: the k-th best of n is drawn with weight n - k.
int rank_roulette(const std::vector<int>& order, Rng& rng) {
  const auto n = static_cast<std::uint32_t>(order.size());
  std::uint32_t ticket = rng.below(n * (n + 1) / 2);
  for (std::uint32_t k = 0; k < n; ++k) {
    if (ticket < n - k) return order[k];
    ticket -= n - k;
  }
  return order.back();
}

Offspring ga_offspring(const Population& parents, const EvolutionConfig& c, Rng& rng) {
  const std::vector<int> order = rank_order(parents.fitness);
  const std::size_t n = parents.designs.size();
  Offspring out;
  for (std::size_t k = n / 2; k < n; ++k) {
    const Design& a = parents.designs[static_cast<std::size_t>(rank_roulette(order, rng))];
    const Design& b = parents.designs[static_cast<std::size_t>(rank_roulette(order, rng))];
    Design child = uniform_crossover(a, b, c.crossover_p, rng);
    vary(child, c, rng);
    out.designs.push_back(child);
  }
  return out;
}

Offspring crowding_offspring(const Population& parents, const EvolutionConfig& c, Rng& rng) {
  const std::size_t n = parents.designs.size();
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (std::size_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[rng.below(static_cast<std::uint32_t>(i))]);
  Offspring out;
  for (std::size_t k = 0; k + 1 < n; k += 2) {
    const int i1 = perm[k], i2 = perm[k + 1];
    const Design& p1 = parents.designs[static_cast<std::size_t>(i1)];
    const Design& p2 = parents.designs[static_cast<std::size_t>(i2)];
    Design c1 = uniform_crossover(p1, p2, c.crossover_p, rng);
    Design c2 = uniform_crossover(p1, p2, c.crossover_p, rng);
    vary(c1, c, rng);
    vary(c2, c, rng);
    const bool straight = hamming(p1, c1) + hamming(p2, c2) <= hamming(p1, c2) + hamming(p2, c1);
    out.designs.push_back(c1);
    out.rival.push_back(straight ? i1 : i2);
    out.designs.push_back(c2);
    out.rival.push_back(straight ? i2 : i1);
  }
  return out;
}

}  // namespace

Offspring propose_offspring(const Population& parents, const EvolutionConfig& c, Rng& rng) {
  return c.crowding ? crowding_offspring(parents, c, rng) : ga_offspring(parents, c, rng);
}

Population select_survivors(const Population& parents, const Offspring& offspring,
                            const std::vector<double>& offspring_fitness, const EvolutionConfig& c) {
  Population next;
  if (c.crowding) {
    next = parents;
    for (std::size_t k = 0; k < offspring.designs.size(); ++k) {
      const auto r = static_cast<std::size_t>(offspring.rival[k]);
      if (offspring_fitness[k] > next.fitness[r]) {
        next.designs[r] = offspring.designs[k];
        next.fitness[r] = offspring_fitness[k];
      }
    }
    return next;
  }
  const std::vector<int> order = rank_order(parents.fitness);
  const std::size_t keep = parents.designs.size() - offspring.designs.size();
  for (std::size_t k = 0; k < keep; ++k) {
    next.designs.push_back(parents.designs[static_cast<std::size_t>(order[k])]);
    next.fitness.push_back(parents.fitness[static_cast<std::size_t>(order[k])]);
  }
  next.designs.insert(next.designs.end(), offspring.designs.begin(), offspring.designs.end());
  next.fitness.insert(next.fitness.end(), offspring_fitness.begin(), offspring_fitness.end());
  return next;
}

}  // namespace robogan::gan
