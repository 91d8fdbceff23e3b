#include "gan/terrain_batch.hpp"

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
  return b;
}

}  // namespace robogan::gan
