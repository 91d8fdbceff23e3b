// The learned baselines of the paper's Table I, trained like RoboGAN: each iteration draws fresh
// training terrains (gan/terrain_batch.hpp), proposes designs, has them simulated, and updates its
// networks, until its budget of simulator evaluations (cache misses) is spent. Every random draw of
// iteration i comes from Rng(mix_seed(seed, i)), so a run resumed from its checkpoint repeats what
// the uninterrupted run does.
//
//   fit2form    a generator trained to maximise expected J by policy gradient (fit2form.hpp)
//   molgan      a conditional GAN on random designs plus a policy-gradient term (molgan.hpp)
//   q-learning  ports filled one by one, greedy on a learned value network (q_learning.hpp)
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gan/networks.hpp"
#include "gan/policy_gradient.hpp"
#include "gan/terrain_batch.hpp"
#include "nn/adam.hpp"
#include "nn/serialize.hpp"
#include "robogan/module_limits.hpp"
#include "sim/evaluator.hpp"

namespace robogan::baselines {

using gan::policy_gradient_dlogits;
using nn::Mat;

struct BaselineConfig {
  std::uint64_t seed = 1;
  long long budget_evaluations = 30000;  // the experiment suite gives every learned method RoboGAN's
  int terrains_per_iteration = 4;        // as RoboGAN's default preset
  int designs_per_terrain = 16;
  gan::NetConfig net;
  nn::AdamConfig adam{5e-4, 0.5, 0.999, 1e-8};
  double molgan_lambda = 0.5;  // MolGAN: weight of the adversarial loss; 1 - lambda on the reward term
  int bgan_samples = 20;       // MolGAN's adversarial term is RoboGAN's BGAN loss
  int q_minibatch = 64;        // Q-learning: finished designs per value update, from the replay buffer
  int q_updates = 16;          // value updates per iteration (4 before: README, Tuning, method by method)
  int q_replay = 2048;         // finished designs kept for replay
  double q_epsilon_end = 0.05;  // exploration decays linearly from 1 to this over the budget
  double q_query_epsilon = 0.2;  // exploration of the 2nd..kth proposal of a query
};

struct BaselineMetrics {
  int iteration = 0;            // 1-based count of finished iterations
  long long evaluations = 0;    // cumulative simulator evaluations
  double mean_j_m = 0, best_j_m = 0;  // of this iteration's proposals
  double loss = 0;
  double wall_s = 0;            // cumulative
  long long failures = 0;       // this iteration's evaluations that failed (scored 0), as RoboGAN's metrics
};
std::string baseline_metrics_csv_header();
std::string baseline_metrics_csv_row(const BaselineMetrics& m);

class LearnedBaseline {
 public:
  explicit LearnedBaseline(BaselineConfig config) : config_(std::move(config)) {}
  virtual ~LearnedBaseline() = default;
  LearnedBaseline(const LearnedBaseline&) = delete;
  LearnedBaseline& operator=(const LearnedBaseline&) = delete;

  virtual std::string_view name() const = 0;
  // The generator, for export to the runtime; nullptr for methods that are not one.
  virtual gan::Generator* generator() { return nullptr; }
  // Up to k distinct candidate designs for the terrain's height map (what the field runtime is
  // given), best guess first, all within the limits. Generators are queried through the runtime
  // instead (experiments/generator_proposer.hpp).
  virtual std::vector<Design> propose(const HeightMap& map, int k, std::uint64_t seed, const ModuleLimits& limits);

  // One iteration; its simulator evaluations are the cache's misses, as in RoboGAN's count.
  BaselineMetrics step(sim::CachedEvaluator& evaluator);
  bool finished() const { return evaluations_ >= config_.budget_evaluations; }
  int iteration() const { return iteration_; }
  long long evaluations() const { return evaluations_; }
  double wall_s() const { return wall_s_; }

  // Checkpoint: method name, seed, budget, the other settings, counters and the learnable state. load throws
  // std::runtime_error when the bytes are damaged or belong to another method or setting.
  std::string save() const;
  void load(std::string_view bytes);
  // CRC32 of the learnable state and counters (not the wall time): equal runs, equal digest.
  std::uint32_t state_digest() const;

 protected:
  struct StepResult {
    std::vector<double> j_m;  // the iteration's simulated proposals
    long long failures = 0;   // of them, evaluations that failed (scored 0)
    double loss = 0;
  };
  virtual StepResult train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) = 0;
  virtual void write_state(nn::ByteWriter& w) const = 0;
  virtual void read_state(nn::ByteReader& r) = 0;
  // Fraction of the budget spent, in [0, 1].
  double progress() const;

  BaselineConfig config_;

 private:
  int iteration_ = 0;
  long long evaluations_ = 0;
  double wall_s_ = 0;
};

// "fit2form", "molgan" or "q-learning"; nullptr for another name.
std::unique_ptr<LearnedBaseline> make_baseline(std::string_view name, const BaselineConfig& config);

// Networks initialised from Rng(mix_seed(config.seed, salt)).
gan::Generator seeded_generator(const BaselineConfig& config, std::uint64_t salt);
gan::Discriminator seeded_discriminator(const BaselineConfig& config, std::uint64_t salt);

// J of each design on its batch terrain (failures score 0; *failures counts them).
std::vector<double> simulate_batch(sim::Evaluator& evaluator, std::span<const Design> designs, const gan::TerrainBatch& batch,
                                   long long* failures);

}  // namespace robogan::baselines
