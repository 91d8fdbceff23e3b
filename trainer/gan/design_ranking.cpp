#include "gan/design_ranking.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "gan/inventory.hpp"
#include "nn/port_softmax.hpp"

namespace robogan::gan {

Mat generator_probabilities(Generator& g, const Terrain& terrain, const Mat& z, const ModuleLimits& limits) {
  const Mat maps = encoder_input(terrain, g.config);
  const Mat inventory = g.config.inventory_inputs > 0 ? inventory_inputs(std::span(&limits, 1)) : Mat(0, 1);
  const std::vector<int> terrain_of(static_cast<std::size_t>(z.cols()), 0);
  return nn::port_softmax(g.forward(maps, inventory, terrain_of, z, /*training=*/false));
}

DesignMass design_mass(Generator& g, const Terrain& terrain, int latent_samples, std::uint64_t seed,
                       const ModuleLimits& limits) {
  Rng rng(seed);
  const Mat probs = generator_probabilities(g, terrain, latent_batch(g.config.feature_dim, latent_samples, rng), limits);
  DesignMass out;
  for (Eigen::Index s = 0; s < probs.cols(); ++s)
    for (int i = 0; i < kDesignCount; ++i) {
      const Design d = design_from_index(i);
      double p = 1.0;
      for (int port = 0; port < kPortCount; ++port) p *= probs(port * kModuleTypeCount + static_cast<int>(d.ports[static_cast<std::size_t>(port)]), s);
      out.mass[static_cast<std::size_t>(i)] += p / static_cast<double>(probs.cols());
    }
  return out;
}

std::vector<Design> top_designs(const DesignMass& m, int k) {
  std::vector<int> order(kDesignCount);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return m.mass[static_cast<std::size_t>(a)] > m.mass[static_cast<std::size_t>(b)]; });
  std::vector<Design> out;
  for (int i = 0; i < k && i < kDesignCount; ++i) out.push_back(design_from_index(order[static_cast<std::size_t>(i)]));
  return out;
}

double best_of_top_ratio(const DesignMass& m, int k, const std::vector<double>& table) {
  const double opt = *std::max_element(table.begin(), table.end());
  double best = -std::numeric_limits<double>::infinity();
  for (const Design& d : top_designs(m, k)) best = std::max(best, table[static_cast<std::size_t>(design_index(d))]);
  return opt > 0 ? best / opt : 1.0;
}

std::vector<Design> sample_designs(Generator& g, const Terrain& terrain, int n, std::uint64_t seed,
                                   const ModuleLimits& limits) {
  Rng rng(seed);
  const Mat probs = generator_probabilities(g, terrain, latent_batch(g.config.feature_dim, n, rng), limits);
  std::vector<Design> out;
  for (Eigen::Index s = 0; s < probs.cols(); ++s) out.push_back(nn::sample_design(probs, s, rng));
  return out;
}

}  // namespace robogan::gan
