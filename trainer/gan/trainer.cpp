#include "gan/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <set>
#include <stdexcept>

#include "gan/adversarial_updates.hpp"
#include "gan/inventory.hpp"
#include "gan/policy_gradient.hpp"
#include "gan/terrain_batch.hpp"
#include "nn/port_softmax.hpp"
#include "robogan/model_format.hpp"
#include "robogan/terrain.hpp"
#include "sim/j_identity.hpp"

namespace robogan::gan {

std::string metrics_csv_header() {
  return "iteration,evaluations,cache_hits,failures,generated_mean_j_m,generated_best_j_m,evolved_mean_j_m,"
         "evolved_best_j_m,d_loss,g_loss,ess,distinct_per_terrain,wall_s\n";
}

std::string metrics_csv_row(const IterationMetrics& m) {
  char line[512];
  std::snprintf(line, sizeof line, "%d,%lld,%lld,%lld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.3f,%.2f\n", m.iteration,
                m.evaluations, m.cache_hits, m.failures, m.generated_mean_j_m, m.generated_best_j_m, m.evolved_mean_j_m,
                m.evolved_best_j_m, m.d_loss, m.g_loss, m.ess, m.distinct_per_terrain, m.wall_s);
  return line;
}

Scored score(sim::Evaluator& evaluator, std::span<const Design> designs, std::span<const int> terrain_of,
             std::span<const Terrain> terrains) {
  std::vector<sim::EvalJob> jobs;
  jobs.reserve(designs.size());
  for (std::size_t i = 0; i < designs.size(); ++i) jobs.push_back({designs[i], &terrains[static_cast<std::size_t>(terrain_of[i])]});
  const auto results = evaluator.evaluate(jobs);
  // An explosion is the design's own (J 0); a failed worker measured nothing, and a 0 for it
  // would enter the data the generator learns from.
  if (const auto failure = sim::worker_failure(jobs, results)) throw sim::WorkerFailure(*failure);
  Scored s;
  for (const sim::EvalResult& r : results) {
    s.j_m.push_back(sim::is_failure(r.reason) ? 0.0 : r.distance_m);
    s.failures += sim::is_failure(r.reason);
  }
  return s;
}

namespace {
Generator make_generator(const TrainConfig& c) {
  Rng rng(mix_seed(c.seed, 0xC0FFEE01));
  return Generator(c.net, rng);
}
Discriminator make_discriminator(const TrainConfig& c) {
  Rng rng(mix_seed(c.seed, 0xC0FFEE02));
  return Discriminator(c.net, rng);
}
}  // namespace

Trainer::Trainer(TrainConfig config)
    : config_(std::move(config)),
      g_(make_generator(config_)),
      d_(make_discriminator(config_)),
      g_opt_(g_.params(), config_.g_adam),
      d_opt_(d_.params(), config_.d_adam) {}

void Trainer::run(sim::CachedEvaluator& evaluator, const std::atomic<bool>& stop,
                  const std::function<void(const IterationMetrics&)>& on_iteration) {
  while (!finished() && !stop.load()) {
    const IterationMetrics m = step(evaluator);
    if (on_iteration) on_iteration(m);
  }
}

IterationMetrics Trainer::step(sim::CachedEvaluator& evaluator) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t hits0 = evaluator.hits(), misses0 = evaluator.misses();
  Rng rng(mix_seed(config_.seed, static_cast<std::uint64_t>(iteration_) + 1));
  const int n_terrains = config_.terrains_per_iteration, per = config_.designs_per_terrain, batch = config_.batch();

  const TerrainBatch tb = training_batch(config_.seed, iteration_, n_terrains, per, config_.net);
  const std::vector<Terrain>& terrains = tb.terrains;
  const Mat& maps = tb.maps;
  const std::vector<int>& terrain_of = tb.terrain_of;
  // score() through the evaluation sink, with each terrain's seed.
  const auto score_and_log = [&](std::span<const Design> designs, std::span<const int> on) {
    Scored s = score(evaluator, designs, on, terrains);
    if (sink_)
      for (std::size_t i = 0; i < designs.size(); ++i)
        sink_({training_terrain_seed(config_.seed, iteration_, on[i]), designs[i], s.j_m[i]});
    return s;
  };

  // Generate. Under a terrain's inventory, evolution starts from the generated designs repaired
  // to it and stays within it; the generated designs themselves, feasible or not, are the fake
  // data, so the discriminator learns the limits and the generator learns to keep them.
  const Mat& inventory = tb.inventory;
  const auto limits_of = [&](int k) -> const ModuleLimits& { return tb.limits[static_cast<std::size_t>(k)]; };
  const GeneratedBatch gen = generate_batch(g_, maps, inventory, terrain_of, rng);
  const Mat& logits = gen.logits;
  const Mat& probs = gen.probs;
  const std::vector<Design>& generated = gen.designs;
  std::vector<Design> feasible;
  for (int i = 0; i < batch; ++i)
    feasible.push_back(repair_to_limits(generated[static_cast<std::size_t>(i)], limits_of(i / per), rng));
  Scored scored = score_and_log(feasible, terrain_of);
  long long failures = scored.failures;

  // Evolve each terrain's population; offspring of all terrains are evaluated in one batch.
  std::vector<Population> pops(static_cast<std::size_t>(n_terrains));
  for (int i = 0; i < batch; ++i) {
    auto& p = pops[static_cast<std::size_t>(i / per)];
    p.designs.push_back(feasible[static_cast<std::size_t>(i)]);
    p.fitness.push_back(scored.j_m[static_cast<std::size_t>(i)]);
  }
  if (const int n_imm = config_.immigrants_per_terrain; n_imm > 0) {
    std::vector<Design> imm;
    std::vector<int> imm_terrain;
    for (int k = 0; k < n_terrains; ++k)
      for (int j = 0; j < n_imm; ++j) {
        imm.push_back(repair_to_limits(design_from_index(static_cast<int>(rng.below(kDesignCount))), limits_of(k), rng));
        imm_terrain.push_back(k);
      }
    const Scored is = score_and_log(imm, imm_terrain);
    failures += is.failures;
    for (int k = 0; k < n_terrains; ++k) {
      Population& p = pops[static_cast<std::size_t>(k)];
      std::vector<std::size_t> order(p.designs.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.fitness[a] < p.fitness[b]; });
      for (int j = 0; j < n_imm; ++j) {
        const std::size_t at = static_cast<std::size_t>(k * n_imm + j);
        p.designs[order[static_cast<std::size_t>(j)]] = imm[at];
        p.fitness[order[static_cast<std::size_t>(j)]] = is.j_m[at];
      }
    }
  }
  for (int g = 0; g < config_.evolution.generations; ++g) {
    std::vector<Offspring> kids;
    std::vector<Design> all;
    std::vector<int> all_terrain;
    for (int k = 0; k < n_terrains; ++k) {
      kids.push_back(propose_offspring(pops[static_cast<std::size_t>(k)], config_.evolution, rng));
      for (Design& d : kids.back().designs) {
        d = repair_to_limits(d, limits_of(k), rng);
        all.push_back(d);
        all_terrain.push_back(k);
      }
    }
    const Scored ks = score_and_log(all, all_terrain);
    failures += ks.failures;
    std::size_t at = 0;
    for (int k = 0; k < n_terrains; ++k) {
      const std::size_t n = kids[static_cast<std::size_t>(k)].designs.size();
      const std::vector<double> fit(ks.j_m.begin() + static_cast<std::ptrdiff_t>(at), ks.j_m.begin() + static_cast<std::ptrdiff_t>(at + n));
      pops[static_cast<std::size_t>(k)] = select_survivors(pops[static_cast<std::size_t>(k)], kids[static_cast<std::size_t>(k)], fit, config_.evolution);
      at += n;
    }
  }
  std::vector<Design> evolved;
  std::vector<double> evolved_j;
  for (const auto& p : pops) {
    evolved.insert(evolved.end(), p.designs.begin(), p.designs.end());
    evolved_j.insert(evolved_j.end(), p.fitness.begin(), p.fitness.end());
  }

  // Discriminator steps: evolved designs are real, generated ones fake. Generator steps: M
  // samples per z from the current generator, weighted by the updated discriminator; the first
  // step uses the batch's own z and logits.
  BceLoss bce;
  BganGeneratorLoss gl;
  Mat g_logits = logits, g_probs = probs;
  for (int u = 0; u < config_.updates_per_iteration; ++u) {
    bce = discriminator_step(d_, d_opt_, maps, inventory, terrain_of, evolved, generated);
    if (u > 0) {
      g_logits = g_.forward(maps, inventory, terrain_of, latent_batch(config_.net.feature_dim, batch, rng), /*training=*/true);
      g_probs = nn::port_softmax(g_logits);
    }
    gl = bgan_generator_gradient(d_, maps, inventory, terrain_of, g_logits, g_probs, config_.bgan_samples, rng);
    if (const double w = config_.reward_weight; w > 0 && u == 0)  // the batch's own designs and J
      gl.dlogits = (1 - w) * gl.dlogits + w * policy_gradient_dlogits(probs, generated, scored.j_m, terrain_of);
    g_.backward(gl.dlogits);
    g_opt_.step();
  }

  ++iteration_;
  IterationMetrics m;
  m.iteration = iteration_;
  m.evaluations = static_cast<long long>(evaluator.misses() - misses0);
  m.cache_hits = static_cast<long long>(evaluator.hits() - hits0);
  m.failures = failures;
  auto mean_best = [](const std::vector<double>& v, double& mean, double& best) {
    mean = 0;
    best = v.empty() ? 0 : v[0];
    for (double x : v) { mean += x; best = std::max(best, x); }
    mean /= static_cast<double>(v.size());
  };
  mean_best(scored.j_m, m.generated_mean_j_m, m.generated_best_j_m);
  mean_best(evolved_j, m.evolved_mean_j_m, m.evolved_best_j_m);
  m.d_loss = bce.loss;
  m.g_loss = gl.loss;
  m.ess = gl.mean_ess;
  for (int k = 0; k < n_terrains; ++k) {
    std::set<int> distinct;
    for (int i = k * per; i < (k + 1) * per; ++i) distinct.insert(design_index(generated[static_cast<std::size_t>(i)]));
    m.distinct_per_terrain += static_cast<double>(distinct.size()) / n_terrains;
  }
  total_evaluations_ += m.evaluations;
  total_hits_ += m.cache_hits;
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.wall_s = wall_s_;
  last_mean_j_ = m.generated_mean_j_m;
  return m;
}

// ---- checkpoint ----
namespace {
constexpr char kCheckpointMagic[] = "RGCK";
// Version 2 records the J identity after the configuration; version 1 predates terrain version 2.
constexpr std::uint32_t kCheckpointVersion = 2;
}  // namespace

void Trainer::write_state(nn::ByteWriter& w) const {
  auto& self = const_cast<Trainer&>(*this);  // write_gan_state only reads the networks
  gan::write_gan_state(w, self.g_, self.d_, g_opt_, d_opt_);
  w.i64(iteration_);
}

void Trainer::read_state(nn::ByteReader& r) {
  gan::read_gan_state(r, g_, d_, g_opt_, d_opt_);
  iteration_ = static_cast<int>(r.i64());
}

std::string Trainer::save_checkpoint() const {
  nn::ByteWriter w;
  w.str(config_to_json(config_));
  w.str(sim::j_identity(config_.sim_config()));
  w.i64(total_evaluations_);
  w.i64(total_hits_);
  w.f64(wall_s_);
  w.f64(last_mean_j_);
  write_state(w);
  return nn::wrap_container(kCheckpointMagic, kCheckpointVersion, w.bytes());
}

namespace {

// A checkpoint's container opened and its configuration read, the reader left after it.
nn::ByteReader open_checkpoint(std::string_view bytes, TrainConfig& config) {
  std::uint32_t version = 0;
  nn::ByteReader r(nn::unwrap_container(bytes, kCheckpointMagic, kCheckpointVersion, &version));
  if (version < kCheckpointVersion)
    throw nn::SerializeError("trained against J of terrain version 1 (checkpoint format " + std::to_string(version) +
                             "); this build's terrains are version " + std::to_string(kTerrainVersion));
  apply_config_json(r.str(), "the configuration inside it", config);
  return r;
}

}  // namespace

TrainConfig Trainer::checkpoint_config(std::string_view bytes) {
  TrainConfig config;
  open_checkpoint(bytes, config);
  return config;
}

std::unique_ptr<Trainer> Trainer::load_checkpoint(std::string_view bytes) {
  TrainConfig config;
  nn::ByteReader r = open_checkpoint(bytes, config);
  const std::string trained_on = r.str();
  const std::string here = sim::j_identity(config.sim_config());
  if (trained_on != here)
    throw nn::SerializeError("trained against J \"" + trained_on + "\"; this build's J is \"" + here + "\"");
  auto t = std::make_unique<Trainer>(config);
  t->total_evaluations_ = r.i64();
  t->total_hits_ = r.i64();
  t->wall_s_ = r.f64();
  t->last_mean_j_ = r.f64();
  t->read_state(r);
  if (!r.at_end()) throw nn::SerializeError("unexpected bytes after the training state");
  if (t->iteration_ < 0 || t->iteration_ > config.iterations) throw nn::SerializeError("iteration count out of range");
  return t;
}

std::uint32_t Trainer::state_digest() const {
  nn::ByteWriter w;
  write_state(w);
  return crc32(reinterpret_cast<const std::uint8_t*>(w.bytes().data()), w.bytes().size());
}

}  // namespace robogan::gan
