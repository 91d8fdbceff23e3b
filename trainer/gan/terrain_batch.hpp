// One training batch's terrains: fresh training terrains (bit 63 set, train_config.hpp) for an
// iteration, their height maps as network input columns, and which terrain each sample is on;
// for an inventory-conditioned network also an inventory per terrain, drawn from training's
// distribution (inventory.hpp). Shared by the RoboGAN trainer and the learned baselines, so all
// train on the same terrains.
#pragma once

#include <cstdint>
#include <vector>

#include "gan/networks.hpp"
#include "robogan/module_limits.hpp"

namespace robogan::gan {

struct TerrainBatch {
  std::vector<Terrain> terrains;
  Mat maps;                     // kMapCells x terrains
  std::vector<int> terrain_of;  // per sample: terrains[terrain_of[i]]; samples grouped by terrain
  std::vector<ModuleLimits> limits;  // per terrain; unlimited for the paper's networks
  Mat inventory;                     // net.inventory_inputs x terrains (0 rows for the paper's)
};

TerrainBatch training_batch(std::uint64_t run_seed, int iteration, int terrains, int per_terrain, const NetConfig& net);

}  // namespace robogan::gan
