// The quality figure of a trained generator on unseen terrains: its top designs by probability
// mass against random designs, its sampled designs against the untrained generator's, and, with
// exhaustive tables, against each terrain's optimum. `robogan-train quality` prints it; train's
// validation keeps the checkpoint of the best ratio.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "experiments/solution_metrics.hpp"
#include "gan/trainer.hpp"

namespace robogan::experiments {

struct QualitySettings {
  int top = 10;            // distinct designs proposed per terrain, by probability mass
  int samples = 64;        // latent samples of the mass
  int sampled = 32;        // designs sampled per terrain for the mean-J comparison
  std::uint64_t seed = 1;  // of the latent samples and the random designs
  double near_m = kNearOptimal_m;
};

// The ratio on one terrain: best J among the top designs over the optimum (table: J by design index).
double quality_ratio(gan::Generator& g, const Terrain& terrain, std::uint64_t terrain_seed, const std::vector<double>& table,
                     const QualitySettings& s = {});

// Under limits, by the trainer's reference pass: the best J among the `top` most probable designs
// within the limits over the best design within them (table: J by design index).
double emergency_ratio(gan::Generator& g, const Terrain& terrain, std::uint64_t terrain_seed, const std::vector<double>& table,
                       const ModuleLimits& limits, int top = 5, const QualitySettings& s = {});

// Train's model selection score on validation terrains: the mean quality ratio; for an
// inventory-conditioned generator, the mean of that and of the emergency ratio over four limited
// inventories per terrain (one of each kind, drawn from the terrain seed), so the checkpoint
// kept is the one that answers well with and without limits.
double validation_score(gan::Generator& g, std::span<const Terrain> terrains, std::span<const std::uint64_t> seeds,
                        const std::vector<std::vector<double>>& tables);

// Per terrain and mean figures as JSON (the command's --json output, less run_dir). With a
// ground_truth directory each terrain's table is read (or computed with `evaluator` and written
// there) and put in front of the simulator, so no design is simulated twice. progress(done,
// total) after each terrain.
nlohmann::json quality(gan::Trainer& trainer, std::span<const std::uint64_t> terrain_seeds, const std::string& ground_truth,
                       sim::CachedEvaluator& evaluator, const QualitySettings& s,
                       const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace robogan::experiments
