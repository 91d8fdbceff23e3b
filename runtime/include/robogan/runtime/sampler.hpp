// Design sampling from a loaded Model inside one caller-owned arena: no allocation at all.
//
//   Model model;              model.load(bytes, size);                  // checks everything
//   std::size_t n = model.arena_bytes(64);                              // ask, then provide
//   Sampler sampler;          sampler.init(model, arena, n, 64);        // arena 16-byte aligned
//   sampler.encode_terrain(heights_m, 50, 20);                          // once per terrain
//   sampler.query(options, designs, 5, &written);                       // any number of times
//
// With a performance head (schema version 3) a query instead ranks every design within the
// limits by the head's predicted J (its hidden layer's terrain part is also computed once per
// terrain, and each design adds its six port columns), and reports the generator's probability
// beside it. A head with a prior weight w ranks by predicted J + w * sum_p log Pbar_p(module),
// Pbar_p the generator's probability of port p's module averaged over the latent samples.
//
// A query draws `samples` latent vectors z ~ N(0, I) from its seed, runs the generator on all
// of them as one batch (the terrain part of the first layer, W_t t + b, is computed once by
// encode_terrain; an inventory-conditioned model's also sees the query's limits, as
// inventory_code), and turns each z's 6 x 4 logits into independent per-port distributions
// P(design | z) = prod_p P(port p's module | z). Candidates are then ranked by their estimated
// probability mass under the generator, mean_z P(design | z), and only designs within the
// module limits are returned.
//
// Determinism contract (the trainer's reference forward pass reproduces it): sample k's latent
// vector is z_k[i] = float(Rng(mix_seed(seed, 1)).normal() draw number k * latent_dim + i),
// random.hpp; the design draws use Rng(mix_seed(seed, 2)).
// C++17, built without exceptions and RTTI.
#pragma once

#include <cstddef>
#include <cstdint>

#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/runtime/arena_plan.hpp"
#include "robogan/runtime/model.hpp"
#include "robogan/runtime/status.hpp"

namespace robogan::runtime {

enum class ConstraintMode : std::uint8_t {
  // Per z: the most probable feasible design, exactly (dynamic programming over ports and
  // module counts), plus one draw from P(design | z, feasible) for variety.
  kExact,
  // The paper's way, kept for comparison: per z one draw from P(design | z); a draw that
  // breaks the limits is replaced by a uniformly random feasible design.
  kFilterFallback,
};

enum class Ranking : std::uint8_t {
  kModelDefault,  // by predicted J when the model has a performance head, else by probability
  kProbability,   // by the generator's probability mass (the paper's answer)
  kPredictedJ,    // by the performance head's predicted J over every design within the limits
};

struct QueryOptions {
  int samples = 64;  // latent samples K, 1..max_samples of init()
  ModuleLimits limits;
  ConstraintMode mode = ConstraintMode::kExact;
  Ranking ranking = Ranking::kModelDefault;
  std::uint64_t seed = 0;
  // Hedged answers, 0..kMaxHedge (module_limits.hpp): the last `hedge` of the answers are each the
  // best-ranked design that does without the module type the answers above it rely on most, so
  // a shortage of that type leaves a ready second choice; once every type is missing from some
  // answer, the remaining slots keep the ranking's own answers. With a head this costs a walk
  // over the designs without that type; without one, a second query.
  int hedge = 0;
};

struct RankedDesign {
  Design design;
  // Estimated P(design | terrain) under the generator: mean over the K latent samples.
  double probability = 0;
  // The same, renormalised over the designs within the limits.
  double probability_given_limits = 0;
  // Latent samples whose chosen design this is (the exact mode's per-z optimum, or the
  // filter mode's draw or fallback).
  int chosen_by_samples = 0;
  // The performance head's predicted J, m (0 when the answer is ranked by probability).
  float predicted_j_m = 0;
  // A hedged answer (QueryOptions::hedge): the module type it does without; else kNone.
  Module hedges = Module::kNone;
};

struct QueryStats {
  int samples = 0;
  int candidates = 0;         // distinct feasible designs ranked (by predicted J: every one within the limits)
  int fallbacks = 0;          // filter mode: draws replaced by a random feasible design
  double feasible_mass = 0;   // mean over z of P(design within limits | z)
  float prior_weight_m = 0;   // ranked by the head: the generator prior's weight, m per nat
};

class Sampler {
 public:
  // The arena must be 16-byte aligned, at least model.arena_bytes(max_samples) bytes, and
  // outlive the Sampler, as must the model and its buffer.
  Status init(const Model& model, void* arena, std::size_t arena_bytes, int max_samples);

  // heights_m: cells_x * cells_y heights, row-major iy * cells_x + ix (terrain.hpp).
  Status encode_terrain(const float* heights_m, int cells_x, int cells_y);

  // Writes up to `capacity` designs, most probable first, into out[0 .. *written).
  Status query(const QueryOptions& options, RankedDesign* out, int capacity, int* written, QueryStats* stats = nullptr);

  // Per-port probabilities P(type | z) for given latent vectors z[n][latent_dim] (n <= max
  // samples) of the encoded terrain, out[n][port][type] (an inventory-conditioned model asked
  // for `limits`). Overwrites the last query's samples.
  Status probabilities_for_latents(const float* z, int n, float* out, const ModuleLimits& limits = ModuleLimits{});

  // The last query's latent samples, for checks and diagnostics.
  int last_samples() const { return samples_; }
  float latent(int k, int i) const;
  const float* port_probabilities(int k) const;  // [port][type]
  Design chosen_design(int k) const;             // exact: most probable feasible; filter: the draw or fallback

  const Model* model() const { return model_; }

 private:
  void run_generator(int n, const ModuleLimits& limits);
  void run_trunk(const ConvLayer* convs, int count, const DenseLayer& dense, float* feature);
  int rank_by_head(const ModuleLimits& limits, int n, double feasible_mass, RankedDesign* out, int capacity, int* kept);
  double mass_within(const ModuleLimits& limits, int n);
  float* f32(std::size_t offset) const;

  const Model* model_ = nullptr;
  unsigned char* arena_ = nullptr;
  int max_samples_ = 0;
  bool encoded_ = false;
  int samples_ = 0;
  ArenaPlan plan_;
};

}  // namespace robogan::runtime
