// What a trained generator proposes for a terrain, by the trainer's reference (un-folded,
// inference-mode) forward pass: designs drawn from it, and designs ranked by probability mass
// P(design | T) = E_z P(design | z, T), estimated over seeded latent samples and computed
// exactly over all 4096 designs for each z (ports are independent given z).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "gan/networks.hpp"
#include "robogan/module_limits.hpp"

namespace robogan::gan {

// The inventory-conditioned generator is asked for `limits` (the paper's ignores them; neither
// filters: a design's mass is the generator's, feasible or not).
//
// Per-port probabilities (24 x n) for the latent vectors z, inference mode.
Mat generator_probabilities(Generator& g, const Terrain& terrain, const Mat& z, const ModuleLimits& limits = {});

struct DesignMass {
  std::array<double, kDesignCount> mass{};  // by design index, sums to 1
};
DesignMass design_mass(Generator& g, const Terrain& terrain, int latent_samples, std::uint64_t seed,
                       const ModuleLimits& limits = {});
// The k designs of largest mass, largest first (ties by index).
std::vector<Design> top_designs(const DesignMass& m, int k);
// The quality figure on one terrain: the best J among the k designs of largest mass over the
// terrain's optimum, J taken from its exhaustive table (J by design index).
double best_of_top_ratio(const DesignMass& m, int k, const std::vector<double>& table);
// n designs, one per latent sample, each drawn from its per-port softmax.
std::vector<Design> sample_designs(Generator& g, const Terrain& terrain, int n, std::uint64_t seed,
                                   const ModuleLimits& limits = {});

}  // namespace robogan::gan
