#include "experiments/suite_methods.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "baselines/ga_search.hpp"
#include "baselines/learned_baseline.hpp"
#include "baselines/random_search.hpp"
#include "cli/common.hpp"
#include "cli/progress.hpp"
#include "experiments/emergency_quality.hpp"
#include "experiments/generator_proposer.hpp"
#include "gan/export.hpp"
#include "gan/performance_head.hpp"
#include "gan/trainer.hpp"
#include "robogan/hedge.hpp"
#include "sim/controller.hpp"
#include "sim/j_identity.hpp"

namespace robogan::experiments {

namespace fs = std::filesystem;
using cli::Failure;

void throw_if_stopped(const std::atomic<bool>& stop, const fs::path& out) {
  if (stop.load())
    throw Failure("experiment: interrupted; finished work is saved in " + out.string() + ": run the same command again to continue");
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string joined(const std::string& header, const std::vector<std::string>& rows) {
  std::string s = header;
  for (const auto& r : rows) s += r;
  return s;
}

// ---- training ------------------------------------------------------------------------------
// What the suite's training loop needs of a learned method.
struct Learner {
  std::string header;  // of metrics.csv
  int checkpoint_every = 1;
  std::function<bool()> done;
  std::function<int()> iteration;
  std::function<std::string(sim::CachedEvaluator&)> step;  // one iteration: its metrics.csv row
  std::function<std::string()> save;                       // the checkpoint
  std::function<void()> before_checkpoint;                 // writes the run's other files, if any
  // The method as the queries see it, from a checkpoint's bytes (std::exception on bad bytes).
  std::function<std::unique_ptr<SuiteMethod>(const std::string&)> method_from;
  std::function<std::pair<std::size_t, std::size_t>()> progress;
};

struct Trained {
  std::string metrics_csv;
  std::string chosen;  // the checkpoint the queries use
  int chosen_iteration = -1;
  double chosen_score = kNaN;
};

// The suite's shared simulator (MethodContext::simulator), behind a run's own cache.
class ForwardingEvaluator final : public sim::Evaluator {
 public:
  explicit ForwardingEvaluator(std::function<sim::Evaluator&()> to) : to_(std::move(to)) {}
  std::vector<sim::EvalResult> evaluate(std::span<const sim::EvalJob> jobs, const sim::ProgressFn& progress = {}) override {
    return to_().evaluate(jobs, progress);
  }
  int workers() const override { return to_().workers(); }

 private:
  std::function<sim::Evaluator&()> to_;
};

constexpr const char* kValidationHeader = "iteration,validation_score\n";

// Trains until done or stopped in `dir`, writing metrics.csv and the checkpoint every
// checkpoint_every iterations and at the end. Each checkpoint is scored on the validation
// terrains first (validation.csv; the best so far is best.bin): a run killed between those writes
// and checkpoint.bin redoes the iteration and writes the same again. A resumed run keeps the rows
// its checkpoint holds. Without validation terrains the last checkpoint is the chosen one.
Trained train(const MethodContext& c, const fs::path& dir, const Learner& l) {
  std::vector<std::string> rows = cli::iteration_rows_up_to((dir / "metrics.csv").string(), l.iteration());
  std::vector<std::string> validated = cli::iteration_rows_up_to((dir / "validation.csv").string(), l.iteration());
  Trained t;
  int last_validated = 0;
  for (const std::string& row : validated) {
    last_validated = std::atoi(row.c_str());
    const double score = std::atof(row.c_str() + row.find(',') + 1);
    if (t.chosen_iteration < 0 || score > t.chosen_score) t.chosen_score = score, t.chosen_iteration = last_validated;
  }
  std::string last;
  auto save = [&] {
    last = l.save();
    const int it = l.iteration();
    // Scored only where an uninterrupted run scores: the checkpoint of a stop between two of
    // those points must not choose a checkpoint the straight run never saw.
    const bool on_grid = it % l.checkpoint_every == 0 || l.done();
    if (!c.validation.empty() && on_grid && it > last_validated) {
      const double score = validation_score(*l.method_from(last), c.validation, c.suite.seed);
      char row[64];  // the score to the last bit: a resumed run compares new scores with it
      std::snprintf(row, sizeof row, "%d,%.17g\n", it, score);
      validated.push_back(row);
      cli::write_or_fail(dir / "validation.csv", joined(kValidationHeader, validated));
      last_validated = it;
      if (t.chosen_iteration < 0 || score > t.chosen_score) {
        cli::write_or_fail(dir / "best.bin", last);
        t.chosen_score = score;
        t.chosen_iteration = it;
      }
    }
    cli::write_or_fail(dir / "metrics.csv", joined(l.header, rows));
    if (l.before_checkpoint) l.before_checkpoint();
    cli::write_or_fail(dir / "checkpoint.bin", last);
  };
  if (!l.done()) {
    sim::CachedEvaluator evaluator(std::make_unique<ForwardingEvaluator>(c.simulator));
    cli::Progress progress("train " + std::string(c.name) + " seed " + std::to_string(c.train_seed));
    while (!l.done() && !c.stop.load()) {
      rows.push_back(l.step(evaluator));
      if (l.iteration() % l.checkpoint_every == 0 || l.done()) save();
      const auto [done, total] = l.progress();
      progress.update(done, total);
    }
    save();
    throw_if_stopped(c.stop, c.out);
  }
  t.metrics_csv = joined(l.header, rows);
  if (c.validation.empty()) {
    t.chosen = last.empty() ? l.save() : last;
    t.chosen_iteration = l.iteration();
  } else {
    t.chosen = cli::read_or_fail(dir / "best.bin", "validated checkpoint");
  }
  return t;
}

// ---- the methods ---------------------------------------------------------------------------
constexpr std::uint64_t kHedgeStream = 0x4ED6E;  // random sampling's hedges: their own draws

// Hedged candidates for a method that does not answer through the runtime (which hedges in its
// Sampler): best_within(limits) is the method's own best answer within them.
template <class BestWithin>
void hedge(std::vector<Design>& candidates, int slots, BestWithin&& best_within) {
  const int kept = hedge_tail(candidates.data(), static_cast<int>(candidates.size()), slots, [](const Design& d) -> const Design& { return d; },
                              [&](Module t, Design* pick) {
                                *pick = best_within(without_type(ModuleLimits{}, t));
                                return true;
                              });
  candidates.resize(static_cast<std::size_t>(kept));
}

class RandomSampling final : public SuiteMethod {
 public:
  explicit RandomSampling(int candidates) : candidates_(candidates) {}
  Answer query(const TestTerrain&, const Query& q) override {
    Rng rng(q.seed);
    Answer a;
    const auto t0 = std::chrono::steady_clock::now();
    a.candidates = baselines::random_designs(candidates_, rng);
    Rng hedge_rng(mix_seed(q.seed, kHedgeStream));
    hedge(a.candidates, q.hedge, [&](const ModuleLimits& l) { return baselines::random_feasible_design(l, hedge_rng); });
    a.query_s = seconds_since(t0);
    a.evaluations = static_cast<long long>(a.candidates.size());  // it simulates its designs to pick the best
    for (const ModuleLimits& limits : q.limits) {
      std::vector<Design>& c = a.constrained.emplace_back();
      for (int i = 0; i < candidates_; ++i) c.push_back(baselines::random_feasible_design(limits, rng));
    }
    return a;
  }

 private:
  int candidates_;
};

class GaSearch final : public SuiteMethod {
 public:
  GaSearch(const MethodContext& c, int population, bool crowding) : name_(c.name), sim_(c.suite.sim()) {
    config_.population = population;
    config_.iterations = c.suite.ga_iterations;
    config_.evolution.crowding = crowding;
  }
  Answer query(const TestTerrain& t, const Query& q) override {
    Rng rng(q.seed);
    const baselines::GaSearchResult res = baselines::ga_search(t.terrain, config_, *t.lookup, rng);
    Answer a;
    std::set<int> seen;
    double table_best_m = 0;
    for (int k : gan::rank_order(res.final_population.fitness)) {  // best first
      const Design& d = res.final_population.designs[static_cast<std::size_t>(k)];
      if (!seen.insert(design_index(d)).second) continue;
      a.candidates.push_back(d);
      table_best_m = std::max(table_best_m, t.table[static_cast<std::size_t>(design_index(d))]);
    }
    a.evaluations = res.distinct_evaluations;
    if (q.timed) {
      // Repeated with the real simulator on one core, as the field would run it.
      sim::CachedEvaluator real(std::make_unique<sim::SerialEvaluator>(sim_));
      Rng again(q.seed);
      const auto t0 = std::chrono::steady_clock::now();
      const baselines::GaSearchResult timed = baselines::ga_search(t.terrain, config_, real, again);
      a.query_s = seconds_since(t0);
      const double timed_best = *std::max_element(timed.final_population.fitness.begin(), timed.final_population.fitness.end());
      if (timed_best != table_best_m)
        std::fprintf(stderr, "experiment: %s timed run: best J %.6f m from the simulator, %.6f m from the table\n", name_.c_str(),
                     timed_best, table_best_m);
    }
    return a;
  }

 private:
  std::string name_;
  sim::SimConfig sim_;
  baselines::GaSearchConfig config_;
};

// A generator queried through the field runtime: RoboGAN, RoboGAN-crowding, Fit2form, MolGAN.
class RuntimeGenerator final : public SuiteMethod {
 public:
  RuntimeGenerator(const GeneratorWeights& weights, const SuiteSettings& s)
      : proposer_(weights, s.samples), candidates_(s.candidates) {}
  Answer query(const TestTerrain& t, const Query& q) override {
    Answer a;
    double query_s = 0;
    a.candidates = proposer_.propose(t.terrain, candidates_, q.seed, ModuleLimits{}, true, &query_s, q.hedge);
    a.query_s = query_s;
    for (const ModuleLimits& limits : q.limits) a.constrained.push_back(proposer_.propose(t.terrain, candidates_, q.seed, limits, true));
    return a;
  }

 private:
  GeneratorProposer proposer_;
  int candidates_;
};

// A learned baseline that proposes itself (Q-learning: greedy, masked under limits).
class BaselineProposer final : public SuiteMethod {
 public:
  BaselineProposer(std::unique_ptr<baselines::LearnedBaseline> b, int candidates) : b_(std::move(b)), candidates_(candidates) {}
  Answer query(const TestTerrain& t, const Query& q) override {
    Answer a;
    const HeightMap map = rasterize(t.terrain);  // timed from the height map, as the runtime's query is
    const auto t0 = std::chrono::steady_clock::now();
    a.candidates = b_->propose(map, candidates_, q.seed, ModuleLimits{});
    hedge(a.candidates, q.hedge, [&](const ModuleLimits& l) { return b_->propose(map, 1, q.seed, l).front(); });
    a.query_s = seconds_since(t0);
    for (const ModuleLimits& limits : q.limits) a.constrained.push_back(b_->propose(map, candidates_, q.seed, limits));
    return a;
  }

 private:
  std::unique_ptr<baselines::LearnedBaseline> b_;
  int candidates_;
};

// ---- factories -----------------------------------------------------------------------------
std::unique_ptr<SuiteMethod> random_sampling(const MethodContext& c) { return std::make_unique<RandomSampling>(c.suite.candidates); }

template <int population, bool crowding>
std::unique_ptr<SuiteMethod> ga(const MethodContext& c) {
  return std::make_unique<GaSearch>(c, population, crowding);
}

// A training run's directory: one per method and training seed.
fs::path training_dir(const MethodContext& c) { return c.out / "train" / std::string(c.name) / ("seed-" + std::to_string(c.train_seed)); }

Training training_of(long long evaluations, double wall_s, int iterations, Trained&& t) {
  return Training{evaluations, wall_s, iterations, std::move(t.metrics_csv), t.chosen_iteration, t.chosen_score};
}

// A RoboGAN run's own evaluations, each (terrain, design) once: evaluations.csv, rows
// "iteration,terrain_seed,design,j_m", kept up to the checkpoint's iteration on resume.
struct OwnEvaluations {
  std::vector<int> iterations;  // of each sample
  std::vector<gan::HeadSample> samples;
  std::set<std::pair<std::uint64_t, int>> seen;

  void add(int iteration, const gan::HeadSample& e) {
    if (!seen.insert({e.terrain_seed, design_index(e.design)}).second) return;
    iterations.push_back(iteration);
    samples.push_back(e);
  }
  std::string csv() const {
    std::string out = "iteration,terrain_seed,design,j_m\n";
    char row[96];
    for (std::size_t i = 0; i < samples.size(); ++i) {
      // J to the last bit (%.17g): a resumed run trains its head on these rows, the straight run
      // on the values in memory, and both must train the same head.
      std::snprintf(row, sizeof row, "%d,%llu,%s,%.17g\n", iterations[i], static_cast<unsigned long long>(samples[i].terrain_seed),
                    to_string(samples[i].design).c_str(), samples[i].j_m);
      out += row;
    }
    return out;
  }
  void load(const fs::path& path, int up_to) {
    for (const std::string& row : cli::iteration_rows_up_to(path.string(), up_to)) {
      std::istringstream in(row);
      std::string it, seed, design, j;
      std::getline(in, it, ',');
      std::getline(in, seed, ',');
      std::getline(in, design, ',');
      std::getline(in, j);
      const std::optional<Design> d = parse_design(design);
      if (!d) throw Failure(path.string() + ": bad row \"" + row.substr(0, row.size() - 1) + "\"; remove the run to retrain");
      add(std::atoi(it.c_str()), {std::strtoull(seed.c_str(), nullptr, 10), *d, std::atof(j.c_str())});
    }
  }
};

// Steps of the head's training in the suite: about a minute each.
constexpr int kSuiteHeadSteps = 1500;

// The run's performance head (head-itN.bin once trained), trained on its own evaluations up to
// the chosen checkpoint's iteration N only: the baselines are queried as they were at their chosen
// checkpoint, so RoboGAN's head must not learn from the iterations after its own.
gan::PerformanceHead own_head(const fs::path& dir, const OwnEvaluations& own, const gan::TrainConfig& config, int up_to_iteration) {
  const fs::path path = dir / ("head-it" + std::to_string(up_to_iteration) + ".bin");
  const std::string identity = sim::j_identity(config.sim_config());
  if (fs::exists(path)) {
    std::string theirs;
    gan::PerformanceHead head = gan::parse_head_file(cli::read_or_fail(path, "performance head"), path.string(), &theirs);
    if (theirs == identity) return head;
  }
  gan::HeadConfig hc;
  hc.steps = kSuiteHeadSteps;
  hc.seed = config.seed;
  hc.validation_fraction = 0;
  hc.net.input_scale_per_m = config.net.input_scale_per_m;
  gan::PerformanceHead head(hc);
  std::vector<gan::HeadSample> seen;
  for (std::size_t i = 0; i < own.samples.size(); ++i)
    if (own.iterations[i] <= up_to_iteration) seen.push_back(own.samples[i]);
  gan::train_head(head, gan::head_data_from(seen, identity));
  cli::write_or_fail(path, gan::head_file_bytes(head, identity));
  return head;
}

// A budget (RoboGAN-crowding's) also ends the run once spent: crowding evaluates two children per
// pair, so at equal iterations it would spend twice RoboGAN's.
template <bool crowding>
std::unique_ptr<SuiteMethod> robogan(const MethodContext& c) {
  gan::TrainConfig config = c.suite.robogan;
  config.evolution.crowding = crowding;
  config.seed += static_cast<std::uint64_t>(c.train_seed);
  const fs::path dir = training_dir(c);
  // A run of a learned policy keeps its copy, as train's run dirs do (load_trainer simulates with
  // it). Runs of earlier builds lack it; theirs is the suite's policy, and loading checks its hash.
  if (config.controller == sim::ControllerKind::kLearned && !fs::exists(dir / cli::kRunControllerFile)) {
    fs::create_directories(dir);
    cli::save_run_policy(dir);
  }
  std::unique_ptr<gan::Trainer> trainer;
  if (fs::exists(dir / "checkpoint.bin")) {
    trainer = cli::load_trainer(dir.string());
    if (gan::config_to_json(trainer->config()) != gan::config_to_json(config))
      throw Failure("training run " + dir.string() + " has other settings than the suite's (its config.json); remove it to retrain");
  } else {
    fs::create_directories(dir);
    cli::write_or_fail(dir / "config.json", gan::config_to_json(config));
    trainer = std::make_unique<gan::Trainer>(config);
  }
  const long long budget = c.budget_evaluations;
  const int start = trainer->iteration();
  Learner l;
  l.header = gan::metrics_csv_header();
  l.checkpoint_every = config.checkpoint_every;
  l.done = [&] { return trainer->finished() || (budget > 0 && trainer->total_evaluations() >= budget); };
  l.iteration = [&] { return trainer->iteration(); };
  l.step = [&](sim::CachedEvaluator& e) { return gan::metrics_csv_row(trainer->step(e)); };
  l.save = [&] { return trainer->save_checkpoint(); };
  auto weights_of = [](const std::string& bytes) { return gan::export_weights(*gan::Trainer::load_checkpoint(bytes)); };
  l.method_from = [&](const std::string& bytes) -> std::unique_ptr<SuiteMethod> {
    return std::make_unique<RuntimeGenerator>(weights_of(bytes), c.suite);
  };
  l.progress = [&]() -> std::pair<std::size_t, std::size_t> {
    if (budget > 0) return {static_cast<std::size_t>(std::min(budget, trainer->total_evaluations())), static_cast<std::size_t>(budget)};
    return {static_cast<std::size_t>(trainer->iteration() - start), static_cast<std::size_t>(config.iterations - start)};
  };
  OwnEvaluations own;
  if (c.suite.robogan_head) {
    own.load(dir / "evaluations.csv", trainer->iteration());
    trainer->set_evaluation_sink([&](const gan::HeadSample& e) { own.add(trainer->iteration() + 1, e); });
    l.before_checkpoint = [&] { cli::write_or_fail(dir / "evaluations.csv", own.csv()); };
  }
  Trained t = train(c, dir, l);
  std::unique_ptr<SuiteMethod> m;
  if (c.suite.robogan_head) {
    GeneratorWeights w = weights_of(t.chosen);
    w.head = gan::head_weights(own_head(dir, own, config, t.chosen_iteration));
    w.head->prior_weight_m = gan::kDefaultPriorWeight_m;
    m = std::make_unique<RuntimeGenerator>(w, c.suite);
  } else {
    m = l.method_from(t.chosen);
  }
  m->training = training_of(trainer->total_evaluations(), trainer->wall_s(), trainer->iteration(), std::move(t));
  return m;
}

// The learned baselines get RoboGAN's training budget in simulator evaluations.
std::unique_ptr<SuiteMethod> learned_baseline(const MethodContext& c) {
  baselines::BaselineConfig config;
  config.seed = c.suite.seed + static_cast<std::uint64_t>(c.train_seed);
  config.budget_evaluations = c.budget_evaluations;
  config.net = c.suite.robogan.net;
  config.net.inventory_inputs = 0;  // the paper's baselines: the terrain is their only condition
  config.terrains_per_iteration = c.suite.robogan.terrains_per_iteration;
  config.designs_per_terrain = c.suite.robogan.designs_per_terrain;
  std::unique_ptr<baselines::LearnedBaseline> b = baselines::make_baseline(c.name, config);
  const fs::path dir = training_dir(c);
  const fs::path checkpoint = dir / "checkpoint.bin";
  if (fs::exists(checkpoint)) {
    try {
      b->load(cli::read_or_fail(checkpoint, "checkpoint"));
    } catch (const Failure&) {
      throw;
    } catch (const std::exception& e) {
      throw Failure("checkpoint " + checkpoint.string() + ": " + e.what() + "; remove " + dir.string() + " to retrain");
    }
  } else {
    fs::create_directories(dir);
  }
  const long long start = b->evaluations(), total = config.budget_evaluations - start;
  Learner l;
  l.header = baselines::baseline_metrics_csv_header();
  l.checkpoint_every = 10;
  l.done = [&] { return b->finished(); };
  l.iteration = [&] { return b->iteration(); };
  l.step = [&](sim::CachedEvaluator& e) { return baselines::baseline_metrics_csv_row(b->step(e)); };
  l.save = [&] { return b->save(); };
  l.method_from = [&](const std::string& bytes) -> std::unique_ptr<SuiteMethod> {
    std::unique_ptr<baselines::LearnedBaseline> copy = baselines::make_baseline(c.name, config);
    copy->load(bytes);
    if (gan::Generator* g = copy->generator()) return std::make_unique<RuntimeGenerator>(gan::fold_generator(*g), c.suite);
    return std::make_unique<BaselineProposer>(std::move(copy), c.suite.candidates);
  };
  l.progress = [&]() -> std::pair<std::size_t, std::size_t> {
    return {static_cast<std::size_t>(std::min(total, b->evaluations() - start)), static_cast<std::size_t>(total)};
  };
  Trained t = train(c, dir, l);
  auto m = l.method_from(t.chosen);
  m->training = training_of(b->evaluations(), b->wall_s(), b->iteration(), std::move(t));
  return m;
}

}  // namespace

const std::array<MethodEntry, 9> kMethods = {{
    {"random", "Random sampling", MethodKind::kRealTime, false, random_sampling},
    {"ga-20", "GA-20", MethodKind::kSearch, false, ga<20, false>},
    {"ga-50", "GA-50", MethodKind::kSearch, false, ga<50, false>},
    {"ga-crowding", "GA-crowding", MethodKind::kSearch, false, ga<50, true>},
    {"fit2form", "Fit2form", MethodKind::kRealTime, true, learned_baseline},
    {"q-learning", "Q-learning", MethodKind::kRealTime, true, learned_baseline},
    {"molgan", "MolGAN", MethodKind::kRealTime, true, learned_baseline},
    {"robogan", "RoboGAN", MethodKind::kRealTime, true, robogan<false>},
    {"robogan-crowding", "RoboGAN-crowding", MethodKind::kRealTime, true, robogan<true>},
}};

double j_of(const TestTerrain& t, const Design& d) { return t.table[static_cast<std::size_t>(design_index(d))]; }

double best_j(const TestTerrain& t, std::span<const Design> ds) {
  double best = 0;
  for (const Design& d : ds) best = std::max(best, j_of(t, d));
  return best;
}

double validation_score(SuiteMethod& method, std::span<const TestTerrain> terrains, std::uint64_t seed) {
  constexpr int kInventories = 4;  // one of each limited kind
  double sum = 0;
  for (const TestTerrain& t : terrains) {
    Query q;
    q.seed = mix_seed(seed, t.seed);
    for (const EmergencyQuery& e : random_emergency_queries({t.seed}, kInventories, seed))
      if (!e.limits.unlimited()) q.limits.push_back(e.limits);
    const Answer a = method.query(t, q);
    double limited = 0;
    for (std::size_t i = 0; i < q.limits.size(); ++i) {
      const double optimum_m = constrained_optimum(t.table, q.limits[i]);
      limited += optimum_m > 0 ? best_j(t, a.constrained[i]) / optimum_m : 1.0;
    }
    sum += 0.5 * (best_j(t, a.candidates) / t.optimum_m + limited / static_cast<double>(q.limits.size()));
  }
  return sum / static_cast<double>(terrains.size());
}

const MethodEntry* find_method(std::string_view name) {
  for (const MethodEntry& m : kMethods)
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<TrainingMetricsRow> read_training_metrics(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::map<std::string, std::size_t> column;
  {
    std::stringstream header(line);
    while (std::getline(header, cell, ',')) column.emplace(cell, column.size());
  }
  auto index = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error("metrics.csv: no column \"" + name + "\"");
    return it->second;
  };
  // RoboGAN writes each iteration's evaluations; the learned baselines the running total.
  const bool per_iteration = column.count("generated_mean_j_m") > 0;
  const std::size_t iteration = index("iteration"), evaluations = index("evaluations"),
                    mean_j = index(per_iteration ? "generated_mean_j_m" : "mean_j_m");
  const std::size_t failures = column.count("failures") ? column["failures"] : SIZE_MAX;
  // A row needs the columns read: a learned baseline's rows from before the failures column
  // (kept by a resumed run) still count.
  const std::size_t needed = std::max({iteration, evaluations, mean_j}) + 1;
  std::vector<TrainingMetricsRow> rows;
  long long cumulative = 0;
  while (std::getline(in, line)) {
    std::vector<double> f;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) f.push_back(std::atof(cell.c_str()));
    if (f.size() < needed) continue;  // not a whole row
    const auto e = static_cast<long long>(f[evaluations]);
    cumulative = per_iteration ? cumulative + e : e;
    rows.push_back({static_cast<int>(f[iteration]), cumulative, f[mean_j], failures < f.size() ? static_cast<long long>(f[failures]) : -1});
  }
  return rows;
}

long long failed_evaluations(const std::vector<TrainingMetricsRow>& rows) {
  long long n = 0;
  for (const TrainingMetricsRow& r : rows) {
    if (r.failures < 0) return -1;
    n += r.failures;
  }
  return n;
}

}  // namespace robogan::experiments
