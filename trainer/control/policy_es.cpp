#include "policy_es.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "robogan/model_format.hpp"
#include "robogan/random.hpp"
#include "robogan/terrain.hpp"
#include "sim/j_identity.hpp"

namespace robogan::control {
namespace {

constexpr std::uint64_t kBit63 = 1ull << 63;
enum Stream : std::uint64_t { kTrainTask = 1, kValidationTask = 2, kNoise = 3, kInit = 4 };

// The sub-stream of an iteration's index-th draw (a task, a pair's noise).
std::uint64_t iteration_stream(int iteration, int index) {
  return static_cast<std::uint64_t>(iteration) * 100003ull + static_cast<std::uint64_t>(index);
}

// One terrain of 8 of elite data is held out for validation.
bool held_out_for_validation(std::size_t terrain_index) { return terrain_index % 8 == 7; }

// Episodes of one job of the full J, which validation and rescoring run (their evaluators are
// built with the default SimConfig).
std::uint64_t full_j_episodes() { return static_cast<std::uint64_t>(sim::episodes_of(sim::SimConfig{})); }

bool is_rough(std::uint64_t terrain_seed) {
  return draw_terrain_params(terrain_seed).max_height_m >= TerrainDistribution::kMaxHeightCeiling_m / 2;
}

Task draw_task(Rng& rng, double rough_fraction, double mix_fraction, double elite_fraction, std::span<const Task> elites) {
  if (elite_fraction > 0 && !elites.empty() && rng.bernoulli(elite_fraction)) {
    Task t = elites[rng.below(static_cast<std::uint32_t>(elites.size()))];
    // Bounded: a small elite list may hold no rough terrain.
    if (rng.bernoulli(rough_fraction))
      for (int tries = 0; tries < 64 && !is_rough(t.terrain_seed); ++tries) t = elites[rng.below(static_cast<std::uint32_t>(elites.size()))];
    return t;
  }
  Task t;
  if (mix_fraction > 0 && rng.bernoulli(mix_fraction)) {
    const std::size_t first = rng.below(3), second = (first + 1 + rng.below(2)) % 3;
    for (Module& m : t.design.ports)
      m = rng.below(8) == 0 ? Module::kNone : sim::kLimbTypes[rng.bernoulli(0.5) ? first : second];
  } else if (rng.bernoulli(0.5)) {
    t.design = design_from_index(static_cast<int>(rng.below(kDesignCount)));
  } else {
    const Module main = sim::kLimbTypes[rng.below(3)];
    for (Module& m : t.design.ports) m = rng.bernoulli(0.8) ? main : static_cast<Module>(rng.below(kModuleTypeCount));
  }
  t.terrain_seed = rng.next_u64() | kBit63;
  if (rng.bernoulli(rough_fraction)) {
    while (!is_rough(t.terrain_seed)) t.terrain_seed = rng.next_u64() | kBit63;
  }
  return t;
}

std::vector<double> noise(std::uint64_t seed, int iteration, int pair, std::size_t n) {
  Rng rng(mix_seed(mix_seed(seed, kNoise), iteration_stream(iteration, pair)));
  std::vector<double> eps(n);
  for (double& e : eps) e = rng.normal();
  return eps;
}

// The distances of `jobs`; std::runtime_error naming the first failed one.
std::vector<double> distances(sim::Evaluator& evaluator, std::span<const sim::EvalJob> jobs, const sim::ProgressFn& progress = {}) {
  const std::vector<sim::EvalResult> res = evaluator.evaluate(jobs, progress);
  std::vector<double> d(res.size());
  for (std::size_t i = 0; i < res.size(); ++i) {
    if (sim::is_failure(res[i].reason))
      throw std::runtime_error("the policy-training episode of " + to_string(jobs[i].design) + " on terrain " +
                               std::to_string(jobs[i].terrain->params.seed) + " failed (" + sim::stop_reason_name(res[i].reason) + ")");
    d[i] = res[i].distance_m;
  }
  return d;
}

}  // namespace

Task training_task(const EsConfig& c, int iteration, int index, std::span<const Task> elites) {
  const std::uint64_t seed = c.seed;
  Rng rng(mix_seed(mix_seed(seed, kTrainTask), iteration_stream(iteration, index)));
  return draw_task(rng, c.rough_fraction, c.mix_fraction, c.elite_fraction, elites);
}

Task validation_task(std::uint64_t seed, int index, double elite_fraction, std::span<const Task> elites) {
  Rng rng(mix_seed(mix_seed(seed, kValidationTask), static_cast<std::uint64_t>(index)));
  return draw_task(rng, 0.0, 0.0, elite_fraction, elites);
}

std::vector<std::vector<Design>> best_samples(std::span<const std::vector<Design>> designs, std::span<const std::vector<double>> j_m,
                                              int per_terrain) {
  std::vector<std::vector<Design>> best(designs.size());
  for (std::size_t k = 0; k < designs.size(); ++k) {
    std::vector<std::size_t> order(designs[k].size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    // Best first; equal J in sample order, so the list is a function of the samples alone.
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return j_m[k][a] > j_m[k][b]; });
    for (std::size_t r = 0; r < order.size() && r < static_cast<std::size_t>(per_terrain); ++r) best[k].push_back(designs[k][order[r]]);
  }
  return best;
}

Elites elites_from_samples(std::span<const std::uint64_t> terrain_seeds, std::span<const std::vector<Design>> designs,
                           std::span<const std::vector<double>> j_m, int per_terrain) {
  Elites e;
  const std::vector<std::vector<Design>> best = best_samples(designs, j_m, per_terrain);
  for (std::size_t k = 0; k < terrain_seeds.size(); ++k)
    for (const Design& d : best[k]) (held_out_for_validation(k) ? e.validation : e.training).push_back({d, terrain_seeds[k]});
  return e;
}

Elites rescored_elites(std::span<const std::uint64_t> terrain_seeds, std::span<const std::vector<Design>> designs,
                       std::span<const std::vector<double>> j_m, int candidates, int per_terrain, const sim::ModularPolicy& policy,
                       sim::Evaluator& full_j, std::uint64_t* episodes, const sim::ProgressFn& progress) {
  std::vector<std::vector<Design>> best = best_samples(designs, j_m, candidates);
  for (std::size_t k = 0; k < best.size(); ++k)
    if (held_out_for_validation(k)) best[k].clear();  // validation keeps the samples' own choice
  std::vector<Terrain> terrains;
  terrains.reserve(terrain_seeds.size());
  std::vector<sim::EvalJob> jobs;
  for (std::size_t k = 0; k < terrain_seeds.size(); ++k) {
    if (best[k].empty()) continue;
    terrains.push_back(terrain_from_seed(terrain_seeds[k]));
    for (const Design& d : best[k]) jobs.push_back({d, &terrains.back(), &policy});
  }
  const std::vector<double> j = distances(full_j, jobs, progress);
  if (episodes) *episodes += full_j_episodes() * jobs.size();
  std::vector<std::vector<double>> rescored(best.size());
  for (std::size_t k = 0, at = 0; k < best.size(); at += best[k].size(), ++k)
    rescored[k].assign(j.begin() + static_cast<std::ptrdiff_t>(at), j.begin() + static_cast<std::ptrdiff_t>(at + best[k].size()));
  Elites e = elites_from_samples(terrain_seeds, best, rescored, per_terrain);
  e.validation = elites_from_samples(terrain_seeds, designs, j_m, per_terrain).validation;
  return e;
}

sim::ModularPolicy policy_of(const std::vector<double>& theta) {
  auto p = sim::ModularPolicy::from_parameters(theta);
  if (!p) throw std::logic_error("policy parameters of neither shape (" + std::to_string(theta.size()) + ")");
  return *std::move(p);
}

EsState initial_state(const EsConfig& config, const sim::ModularPolicy* start, Elites elites, bool knees) {
  EsState s;
  s.config = config;
  s.elites = std::move(elites);
  s.config.init_policy_crc = start ? sim::policy_crc(*start) : 0;
  if (start)
    s.theta = knees ? start->with_knees().parameters() : start->parameters();
  else
    s.theta = sim::ModularPolicy::initial(mix_seed(config.seed, kInit), knees).parameters();
  s.adam_m.assign(s.theta.size(), 0.0);
  s.adam_v.assign(s.theta.size(), 0.0);
  return s;
}

sim::SimConfig training_sim_config(const EsConfig& config) {
  sim::SimConfig cfg;
  cfg.duration_s = config.episode_s;
  sim::set_episodes(cfg, 1);
  return cfg;
}

double validation_score(const EsState& state, const sim::ModularPolicy& policy, sim::Evaluator& validation, std::uint64_t* episodes) {
  const EsConfig& config = state.config;
  const int n = config.validation_tasks;
  std::vector<Terrain> terrains;
  std::vector<sim::EvalJob> jobs;
  terrains.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Task task = validation_task(config.seed, i, config.elite_fraction, state.elites.validation);
    terrains.push_back(terrain_from_seed(task.terrain_seed));
    jobs.push_back({task.design, &terrains.back(), &policy});
  }
  const std::vector<double> j = distances(validation, jobs);
  if (episodes) *episodes += full_j_episodes() * static_cast<std::uint64_t>(n);
  return std::accumulate(j.begin(), j.end(), 0.0) / n;
}

IterationReport es_iteration(EsState& s, const EsEvaluators& evaluators) {
  const EsConfig& c = s.config;
  const int it = s.iteration + 1;
  const std::size_t dim = s.theta.size();
  const int n = 2 * c.pairs;
  // Episode 2k runs theta + sigma eps_k, 2k+1 theta - sigma eps_k, both on task k.
  std::vector<Terrain> terrains;
  const sim::ModularPolicy current = policy_of(s.theta);
  std::vector<sim::ModularPolicy> policies(static_cast<std::size_t>(n), current);
  std::vector<sim::EvalJob> jobs;
  terrains.reserve(static_cast<std::size_t>(c.pairs));
  for (int k = 0; k < c.pairs; ++k) {
    const Task task = training_task(c, it, k, s.elites.training);
    terrains.push_back(terrain_from_seed(task.terrain_seed));
    const std::vector<double> eps = noise(c.seed, it, k, dim);
    for (int sign = 1; sign >= -1; sign -= 2) {
      sim::ModularPolicy& p = policies[jobs.size()];
      for (std::size_t i = 0; i < dim; ++i) p.parameters()[i] += sign * c.sigma * eps[i];
      jobs.push_back({task.design, &terrains.back(), &p});
    }
  }
  const std::vector<double> f = distances(evaluators.training, jobs);
  s.episodes += static_cast<std::uint64_t>(n);
  // Signed ranks of |difference|: robust to the tasks' different scales (a wheeled robot's
  // difference is metres, a stuck leg's centimetres).
  std::vector<double> diff(static_cast<std::size_t>(c.pairs));
  for (int k = 0; k < c.pairs; ++k) diff[static_cast<std::size_t>(k)] = f[static_cast<std::size_t>(2 * k)] - f[static_cast<std::size_t>(2 * k + 1)];
  std::vector<int> order(static_cast<std::size_t>(c.pairs));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return std::abs(diff[static_cast<std::size_t>(a)]) < std::abs(diff[static_cast<std::size_t>(b)]);
  });
  std::vector<double> weight(static_cast<std::size_t>(c.pairs));
  for (int r = 0; r < c.pairs; ++r) {
    const double d = diff[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])];
    weight[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])] =
        d == 0 ? 0.0 : (d > 0 ? 1.0 : -1.0) * (r + 1) / static_cast<double>(c.pairs);
  }
  std::vector<double> grad(dim, 0.0);
  for (int k = 0; k < c.pairs; ++k) {
    const double w = weight[static_cast<std::size_t>(k)];
    if (w == 0) continue;
    const std::vector<double> eps = noise(c.seed, it, k, dim);
    for (std::size_t i = 0; i < dim; ++i) grad[i] += w * eps[i] / (c.pairs * c.sigma);
  }
  // Adam ascent with decoupled weight decay.
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-8;
  const double b1 = 1 - std::pow(kBeta1, it), b2 = 1 - std::pow(kBeta2, it);
  for (std::size_t i = 0; i < dim; ++i) {
    s.adam_m[i] = kBeta1 * s.adam_m[i] + (1 - kBeta1) * grad[i];
    s.adam_v[i] = kBeta2 * s.adam_v[i] + (1 - kBeta2) * grad[i] * grad[i];
    s.theta[i] += c.learning_rate * ((s.adam_m[i] / b1) / (std::sqrt(s.adam_v[i] / b2) + kEps) - c.weight_decay * s.theta[i]);
  }
  s.iteration = it;
  IterationReport rep;
  rep.iteration = it;
  rep.train_mean_m = std::accumulate(f.begin(), f.end(), 0.0) / n;
  if (c.validate_every > 0 && it % c.validate_every == 0) {
    rep.validation_m = validation_score(s, policy_of(s.theta), evaluators.validation, &s.episodes);
    rep.validated = true;
    if (rep.validation_m > s.best_validation_m) {
      s.best_validation_m = rep.validation_m;
      s.best_iteration = it;
      s.best_theta = s.theta;
    }
  }
  return rep;
}

namespace {

constexpr char kMagic[4] = {'R', 'G', 'E', 'S'};
// Version 2 added mix_fraction and init_policy_crc, version 3 elite_fraction and the elites; an
// older checkpoint reads with them 0 and empty.
constexpr std::uint32_t kStateVersion = 3;

struct Writer {
  std::string bytes;
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put_vector(const std::vector<double>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  void put_tasks(const std::vector<Task>& tasks) {
    put(static_cast<std::uint64_t>(tasks.size()));
    for (const Task& t : tasks) {
      put(static_cast<std::uint16_t>(design_index(t.design)));
      put(t.terrain_seed);
    }
  }
};
struct Reader {
  std::string_view bytes;
  std::size_t at = 0;
  bool ok = true;
  template <typename T>
  T peek() const {
    T v{};
    if (at + sizeof v <= bytes.size()) std::memcpy(&v, bytes.data() + at, sizeof v);
    return v;
  }
  template <typename T>
  T get() {
    T v{};
    if (at + sizeof v > bytes.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::vector<double> get_vector(std::size_t expected) {
    const auto n = get<std::uint64_t>();
    if (!ok || n != expected || at + n * sizeof(double) > bytes.size()) {
      ok = false;
      return {};
    }
    std::vector<double> v(n);
    std::memcpy(v.data(), bytes.data() + at, n * sizeof(double));
    at += n * sizeof(double);
    return v;
  }
  std::vector<Task> get_tasks() {
    const auto n = get<std::uint64_t>();
    std::vector<Task> v;
    constexpr std::size_t kTaskBytes = sizeof(std::uint16_t) + sizeof(std::uint64_t);  // as put_tasks writes one
    if (!ok || n > (bytes.size() - at) / kTaskBytes) {
      ok = false;
      return v;
    }
    v.resize(n);
    for (Task& t : v) {
      const auto index = get<std::uint16_t>();
      if (index >= kDesignCount) ok = false;
      t.design = design_from_index(ok ? index : 0);
      t.terrain_seed = get<std::uint64_t>();
    }
    return v;
  }
};

}  // namespace

std::string serialize_state(const EsState& s) {
  Writer w;
  const EsConfig& c = s.config;  // field by field: no padding bytes in the file
  w.put(c.seed); w.put(c.iterations); w.put(c.pairs); w.put(c.sigma); w.put(c.learning_rate);
  w.put(c.weight_decay); w.put(c.episode_s); w.put(c.validate_every); w.put(c.validation_tasks); w.put(c.rough_fraction);
  w.put(c.mix_fraction); w.put(c.init_policy_crc); w.put(c.elite_fraction);
  w.put(s.iteration);
  w.put(s.episodes);
  w.put(s.wall_s);
  w.put_vector(s.theta);
  w.put_vector(s.adam_m);
  w.put_vector(s.adam_v);
  w.put(s.best_validation_m);
  w.put(s.best_iteration);
  w.put_vector(s.best_theta);
  w.put_tasks(s.elites.training);
  w.put_tasks(s.elites.validation);
  std::string out(kFileHeaderBytes, '\0');
  write_file_header(reinterpret_cast<std::uint8_t*>(out.data()), kMagic, kStateVersion,
                    reinterpret_cast<const std::uint8_t*>(w.bytes.data()), static_cast<std::uint32_t>(w.bytes.size()));
  return out + w.bytes;
}

bool parse_state(std::string_view bytes, EsState* s, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (bytes.size() < 16 || std::memcmp(bytes.data(), kMagic, 4) != 0) return fail("not a policy-training checkpoint (no RGES header)");
  const auto* h = reinterpret_cast<const std::uint8_t*>(bytes.data());
  const std::uint32_t version = read_le32(h + 4);
  if (version < 1 || version > kStateVersion)
    return fail("checkpoint version " + std::to_string(version) + ", this build reads 1-" + std::to_string(kStateVersion));
  const std::uint32_t declared = read_le32(h + 8);
  if (declared != bytes.size() - 16)
    return fail(std::string(declared > bytes.size() - 16 ? "truncated checkpoint" : "checkpoint longer than its header says") + " (" +
                std::to_string(bytes.size() - 16) + " payload bytes, the header says " + std::to_string(declared) + ")");
  const std::string_view payload = bytes.substr(16);
  if (crc32(reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size()) != read_le32(h + 12))
    return fail("CRC mismatch: the checkpoint is damaged");
  Reader r{payload};
  EsState out;
  EsConfig& c = out.config;
  c.seed = r.get<std::uint64_t>(); c.iterations = r.get<int>(); c.pairs = r.get<int>(); c.sigma = r.get<double>();
  c.learning_rate = r.get<double>(); c.weight_decay = r.get<double>(); c.episode_s = r.get<double>();
  c.validate_every = r.get<int>(); c.validation_tasks = r.get<int>(); c.rough_fraction = r.get<double>();
  if (version >= 2) {
    c.mix_fraction = r.get<double>();
    c.init_policy_crc = r.get<std::uint32_t>();
  }
  if (version >= 3) c.elite_fraction = r.get<double>();
  out.iteration = r.get<int>();
  out.episodes = r.get<std::uint64_t>();
  out.wall_s = r.get<double>();
  // The parameters' count says whether the policy drives the knees.
  const std::size_t dim = static_cast<std::size_t>(
      sim::ModularPolicy::parameter_count(r.peek<std::uint64_t>() == static_cast<std::uint64_t>(sim::ModularPolicy::parameter_count(true))));
  out.theta = r.get_vector(dim);
  out.adam_m = r.get_vector(dim);
  out.adam_v = r.get_vector(dim);
  out.best_validation_m = r.get<double>();
  out.best_iteration = r.get<int>();
  out.best_theta = r.get_vector(out.best_iteration >= 0 ? dim : 0);
  if (version >= 3) {
    out.elites.training = r.get_tasks();
    out.elites.validation = r.get_tasks();
  }
  if (!r.ok || r.at != payload.size()) return fail("checkpoint does not match this build's network (" + std::to_string(dim) + " parameters)");
  *s = std::move(out);
  return true;
}

}  // namespace robogan::control
