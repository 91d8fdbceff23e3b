#include "baselines/learned_baseline.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

#include "baselines/fit2form.hpp"
#include "baselines/molgan.hpp"
#include "baselines/q_learning.hpp"
#include "gan/trainer.hpp"
#include "nn/port_softmax.hpp"
#include "robogan/model_format.hpp"

namespace robogan::baselines {

// failures last: a resumed run from before the column keeps its rows (read_training_metrics).
std::string baseline_metrics_csv_header() { return "iteration,evaluations,mean_j_m,best_j_m,loss,wall_s,failures\n"; }

std::string baseline_metrics_csv_row(const BaselineMetrics& m) {
  char line[256];
  std::snprintf(line, sizeof line, "%d,%lld,%.6f,%.6f,%.6f,%.2f,%lld\n", m.iteration, m.evaluations, m.mean_j_m, m.best_j_m,
                m.loss, m.wall_s, m.failures);
  return line;
}

std::vector<Design> LearnedBaseline::propose(const HeightMap&, int, std::uint64_t, const ModuleLimits&) {
  throw std::logic_error(std::string(name()) + " is a generator: query it through the runtime");
}

double LearnedBaseline::progress() const {
  return std::min(1.0, static_cast<double>(evaluations_) / static_cast<double>(std::max(1LL, config_.budget_evaluations)));
}

BaselineMetrics LearnedBaseline::step(sim::CachedEvaluator& evaluator) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t misses0 = evaluator.misses();
  Rng rng(mix_seed(config_.seed, static_cast<std::uint64_t>(iteration_) + 1));
  const gan::TerrainBatch batch =
      gan::training_batch(config_.seed, iteration_, config_.terrains_per_iteration, config_.designs_per_terrain, config_.net);
  const StepResult r = train_step(batch, evaluator, rng);
  ++iteration_;
  evaluations_ += static_cast<long long>(evaluator.misses() - misses0);
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BaselineMetrics m;
  m.iteration = iteration_;
  m.evaluations = evaluations_;
  m.loss = r.loss;
  m.wall_s = wall_s_;
  m.failures = r.failures;
  for (double j : r.j_m) {
    m.mean_j_m += j / static_cast<double>(r.j_m.size());
    m.best_j_m = std::max(m.best_j_m, j);
  }
  return m;
}

namespace {
constexpr char kMagic[] = "RGBL";
constexpr std::uint32_t kVersion = 2;  // 2: the settings are recorded

// Every setting besides seed and budget, as "key=value" lines: a checkpoint resumes only under
// the settings it was made with, as RoboGAN's config.json check does for its runs.
std::string settings_text(const BaselineConfig& c) {
  char text[1024];
  std::snprintf(text, sizeof text,
                "terrains_per_iteration=%d\ndesigns_per_terrain=%d\nfeature_dim=%d\nconv_channels=%d\nconv_layers=%d\n"
                "conv_stride=%d\nhidden=%d\nhidden_layers=%d\ninput_scale_per_m=%.17g\ninventory_inputs=%d\nlr=%.17g\n"
                "beta1=%.17g\nbeta2=%.17g\neps=%.17g\nmolgan_lambda=%.17g\nbgan_samples=%d\nq_minibatch=%d\n"
                "q_updates=%d\nq_replay=%d\nq_epsilon_end=%.17g\nq_query_epsilon=%.17g\n",
                c.terrains_per_iteration, c.designs_per_terrain, c.net.feature_dim, c.net.conv_channels, c.net.conv_layers,
                c.net.conv_stride, c.net.hidden, c.net.hidden_layers, c.net.input_scale_per_m, c.net.inventory_inputs,
                c.adam.lr, c.adam.beta1, c.adam.beta2, c.adam.eps, c.molgan_lambda, c.bgan_samples, c.q_minibatch,
                c.q_updates, c.q_replay, c.q_epsilon_end, c.q_query_epsilon);
  return text;
}

// "key theirs, not ours" for the first line that differs.
std::string first_difference(const std::string& theirs, const std::string& ours) {
  std::istringstream a(theirs), b(ours);
  std::string x, y;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(a, x)), more_b = static_cast<bool>(std::getline(b, y));
    if (!more_a || !more_b) return more_a ? x + " unknown here" : y.substr(0, y.find('=')) + " not recorded";
    if (x != y) return y.substr(0, y.find('=')) + " " + x.substr(x.find('=') + 1) + ", not " + y.substr(y.find('=') + 1);
  }
}
}  // namespace

std::string LearnedBaseline::save() const {
  nn::ByteWriter w;
  w.str(name());
  w.u64(config_.seed);
  w.i64(config_.budget_evaluations);
  w.str(settings_text(config_));
  w.i64(iteration_);
  w.i64(evaluations_);
  w.f64(wall_s_);
  write_state(w);
  return nn::wrap_container(kMagic, kVersion, w.bytes());
}

void LearnedBaseline::load(std::string_view bytes) {
  std::uint32_t version = 0;
  nn::ByteReader r(nn::unwrap_container(bytes, kMagic, kVersion, &version));
  if (version < kVersion) throw std::runtime_error("a checkpoint of format " + std::to_string(version) + ", from before the settings were recorded");
  const std::string method = r.str();
  if (method != name()) throw std::runtime_error("a checkpoint of " + method + ", not of " + std::string(name()));
  const std::uint64_t seed = r.u64();
  const long long budget = r.i64();
  if (seed != config_.seed || budget != config_.budget_evaluations)
    throw std::runtime_error("a checkpoint of seed " + std::to_string(seed) + " and budget " + std::to_string(budget) +
                             ", not of seed " + std::to_string(config_.seed) + " and budget " +
                             std::to_string(config_.budget_evaluations));
  const std::string theirs = r.str(), ours = settings_text(config_);
  if (theirs != ours) throw std::runtime_error("a checkpoint of other settings (" + first_difference(theirs, ours) + ")");
  iteration_ = static_cast<int>(r.i64());
  evaluations_ = r.i64();
  wall_s_ = r.f64();
  read_state(r);
  if (!r.at_end()) throw nn::SerializeError("unexpected bytes after the training state");
}

std::uint32_t LearnedBaseline::state_digest() const {
  nn::ByteWriter w;
  w.i64(iteration_);
  w.i64(evaluations_);
  write_state(w);
  return crc32(reinterpret_cast<const std::uint8_t*>(w.bytes().data()), w.bytes().size());
}

std::unique_ptr<LearnedBaseline> make_baseline(std::string_view name, const BaselineConfig& config) {
  if (name == "fit2form") return std::make_unique<Fit2Form>(config);
  if (name == "molgan") return std::make_unique<MolGan>(config);
  if (name == "q-learning") return std::make_unique<QLearning>(config);
  return nullptr;
}

gan::Generator seeded_generator(const BaselineConfig& config, std::uint64_t salt) {
  Rng rng(mix_seed(config.seed, salt));
  return gan::Generator(config.net, rng);
}

gan::Discriminator seeded_discriminator(const BaselineConfig& config, std::uint64_t salt) {
  Rng rng(mix_seed(config.seed, salt));
  return gan::Discriminator(config.net, rng);
}

std::vector<double> simulate_batch(sim::Evaluator& evaluator, std::span<const Design> designs, const gan::TerrainBatch& batch,
                                   long long* failures) {
  gan::Scored s = gan::score(evaluator, designs, batch.terrain_of, batch.terrains);
  *failures = s.failures;
  return std::move(s.j_m);
}

}  // namespace robogan::baselines
