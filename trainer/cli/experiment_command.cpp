// robogan-train experiment: every system of the paper's Tables I and II on unseen test terrains,
// against each terrain's exhaustive optimum, as one resumable run into --out:
//
//   ground-truth/   exhaustive tables of the test terrains (or --ground-truth DIR)
//   train/<method>/ the learned methods' training runs: checkpoint, metrics.csv
//   runs.json       one record per (method, terrain, run), rewritten after each method and terrain
//   runs.csv        the same as CSV; summary.json; report.md and its PNG pictures
//
// Stages are skipped when their output is there: an interrupted suite continues where it was.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "baselines/ga_search.hpp"
#include "baselines/learned_baseline.hpp"
#include "baselines/random_search.hpp"
#include "common.hpp"
#include "experiments/generator_proposer.hpp"
#include "experiments/plots.hpp"
#include "experiments/report.hpp"
#include "experiments/solution_metrics.hpp"
#include "gan/export.hpp"
#include "gan/trainer.hpp"
#include "ground_truth.hpp"
#include "progress.hpp"
#include "robogan/atomic_file.hpp"

namespace robogan::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using experiments::RunRecord;

// The suite's methods, in the order of the paper's tables.
const std::vector<experiments::MethodInfo> kMethods = {
    {"random", "Random sampling", true},     {"ga-20", "GA-20", false},          {"ga-50", "GA-50", false},
    {"ga-crowding", "GA-crowding", false},   {"fit2form", "Fit2form", true},     {"q-learning", "Q-learning", true},
    {"molgan", "MolGAN", true},              {"robogan", "RoboGAN", true},       {"robogan-crowding", "RoboGAN-crowding", true},
};

struct Suite {
  bool quick = false;
  std::vector<std::uint64_t> terrains;
  int runs = 20;
  int candidates = 10;  // designs a real-time method proposes per query
  int samples = 64;     // latent samples of a runtime query
  int ga_iterations = 50;
  gan::TrainConfig robogan;
  sim::ControllerKind controller = sim::ControllerKind::kTripod;
  std::uint64_t seed = 1;
  int threads = 0;

  sim::SimConfig sim() const {
    sim::SimConfig c = robogan.sim_config();
    c.controller = controller;
    return c;
  }
  json to_json() const {
    return json{{"suite", "paper"},          {"quick", quick},     {"terrains", terrains},
                {"runs", runs},              {"candidates", candidates}, {"samples", samples},
                {"ga_iterations", ga_iterations}, {"controller", sim::controller_name(controller)}, {"seed", seed},
                {"robogan", json::parse(gan::config_to_json(robogan))}};
  }
};

std::string joined(const std::string& header, const std::vector<std::string>& rows) {
  std::string s = header;
  for (const auto& r : rows) s += r;
  return s;
}

class SuiteRunner {
 public:
  SuiteRunner(Suite suite, fs::path out, fs::path truth_dir, bool as_json)
      : s_(std::move(suite)), out_(std::move(out)), truth_dir_(std::move(truth_dir)), as_json_(as_json), stop_(stop_on_signals()) {}

  void run() {
    const auto t0 = std::chrono::steady_clock::now();
    prepare_out_dir();
    ground_truth();
    train_robogan("robogan", false, 0);
    train_robogan("robogan-crowding", true, info_.at("robogan").evaluations);
    for (const char* name : {"fit2form", "q-learning", "molgan"}) train_baseline(name);
    run_queries();
    session_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_report();
  }

 private:
  void check_stop() {
    if (stop_.load()) throw Failure("experiment: interrupted; finished work is saved in " + out_.string() + ": run the same command again to continue");
  }

  void prepare_out_dir() {
    std::error_code ec;
    fs::create_directories(out_ / "train", ec);
    if (ec) throw Failure("--out " + out_.string() + ": " + ec.message());
    const fs::path settings = out_ / "suite.json";
    const std::string mine = s_.to_json().dump(2) + "\n";
    if (fs::exists(settings)) {
      json theirs;
      try {
        theirs = json::parse(read_or_fail(settings, "suite settings"));
      } catch (const json::exception&) {
        throw Failure("suite settings " + settings.string() + ": not valid JSON");
      }
      if (theirs != s_.to_json())
        throw UsageError("--out " + out_.string() + " holds a suite with other settings (its suite.json): choose another --out, or repeat its options");
    } else {
      write_or_fail(settings, mine);
    }
    const fs::path runs = out_ / "runs.json";
    if (fs::exists(runs)) {
      try {
        for (const json& j : json::parse(read_or_fail(runs, "runs"))) runs_.push_back(experiments::run_from_json(j));
      } catch (const json::exception& e) {
        throw Failure("runs " + runs.string() + ": damaged (" + e.what() + "); remove it to redo the queries");
      }
    }
    if (fs::exists(out_ / "wall_s")) previous_s_ = std::atof(read_or_fail(out_ / "wall_s", "suite wall time").c_str());
    // What a kill -9 inside an atomic write left behind, in the suite's own directories only: a
    // --ground-truth directory elsewhere may be another process's, mid-write.
    remove_interrupted_writes(out_);
    if (truth_dir_ == out_ / "ground-truth") remove_interrupted_writes(truth_dir_);
    for (const auto& entry : fs::directory_iterator(out_ / "train", ec)) {
      if (entry.is_directory()) remove_interrupted_writes(entry.path());
    }
  }

  // ---- stage 1: exhaustive optimum of every test terrain --------------------------------------
  void ground_truth() {
    std::unique_ptr<sim::Evaluator> pool;  // only when a table must be computed
    auto lazy_pool = [&]() -> sim::Evaluator& {
      if (!pool) pool = make_batch_evaluator(s_.sim(), s_.threads);
      return *pool;
    };
    for (std::uint64_t seed : s_.terrains) {
      check_stop();
      tables_[seed] = exhaustive_table(truth_dir_.string(), seed, s_.robogan, terrain_from_seed(seed), lazy_pool, s_.controller);
    }
  }

  std::unique_ptr<sim::CachedEvaluator> training_evaluator() {
    return std::make_unique<sim::CachedEvaluator>(make_batch_evaluator(s_.sim(), s_.threads));
  }

  // ---- stage 2: training ---------------------------------------------------------------------
  // budget > 0: the run also ends once it has spent that many simulator evaluations (crowding
  // evaluates two children per pair, so at equal iterations it would spend twice RoboGAN's).
  void train_robogan(const std::string& name, bool crowding, long long budget) {
    gan::TrainConfig config = s_.robogan;
    config.evolution.crowding = crowding;
    const fs::path dir = out_ / "train" / name;
    std::unique_ptr<gan::Trainer> trainer;
    if (fs::exists(dir / "checkpoint.bin")) {
      trainer = load_trainer(dir.string());
      if (gan::config_to_json(trainer->config()) != gan::config_to_json(config))
        throw Failure("training run " + dir.string() + " has other settings than the suite's (its config.json); remove it to retrain");
    } else {
      fs::create_directories(dir);
      write_or_fail(dir / "config.json", gan::config_to_json(config));
      trainer = std::make_unique<gan::Trainer>(config);
    }
    std::vector<std::string> rows = iteration_rows_up_to((dir / "metrics.csv").string(), trainer->iteration());
    auto done = [&] { return trainer->finished() || (budget > 0 && trainer->total_evaluations() >= budget); };
    if (!done()) {
      auto evaluator = training_evaluator();
      Progress progress("train " + name);
      const int start = trainer->iteration();
      while (!done() && !stop_.load()) {
        const gan::IterationMetrics m = trainer->step(*evaluator);
        rows.push_back(gan::metrics_csv_row(m));
        if (m.iteration % config.checkpoint_every == 0 || done()) {
          write_or_fail(dir / "metrics.csv", joined(gan::metrics_csv_header(), rows));
          write_or_fail(dir / "checkpoint.bin", trainer->save_checkpoint());
        }
        if (budget > 0) progress.update(static_cast<std::size_t>(std::min(budget, trainer->total_evaluations())), static_cast<std::size_t>(budget));
        else progress.update(static_cast<std::size_t>(m.iteration - start), static_cast<std::size_t>(config.iterations - start));
      }
      write_or_fail(dir / "metrics.csv", joined(gan::metrics_csv_header(), rows));
      write_or_fail(dir / "checkpoint.bin", trainer->save_checkpoint());
      check_stop();
    }
    info_[name] = {trainer->total_evaluations(), trainer->wall_s(), trainer->iteration()};
    for (const auto& r : rows) curves_[name].push_back(r);
    generators_[name] = std::make_unique<experiments::GeneratorProposer>(gan::export_weights(*trainer), s_.samples);
  }

  // The learned baselines get RoboGAN's training budget in simulator evaluations.
  void train_baseline(const std::string& name) {
    baselines::BaselineConfig config;
    config.seed = s_.seed;
    config.budget_evaluations = info_.at("robogan").evaluations;
    config.net = s_.robogan.net;
    config.terrains_per_iteration = s_.robogan.terrains_per_iteration;
    config.designs_per_terrain = s_.robogan.designs_per_terrain;
    auto method = baselines::make_baseline(name, config);
    const fs::path dir = out_ / "train" / name;
    const fs::path checkpoint = dir / "checkpoint.bin";
    if (fs::exists(checkpoint)) {
      try {
        method->load(read_or_fail(checkpoint, "checkpoint"));
      } catch (const Failure&) {
        throw;
      } catch (const std::exception& e) {
        throw Failure("checkpoint " + checkpoint.string() + ": " + e.what() + "; remove " + dir.string() + " to retrain");
      }
    } else {
      fs::create_directories(dir);
    }
    std::vector<std::string> rows = iteration_rows_up_to((dir / "metrics.csv").string(), method->iteration());
    if (!method->finished()) {
      auto evaluator = training_evaluator();
      Progress progress("train " + name);
      const long long start = method->evaluations(), total = config.budget_evaluations - start;
      while (!method->finished() && !stop_.load()) {
        rows.push_back(baselines::baseline_metrics_csv_row(method->step(*evaluator)));
        if (method->iteration() % 10 == 0 || method->finished()) {
          write_or_fail(dir / "metrics.csv", joined(baselines::baseline_metrics_csv_header(), rows));
          write_or_fail(checkpoint, method->save());
        }
        progress.update(static_cast<std::size_t>(std::min(total, method->evaluations() - start)), static_cast<std::size_t>(total));
      }
      write_or_fail(dir / "metrics.csv", joined(baselines::baseline_metrics_csv_header(), rows));
      write_or_fail(checkpoint, method->save());
      check_stop();
    }
    info_[name] = {method->evaluations(), method->wall_s(), method->iteration()};
    for (const auto& r : rows) curves_[name].push_back(r);
    if (gan::Generator* g = method->generator())
      generators_[name] = std::make_unique<experiments::GeneratorProposer>(gan::fold_generator(*g), s_.samples);
    baselines_[name] = std::move(method);
  }

  // ---- stage 3: the queries ------------------------------------------------------------------
  struct TerrainContext {
    std::uint64_t seed;
    Terrain terrain;
    const std::vector<double>* table;
    double optimum_m;
    int true_near;
    sim::CachedEvaluator* lookup;  // the table in front of the simulator: no simulation needed
  };

  double j_of(const TerrainContext& t, const Design& d) const { return (*t.table)[static_cast<std::size_t>(design_index(d))]; }

  double best_j(const TerrainContext& t, const std::vector<Design>& ds) const {
    double best = 0;
    for (const Design& d : ds) best = std::max(best, j_of(t, d));
    return best;
  }

  // The run's random emergency constraint: the same for every method on (terrain, run).
  ModuleLimits limits_for(std::uint64_t terrain, int run) const {
    Rng rng(mix_seed(mix_seed(s_.seed, terrain), 0x11A17000 + static_cast<std::uint64_t>(run)));
    return experiments::random_emergency_limits(rng);
  }

  RunRecord record(const std::string& method, const TerrainContext& t, int run, const std::vector<Design>& candidates) const {
    RunRecord r;
    r.method = method;
    r.terrain_seed = t.seed;
    r.run = run;
    std::vector<double> j;
    for (const Design& d : candidates) j.push_back(j_of(t, d));
    r.candidates = static_cast<int>(candidates.size());
    r.max_j_m = best_j(t, candidates);
    r.distinct = experiments::distinct_solutions(candidates, j, r.max_j_m);
    r.near_optimal_found = experiments::distinct_solutions(candidates, j, t.optimum_m);
    r.optimum_m = t.optimum_m;
    r.true_near_optimal = t.true_near;
    r.regret_m = t.optimum_m - r.max_j_m;
    const ModuleLimits limits = limits_for(t.seed, run);
    r.limits = experiments::limits_text(limits);
    for (int i = 0; i < kDesignCount; ++i)
      if (satisfies(design_from_index(i), limits)) r.emergency_optimum_m = std::max(r.emergency_optimum_m, (*t.table)[static_cast<std::size_t>(i)]);
    for (std::size_t i = 0; i < candidates.size() && i < 4; ++i) r.top.push_back(to_string(candidates[i]));
    return r;
  }

  RunRecord query(const std::string& method, const TerrainContext& t, int run) {
    const std::uint64_t seed = mix_seed(mix_seed(s_.seed, t.seed), 0x9E000 + static_cast<std::uint64_t>(run));
    const ModuleLimits limits = limits_for(t.seed, run);
    Rng rng(seed);
    Rng fallback_rng(mix_seed(seed, 0xFA11));
    auto seconds_since = [](std::chrono::steady_clock::time_point a) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    };
    if (method == "random") {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<Design> c = baselines::random_designs(s_.candidates, rng);
      const double q = seconds_since(t0);
      RunRecord r = record(method, t, run, c);
      r.query_s = q;
      r.evaluations = r.candidates;  // random sampling simulates its designs to pick the best
      r.emergency_filter_j_m = best_j(t, experiments::filter_or_fallback(c, limits, fallback_rng));
      std::vector<Design> feasible;
      for (int i = 0; i < s_.candidates; ++i) feasible.push_back(baselines::random_feasible_design(limits, rng));
      r.emergency_constrained_j_m = best_j(t, feasible);
      return r;
    }
    if (method.rfind("ga-", 0) == 0) {
      baselines::GaSearchConfig c;
      c.population = method == "ga-20" ? 20 : 50;
      c.iterations = s_.ga_iterations;
      c.evolution.crowding = method == "ga-crowding";
      baselines::GaSearchResult res = baselines::ga_search(t.terrain, c, *t.lookup, rng);
      std::vector<Design> distinct;
      std::set<int> seen;
      for (int k : gan::rank_order(res.final_population.fitness)) {  // best first
        const Design& d = res.final_population.designs[static_cast<std::size_t>(k)];
        if (seen.insert(design_index(d)).second) distinct.push_back(d);
      }
      RunRecord r = record(method, t, run, distinct);
      r.evaluations = res.distinct_evaluations;
      // The first run on the first terrain is repeated with the real simulator on one core, as
      // the field would run it: its wall time is the search's query time.
      if (t.seed == s_.terrains.front() && run == 0) {
        sim::CachedEvaluator real(std::make_unique<sim::SerialEvaluator>(s_.sim()));
        Rng again(seed);
        const auto t0 = std::chrono::steady_clock::now();
        const baselines::GaSearchResult timed = baselines::ga_search(t.terrain, c, real, again);
        r.query_s = seconds_since(t0);
        const double timed_best = *std::max_element(timed.final_population.fitness.begin(), timed.final_population.fitness.end());
        if (timed_best != r.max_j_m)
          std::fprintf(stderr, "experiment: %s timed run: best J %.6f m from the simulator, %.6f m from the table\n",
                       method.c_str(), timed_best, r.max_j_m);
      }
      return r;
    }
    if (auto g = generators_.find(method); g != generators_.end()) {
      double q = 0;
      const std::vector<Design> c = g->second->propose(t.terrain, s_.candidates, seed, ModuleLimits{}, true, &q);
      RunRecord r = record(method, t, run, c);
      r.query_s = q;
      r.emergency_filter_j_m = best_j(t, experiments::filter_or_fallback(c, limits, fallback_rng));
      r.emergency_constrained_j_m = best_j(t, g->second->propose(t.terrain, s_.candidates, seed, limits, true));
      return r;
    }
    baselines::LearnedBaseline& b = *baselines_.at(method);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Design> c = b.propose(t.terrain, s_.candidates, seed, ModuleLimits{});
    const double q = seconds_since(t0);
    RunRecord r = record(method, t, run, c);
    r.query_s = q;
    r.emergency_filter_j_m = best_j(t, experiments::filter_or_fallback(c, limits, fallback_rng));
    r.emergency_constrained_j_m = best_j(t, b.propose(t.terrain, s_.candidates, seed, limits));
    return r;
  }

  void run_queries() {
    std::set<std::tuple<std::string, std::uint64_t, int>> done;
    for (const RunRecord& r : runs_) done.insert({r.method, r.terrain_seed, r.run});
    std::vector<TerrainContext> contexts;
    std::vector<std::unique_ptr<sim::CachedEvaluator>> lookups;
    for (std::uint64_t seed : s_.terrains) {
      const std::vector<double>& table = tables_.at(seed);
      const Terrain terrain = terrain_from_seed(seed);
      // The tables hold J of every design, so the lookup never simulates (a miss would).
      lookups.push_back(std::make_unique<sim::CachedEvaluator>(std::make_unique<sim::SerialEvaluator>(s_.sim())));
      contexts.push_back({seed, terrain, &table, 0, 0, lookups.back().get()});
    }
    for (auto& c : contexts) {
      for (int i = 0; i < kDesignCount; ++i)
        c.lookup->insert({design_from_index(i), &c.terrain}, {(*c.table)[static_cast<std::size_t>(i)], sim::StopReason::kTimeUp, 0.f});
      c.optimum_m = *std::max_element(c.table->begin(), c.table->end());
      c.true_near = static_cast<int>(std::count_if(c.table->begin(), c.table->end(), [&](double j) { return j >= c.optimum_m - 0.5; }));
    }
    const std::size_t total = kMethods.size() * contexts.size() * static_cast<std::size_t>(s_.runs);
    Progress progress("queries");
    std::size_t n = done.size();
    for (const auto& m : kMethods)
      for (const auto& c : contexts) {
        bool added = false;
        for (int run = 0; run < s_.runs; ++run) {
          if (done.count({m.name, c.seed, run})) continue;
          check_stop();
          runs_.push_back(query(m.name, c, run));
          added = true;
          progress.update(++n, total);
        }
        if (added) save_runs();
      }
    for (const auto& l : lookups)
      if (l->misses() > 0) throw Failure("experiment: a query needed a design missing from the exhaustive tables");
  }

  void save_runs() {
    json a = json::array();
    for (const RunRecord& r : runs_) a.push_back(experiments::to_json(r));
    write_or_fail(out_ / "runs.json", a.dump(1) + "\n");
  }

  // ---- stage 4: the report -------------------------------------------------------------------
  std::vector<std::pair<double, double>> curve(const std::string& name) const {
    // (cumulative simulator evaluations, mean J of the iteration's designs), smoothed over 10 iterations.
    std::vector<std::pair<double, double>> raw;
    long long cumulative = 0;
    const bool robogan = name.rfind("robogan", 0) == 0;
    if (!curves_.count(name)) return raw;
    for (const std::string& row : curves_.at(name)) {
      std::vector<double> f;
      std::stringstream ss(row);
      std::string cell;
      while (std::getline(ss, cell, ',')) f.push_back(std::atof(cell.c_str()));
      if (f.size() < 5) continue;
      // RoboGAN: evaluations per iteration in column 2, generated mean J in 5; baselines:
      // cumulative evaluations in 2, mean J in 3.
      cumulative = robogan ? cumulative + static_cast<long long>(f[1]) : static_cast<long long>(f[1]);
      raw.push_back({static_cast<double>(cumulative), robogan ? f[4] : f[2]});
    }
    std::vector<std::pair<double, double>> smooth;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const std::size_t a = i >= 9 ? i - 9 : 0;
      double sum = 0;
      for (std::size_t k = a; k <= i; ++k) sum += raw[k].second;
      smooth.push_back({raw[i].first, sum / static_cast<double>(i - a + 1)});
    }
    return smooth;
  }

  void write_report() {
    const double wall = previous_s_ + session_s_;
    write_or_fail(out_ / "wall_s", std::to_string(wall) + "\n");
    std::vector<experiments::MethodInfo> methods = kMethods;
    for (auto& m : methods)
      if (auto it = info_.find(m.name); it != info_.end()) {
        m.training_evaluations = it->second.evaluations;
        m.training_wall_s = it->second.wall_s;
        m.training_iterations = it->second.iterations;
      }
    experiments::ReportInputs in;
    in.title = std::string("robogan experiment suite \"paper\"") + (s_.quick ? " (--quick smoke run)" : "");
    in.summary = experiments::summarise(methods, runs_);
    in.runs = runs_;
    in.wall_s = wall;
    double mean_opt = 0;
    for (std::uint64_t seed : s_.terrains) {
      const auto& t = tables_.at(seed);
      const auto best = std::max_element(t.begin(), t.end());
      experiments::TerrainTruth tt;
      tt.seed = seed;
      tt.max_height_m = terrain_from_seed(seed).params.max_height_m;
      tt.optimum_design = to_string(design_from_index(static_cast<int>(best - t.begin())));
      tt.optimum_m = *best;
      tt.near_optimal = static_cast<int>(std::count_if(t.begin(), t.end(), [&](double j) { return j >= *best - 0.5; }));
      in.terrains.push_back(tt);
      mean_opt += *best / static_cast<double>(s_.terrains.size());
    }
    char settings[2048];
    std::snprintf(settings, sizeof settings,
                  "Protocol (paper §V): %zu test terrains (seeds %llu-%llu, never used in training: training terrains have bit 63 of "
                  "their seed set), %d independent runs each, controller `%s`, J = %d episode(s) of %.0f s at dt %.3f s. "
                  "Real-time methods propose %d designs per query; the learned generators answer through the field runtime "
                  "(%d latent samples), Q-learning greedily then epsilon-greedily (epsilon 0.2), random sampling with 10 uniform designs. "
                  "The searches run %d generations from uniform random designs (GA-20 and GA-50: classical GA, population 20 and "
                  "50; GA-crowding: deterministic crowding, population 50). Every design is scored by the terrain's exhaustive "
                  "table (J of all 4096 designs by the same simulator), so regret = optimum - achieved is exact; the searches' "
                  "runtime is measured on the first run of the first terrain with the real simulator on one core. "
                  "Learned methods train on fresh training terrains; their budget is RoboGAN's simulator evaluations (table below; "
                  "RoboGAN-crowding's run stops when it has spent it). "
                  "Distinct solutions: FACTS §2 (delta = 1, epsilon = 0.5 m of the set's best); near-optimal found: the same "
                  "within 0.5 m of the terrain's optimum. Emergency constraints: per (terrain, run) one random module type limited "
                  "to 0-3, the same for every method; \"filter\" keeps the proposals within the limits, else one random feasible "
                  "design (the paper's way); \"constrained query\" asks the method itself under the limits (runtime's exact "
                  "constrained sampler; masked Q-learning; random feasible designs). Figures: mean over runs of the "
                  "terrain-averaged value ± its standard deviation over runs.",
                  s_.terrains.size(), static_cast<unsigned long long>(s_.terrains.front()),
                  static_cast<unsigned long long>(s_.terrains.back()), s_.runs, sim::controller_name(s_.controller),
                  s_.robogan.episodes, s_.robogan.duration_s, s_.robogan.dt_s, s_.candidates, s_.samples, s_.ga_iterations);
    in.settings_md = settings;

    // Pictures.
    std::vector<std::string> labels;
    for (const auto& m : in.summary) labels.push_back(m.info.label);
    auto bars = [&](const std::string& file, const std::string& title, const std::string& y,
                    std::vector<std::pair<std::string, experiments::Stat experiments::MethodSummary::*>> metrics, double ref,
                    const std::string& ref_label) {
      experiments::BarChart chart;
      chart.title = title;
      chart.y_label = y;
      chart.categories = labels;
      chart.reference = ref;
      chart.reference_label = ref_label;
      std::size_t k = 0;
      for (const auto& [name, member] : metrics) {
        experiments::BarSeries series;
        series.name = name;
        series.rgb = metrics.size() > 1 ? experiments::method_colour(7 + k++) : 0x6699cc;
        for (const auto& m : in.summary) {
          series.value.push_back((m.*member).mean);
          series.error.push_back((m.*member).sd);
        }
        chart.series.push_back(series);
      }
      write_or_fail(out_ / file, experiments::bar_chart_png(chart));
      in.pictures.push_back(file);
    };
    using MS = experiments::MethodSummary;
    bars("max_distance.png", "Max distance travelled (best of a query's designs)", "m", {{"max distance", &MS::max_j}}, mean_opt,
         "mean exhaustive optimum");
    bars("distinct.png", "Distinct solutions within 0.5 m of the set's best", "designs", {{"distinct", &MS::distinct}}, experiments::kNaN, "");
    bars("emergency.png", "Max distance under random emergency constraints", "m",
         {{"filter + random fallback", &MS::emergency_filter}, {"constrained query", &MS::emergency_constrained}}, experiments::kNaN, "");
    bars("regret.png", "Regret against the exhaustive optimum", "m", {{"regret", &MS::regret}}, experiments::kNaN, "");

    experiments::LineChart lc;
    lc.title = "Learning curves: mean J of the designs proposed in training";
    lc.x_label = "simulator evaluations";
    lc.y_label = "mean J, m (10-iteration mean)";
    for (std::size_t i = 0; i < kMethods.size(); ++i) {
      const auto pts = curve(kMethods[i].name);
      if (pts.empty()) continue;
      experiments::LineSeries ls;
      ls.name = kMethods[i].label;
      ls.rgb = experiments::method_colour(i);
      for (const auto& [x, y] : pts) ls.x.push_back(x), ls.y.push_back(y);
      lc.series.push_back(ls);
    }
    write_or_fail(out_ / "learning_curves.png", experiments::line_chart_png(lc));
    in.pictures.push_back("learning_curves.png");

    std::vector<experiments::DesignRow> rows;
    for (std::size_t k = 0; k < s_.terrains.size() && k < 4; ++k) {
      const std::uint64_t seed = s_.terrains[k];
      for (const RunRecord& r : runs_)
        if (r.method == "robogan-crowding" && r.terrain_seed == seed && r.run == 0) {
          experiments::DesignRow row;
          row.terrain = terrain_from_seed(seed);
          char cap[160];
          std::snprintf(cap, sizeof cap, "terrain %llu (blocks up to %.3f m): RoboGAN-crowding's first %zu proposals; optimum %.2f m",
                        static_cast<unsigned long long>(seed), row.terrain.params.max_height_m, r.top.size(),
                        in.terrains[k].optimum_m);
          row.caption = cap;
          for (const auto& t : r.top) {
            const Design d = *parse_design(t);
            row.designs.push_back({d, tables_.at(seed)[static_cast<std::size_t>(design_index(d))]});
          }
          rows.push_back(row);
        }
    }
    write_or_fail(out_ / "top_designs.png", experiments::designs_png(rows));
    in.pictures.push_back("top_designs.png");

    const auto claims = experiments::check_claims(in.summary);
    write_or_fail(out_ / "runs.csv", experiments::runs_csv(runs_));
    write_or_fail(out_ / "report.md", experiments::report_markdown(in));
    const json summary = experiments::summary_json(in, claims);
    write_or_fail(out_ / "summary.json", summary.dump(2) + "\n");
    if (as_json_) {
      std::cout << summary.dump() << "\n";
    } else {
      std::printf("%-18s %14s %10s %14s %10s %12s\n", "method", "max J (m)", "distinct", "emergency (m)", "regret", "query");
      for (const auto& m : in.summary)
        std::printf("%-18s %7.2f ± %4.2f %10.1f %14.2f %10.2f %12.3g s\n", m.info.name.c_str(), m.max_j.mean, m.max_j.sd,
                    m.distinct.mean, m.emergency_filter.mean, m.regret.mean, m.query_s_median);
      for (const auto& c : claims) std::printf("%s: %s (%s)\n", c.held ? "held" : "NOT held", c.text.c_str(), c.evidence.c_str());
      std::printf("report: %s (%.0f s)\n", (out_ / "report.md").c_str(), wall);
    }
  }

  struct Trained {
    long long evaluations = 0;
    double wall_s = 0;
    int iterations = 0;
  };

  Suite s_;
  fs::path out_, truth_dir_;
  bool as_json_;
  const std::atomic<bool>& stop_;
  std::map<std::uint64_t, std::vector<double>> tables_;
  std::map<std::string, Trained> info_;
  std::map<std::string, std::vector<std::string>> curves_;
  std::map<std::string, std::unique_ptr<experiments::GeneratorProposer>> generators_;
  std::map<std::string, std::unique_ptr<baselines::LearnedBaseline>> baselines_;
  std::vector<RunRecord> runs_;
  double previous_s_ = 0, session_s_ = 0;
};

struct ExperimentCmd {
  std::string suite = "paper", out, ground_truth, controller = "tripod", terrain_seeds;
  bool quick = false, as_json = false;
  int runs = 0, threads = 0;
  std::uint64_t seed = 1;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("experiment",
                                 "Run every method of the paper's tables on unseen terrains against their exhaustive optimum; "
                                 "writes CSV, JSON and report.md with pictures into --out. Resumable: run it again to continue.");
    c->add_option("--suite", suite, "which comparison: paper (Tables I and II, §V-D)")->check(CLI::IsMember({"paper"}));
    c->add_flag("--quick", quick, "smoke run of a few minutes: 2 terrains, 2 runs, short episodes, tiny training budgets");
    c->add_option("--out", out, "directory for the results, training runs and report")->required();
    c->add_option("--ground-truth", ground_truth, "directory of exhaustive tables (default: OUT/ground-truth); missing ones are computed there");
    c->add_option("--controller", controller, "the robots' controller (paper §V-D): tripod, the hand-crafted gait")
        ->check(CLI::IsMember({"tripod"}));
    c->add_option("--terrain-seeds", terrain_seeds, "test terrains (default 1001-1010; --quick: 1001-1002)");
    c->add_option("--runs", runs, "independent runs per method and terrain (default 20; --quick: 2)")->check(CLI::Range(1, 1000));
    c->add_option("--seed", seed, "seed of every random choice of the suite");
    c->add_option("--threads", threads, "simulation worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    c->add_flag("--json", as_json, "print the summary as JSON");
    c->callback([this] { run(); });
  }

  void run() {
    Suite s;
    s.quick = quick;
    s.seed = seed;
    s.threads = threads;
    s.controller = *sim::parse_controller(controller);
    s.robogan = *gan::preset_config(quick ? "quick" : "default");
    s.robogan.seed = seed;
    if (quick) {
      // Smoke-sized: what it checks is that every stage and method runs, not the paper's numbers.
      s.robogan.iterations = 6;
      s.robogan.duration_s = 3.0;
      s.robogan.checkpoint_every = 2;
      s.runs = 2;
      s.terrains = {1001, 1002};
    } else {
      for (std::uint64_t t = 1001; t <= 1010; ++t) s.terrains.push_back(t);
    }
    if (!terrain_seeds.empty()) s.terrains = parse_seed_range(terrain_seeds, "--terrain-seeds");
    if (runs > 0) s.runs = runs;
    const fs::path dir(out);
    SuiteRunner(s, dir, ground_truth.empty() ? dir / "ground-truth" : fs::path(ground_truth), as_json).run();
  }
};

}  // namespace

void add_experiment_command(CLI::App& app) {
  static ExperimentCmd cmd;
  cmd.add(app);
}

}  // namespace robogan::cli
