// Training configuration: named presets, overridden by a JSON config file and by flags.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "gan/evolution.hpp"
#include "gan/networks.hpp"
#include "nn/adam.hpp"
#include "sim/j_identity.hpp"
#include "sim/simulation.hpp"

namespace robogan::gan {

struct TrainConfig {
  std::string preset = "default";
  std::uint64_t seed = 1;
  int iterations = 300;
  int terrains_per_iteration = 4;  // see networks.hpp: batch norm needs terrains mixed in a batch
  int designs_per_terrain = 16;    // EA population per terrain; batch = terrains x designs
  int bgan_samples = 20;           // M samples per z, as BGAN's reference code (METHOD.md)
  // D and G steps per iteration on its batch: simulation dominates the cost, so several network
  // updates per evaluated batch are almost free.
  int updates_per_iteration = 1;
  // Uniformly random designs that replace each terrain's weakest generated designs before
  // evolution (random immigrants): the generator's samples can collapse onto one family of
  // designs before evolution has seen a better one. 0 is the paper's method.
  int immigrants_per_terrain = 0;
  // Weight w of a reward term in the generator's loss: (1 - w) BGAN + w policy gradient on the
  // simulated J of the generated batch (gan/policy_gradient.hpp), which the batch has anyway.
  // 0 is the paper's method.
  double reward_weight = 0.0;
  EvolutionConfig evolution;
  nn::AdamConfig g_adam, d_adam;
  NetConfig net;
  // J during training: episodes 1, 2 (with the mirror image), 4 or 8; see the simulator.
  int episodes = sim::episodes_of(sim::SimConfig{});  // the one J, as eval and exhaustive use
  double duration_s = 20.0;
  double dt_s = 0.02;
  // The robots' controller during training (README, Learned controller): the tripod, or a
  // learned policy named by its file's hash; a run dir keeps the file itself as controller.rgc.
  // config.json holds both keys only for a learned one, so older runs read back unchanged.
  sim::ControllerKind controller = sim::ControllerKind::kTripod;
  std::string policy_hash;  // kLearned: 8 hex digits
  int checkpoint_every = 10;

  int batch() const { return terrains_per_iteration * designs_per_terrain; }
  sim::SimConfig sim_config() const;
};

// "default", "quick" or "paper" (the paper's method as written); nullopt for an unknown name.
std::optional<TrainConfig> preset_config(const std::string& name);
// Applies the keys of a JSON object over `config`. Unknown keys, wrong types and out-of-range
// values throw std::runtime_error naming `source` and the key.
void apply_config_json(const std::string& json_text, const std::string& source, TrainConfig& config);
std::string config_to_json(const TrainConfig& config);

// Training terrains have bit 63 of their seed set; evaluation terrains (seeds < 2^63, such as
// the 1001-1020 of the quality benchmark) are therefore never seen in training.
std::uint64_t training_terrain_seed(std::uint64_t run_seed, int iteration, int slot);

}  // namespace robogan::gan
