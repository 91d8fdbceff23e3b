// The RoboGAN training loop (paper §IV) and its checkpoint.
//
// One iteration: draw terrains_per_iteration terrains; sample designs_per_terrain designs per
// terrain from the generator; evolve each terrain's designs for `generations` EA generations
// (the evolved population is the real data); then updates_per_iteration rounds of one discriminator
// step (BCE, evolved vs generated) and one generator step (BGAN). Every random draw of iteration i comes from Rng(mix_seed(seed, i)),
// so a run resumed from a checkpoint repeats exactly what the uninterrupted run does.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "gan/head_samples.hpp"
#include "gan/networks.hpp"
#include "gan/train_config.hpp"
#include "nn/adam.hpp"
#include "nn/serialize.hpp"
#include "sim/evaluator.hpp"

namespace robogan::gan {

struct IterationMetrics {
  int iteration = 0;             // 1-based count of finished iterations
  long long evaluations = 0;     // simulator runs this iteration
  long long cache_hits = 0;
  long long failures = 0;        // evaluations that failed (scored 0)
  double generated_mean_j_m = 0, generated_best_j_m = 0;
  double evolved_mean_j_m = 0, evolved_best_j_m = 0;
  double d_loss = 0, g_loss = 0, ess = 0;
  double distinct_per_terrain = 0;  // distinct generated designs per terrain population
  double wall_s = 0;                // cumulative, over all sessions of the run
};

std::string metrics_csv_header();
std::string metrics_csv_row(const IterationMetrics& m);

class Trainer {
 public:
  explicit Trainer(TrainConfig config);
  // The optimisers point into the networks: a Trainer stays where it was built.
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // Runs iterations until config.iterations are done or `stop` becomes true (checked between
  // iterations; an iteration in progress is finished first). on_iteration is called after each.
  void run(sim::CachedEvaluator& evaluator, const std::atomic<bool>& stop,
           const std::function<void(const IterationMetrics&)>& on_iteration);
  IterationMetrics step(sim::CachedEvaluator& evaluator);
  // Called with every design an iteration scores (simulated or from the cache) and its J on the
  // training terrain (seed) it was scored on: the run's own evaluations, which a performance head
  // can learn from without a simulation more. Not part of the checkpoint.
  void set_evaluation_sink(std::function<void(const HeadSample&)> sink) { sink_ = std::move(sink); }

  // Checkpoint: the whole state (config, counters, both networks with batch-norm statistics,
  // both optimisers). load throws std::runtime_error naming nothing; callers add the file.
  std::string save_checkpoint() const;
  static std::unique_ptr<Trainer> load_checkpoint(std::string_view bytes);
  // The configuration a checkpoint was trained with, its J not checked: what a caller needs to
  // load the run's policy first (a knee policy's J names its servo knees only once loaded).
  static TrainConfig checkpoint_config(std::string_view bytes);
  // CRC32 of the learnable state (parameters, statistics, optimiser): equal runs, equal digest.
  std::uint32_t state_digest() const;

  const TrainConfig& config() const { return config_; }
  int iteration() const { return iteration_; }
  bool finished() const { return iteration_ >= config_.iterations; }
  long long total_evaluations() const { return total_evaluations_; }
  long long total_cache_hits() const { return total_hits_; }
  double wall_s() const { return wall_s_; }
  double last_generated_mean_j() const { return last_mean_j_; }
  Generator& generator() { return g_; }

 private:
  void write_state(nn::ByteWriter& w) const;
  void read_state(nn::ByteReader& r);

  TrainConfig config_;
  Generator g_;
  Discriminator d_;
  nn::Adam g_opt_, d_opt_;
  int iteration_ = 0;
  long long total_evaluations_ = 0, total_hits_ = 0;
  double wall_s_ = 0, last_mean_j_ = 0;
  std::function<void(const HeadSample&)> sink_;
};

// J of each design on its terrain through the evaluator (failures score 0).
struct Scored {
  std::vector<double> j_m;
  long long failures = 0;
};
Scored score(sim::Evaluator& evaluator, std::span<const Design> designs, std::span<const int> terrain_of,
             std::span<const Terrain> terrains);

}  // namespace robogan::gan
