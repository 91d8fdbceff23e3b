#include "gan/terrain_batch.hpp"

#include "gan/inventory.hpp"
#include "gan/train_config.hpp"

namespace robogan::gan {

TerrainBatch training_batch(std::uint64_t run_seed, int iteration, int terrains, int per_terrain, const NetConfig& net) {
  TerrainBatch b;
  b.maps.resize(kMapCells, terrains);
  for (int k = 0; k < terrains; ++k) {
    b.terrains.push_back(terrain_from_seed(training_terrain_seed(run_seed, iteration, k)));
    b.maps.col(k) = encoder_input(b.terrains.back(), net);
  }
  for (int i = 0; i < terrains * per_terrain; ++i) b.terrain_of.push_back(i / per_terrain);
  b.limits.resize(static_cast<std::size_t>(terrains));
  if (net.inventory_inputs > 0) {
    for (int k = 0; k < terrains; ++k) {
      Rng rng(mix_seed(training_terrain_seed(run_seed, iteration, k), 0x1417E));  // the inventory's own stream
      b.limits[static_cast<std::size_t>(k)] = draw_training_inventory(rng);
    }
    b.inventory = inventory_inputs(b.limits);
  } else {
    b.inventory.resize(0, terrains);
  }
  return b;
}

}  // namespace robogan::gan
