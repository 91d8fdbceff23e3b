#include "experiments/suite_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <tuple>

#include "baselines/learned_baseline.hpp"
#include "cli/common.hpp"
#include "cli/ground_truth.hpp"
#include "cli/progress.hpp"
#include "experiments/emergency_quality.hpp"
#include "experiments/plots.hpp"
#include "experiments/render.hpp"
#include "experiments/solution_metrics.hpp"
#include "experiments/suite_methods.hpp"
#include "robogan/atomic_file.hpp"

namespace robogan::experiments {

namespace fs = std::filesystem;
using cli::Failure;
using nlohmann::json;

sim::SimConfig SuiteSettings::sim() const { return robogan.sim_config(); }

std::string SuiteSettings::controller_label() const {
  return std::string(sim::controller_name(robogan.controller)) + (robogan.policy_hash.empty() ? "" : " " + robogan.policy_hash);
}

json SuiteSettings::to_json() const {
  json j{{"suite", "paper"},          {"quick", quick},     {"terrains", terrains},
              {"validation_terrains", validation_terrains}, {"train_seeds", train_seeds},
              {"runs", runs},              {"candidates", candidates}, {"samples", samples},
              {"ga_iterations", ga_iterations}, {"controller", controller_label()}, {"seed", seed},
              {"robogan", json::parse(gan::config_to_json(robogan))}};
  if (robogan_head) j["robogan_head"] = true;  // only when set: suites from before the option continue
  if (hedge > 0) j["hedge"] = hedge;
  return j;
}

SuiteSettings paper_suite(bool quick, std::uint64_t seed) {
  SuiteSettings s;
  s.quick = quick;
  s.seed = seed;
  s.robogan = *gan::preset_config(quick ? "quick" : "default");
  s.robogan.seed = seed;
  const int terrains = quick ? 2 : 10;
  for (int k = 0; k < terrains; ++k) s.terrains.push_back(kFirstTestTerrain + static_cast<std::uint64_t>(k));
  const int validation = quick ? 1 : 15;
  for (int k = 0; k < validation; ++k) s.validation_terrains.push_back(kFirstValidationTerrain + static_cast<std::uint64_t>(k));
  s.robogan.iterations = kSuiteIterations;
  if (quick) {
    s.robogan.iterations = 6;
    s.robogan.duration_s = 3.0;
    s.robogan.checkpoint_every = 2;
    s.runs = 2;
  }
  return s;
}

namespace {

// Stream tags mixed with the suite seed, the terrain and the run, so that each random choice has
// its own stream and one more draw in one leaves the others as they were. Any values would do;
// these are the ones every published figure was drawn with.
constexpr std::uint64_t kLimitsStream = 0x11A17000;  // + run: the run's emergency constraint, the same for every method
constexpr std::uint64_t kQueryStream = 0x9E000;      // + run: the method's query
constexpr std::uint64_t kFallbackStream = 0xFA11;    // the emergency filter's random fallback, apart from the query's draws
constexpr std::uint64_t kKitFallbackStream = 0xFA12; // the inventory filter's, apart from the emergency filter's
constexpr std::uint64_t kKitStream = 0x1C17000;      // + run: the run's random inventory, the same for every method

constexpr std::size_t kTopKept = 4;         // candidates a record keeps: top_design_<seed>.png draws their best
constexpr std::size_t kCurveWindow = 10;    // learning curves: mean over this many iterations
constexpr std::size_t kPicturedTerrains = 4;
// top_design_<seed>.png: the paper's method's proposals.
constexpr std::string_view kPicturedMethod = "robogan-crowding";

class SuiteRunner {
 public:
  SuiteRunner(const SuiteSettings& s, fs::path out, fs::path truth_dir)
      : s_(s), out_(std::move(out)), truth_dir_(std::move(truth_dir)), stop_(cli::stop_on_signals()) {}

  SuiteResult run() {
    t0_ = std::chrono::steady_clock::now();
    prepare_out_dir();
    try {
      ground_truth();
      save_wall();
      make_methods();
      run_queries();
    } catch (...) {  // stopped (SIGINT, SIGTERM) or failed: the session's time still counts
      try {
        save_wall();
      } catch (...) {
      }
      throw;
    }
    return write_report();
  }

 private:
  void prepare_out_dir() {
    std::error_code ec;
    fs::create_directories(out_ / "train", ec);
    if (ec) throw Failure("--out " + out_.string() + ": " + ec.message());
    lock_ = cli::lock_run_dir(out_, "experiment");
    const fs::path settings = out_ / "suite.json";
    if (fs::exists(settings)) {
      json theirs;
      try {
        theirs = json::parse(cli::read_or_fail(settings, "suite settings"));
      } catch (const json::exception&) {
        throw Failure("suite settings " + settings.string() + ": not valid JSON");
      }
      if (theirs != s_.to_json())
        throw cli::UsageError("--out " + out_.string() +
                              " holds a suite with other settings (its suite.json): choose another --out, or repeat its options");
    } else {
      cli::write_or_fail(settings, cli::json_text(s_.to_json(), 2) + "\n");
    }
    const fs::path runs = out_ / "runs.json";
    if (fs::exists(runs)) {
      try {
        for (const json& j : json::parse(cli::read_or_fail(runs, "runs"))) runs_.push_back(run_from_json(j));
      } catch (const json::exception& e) {
        throw Failure("runs " + runs.string() + ": damaged (" + e.what() + "); remove it to redo the queries");
      }
    }
    if (fs::exists(out_ / "wall_s")) previous_s_ = std::atof(cli::read_or_fail(out_ / "wall_s", "suite wall time").c_str());
    // What a kill -9 inside an atomic write left behind, in the suite's own directories only: a
    // truth_dir elsewhere is not ours. Even our own may be shared (another command's
    // --ground-truth OUT/ground-truth, writing a table now): only temporaries an hour old go.
    remove_interrupted_writes(out_);
    if (truth_dir_ == out_ / "ground-truth") remove_interrupted_writes(truth_dir_, std::chrono::hours(1));
    for (const auto& entry : fs::recursive_directory_iterator(out_ / "train", ec)) {  // train/<method>/seed-<k>
      if (entry.is_directory()) remove_interrupted_writes(entry.path());
    }
  }

  // ---- stage 1: exhaustive optimum of every test terrain --------------------------------------
  void ground_truth() {
    std::unique_ptr<sim::Evaluator> pool;  // only when a table must be computed
    auto lazy_pool = [&]() -> sim::Evaluator& {
      if (!pool) pool = cli::make_batch_evaluator(s_.sim(), s_.threads);
      return *pool;
    };
    auto load = [&](std::uint64_t seed) {
      throw_if_stopped(stop_, out_);
      TestTerrain t;
      t.seed = seed;
      t.terrain = terrain_from_seed(seed);
      t.table = cli::exhaustive_table(truth_dir_.string(), seed, s_.robogan, t.terrain, lazy_pool);
      t.optimum_m = *std::max_element(t.table.begin(), t.table.end());
      t.near_optimal = count_near_optimal(t.table, t.optimum_m);
      // The table holds J of every design, so the lookup never simulates (a miss would).
      t.lookup = std::make_unique<sim::CachedEvaluator>(std::make_unique<sim::SerialEvaluator>(s_.sim()));
      for (int i = 0; i < kDesignCount; ++i)
        t.lookup->insert({design_from_index(i), &t.terrain}, {t.table[static_cast<std::size_t>(i)], sim::StopReason::kTimeUp, 0.f});
      return t;
    };
    for (std::uint64_t seed : s_.terrains) terrains_.push_back(load(seed));
    for (std::uint64_t seed : s_.validation_terrains) validation_.push_back(load(seed));
    // Searches are timed on one test terrain, the one of median block height: a simulation's time
    // depends on its contacts, and the first terrain need not be typical.
    std::vector<const TestTerrain*> by_height;
    for (const TestTerrain& t : terrains_) by_height.push_back(&t);
    std::stable_sort(by_height.begin(), by_height.end(),
                     [](const TestTerrain* a, const TestTerrain* b) { return a->terrain.params.max_height_m < b->terrain.params.max_height_m; });
    timed_terrain_ = by_height[(by_height.size() - 1) / 2]->seed;
  }

  // ---- stage 2: training (in the factories) --------------------------------------------------
  // Per training seed k: RoboGAN first, whose evaluations are seed k's budget, then the others;
  // a method that does not learn is made once.
  void make_methods() {
    const std::size_t first = static_cast<std::size_t>(find_method(kBudgetMethod) - kMethods.data());
    auto make = [&](std::size_t i, int k, long long budget) {
      methods_[i].push_back(kMethods[i].make({kMethods[i].name, s_, out_, budget, stop_, k, validation_, [this]() -> sim::Evaluator& {
        if (!simulator_) simulator_ = std::make_unique<sim::CachedEvaluator>(cli::make_batch_evaluator(s_.sim(), s_.threads));
        return *simulator_;
      }}));
      save_wall();
    };
    for (int k = 0; k < s_.train_seeds; ++k) {
      make(first, k, 0);
      const long long budget = methods_[first].back()->training->evaluations;
      for (std::size_t i = 0; i < kMethods.size(); ++i)
        if (i != first && (kMethods[i].learned || k == 0)) make(i, k, budget);
    }
  }

  // ---- stage 3: the queries ------------------------------------------------------------------
  // The run's random emergency constraint: the same for every method on (terrain, run).
  ModuleLimits limits_for(std::uint64_t terrain, int run) const {
    Rng rng(mix_seed(mix_seed(s_.seed, terrain), kLimitsStream + static_cast<std::uint64_t>(run)));
    return random_emergency_limits(rng);
  }
  // The run's random inventory as the emergency-answers figures draw them: the limited kinds in
  // turn by run, the same for every method on (terrain, run).
  ModuleLimits kit_for(std::uint64_t terrain, int run) const {
    constexpr auto kLimited = std::span(gan::kInventoryKinds).subspan(1);
    Rng rng(mix_seed(mix_seed(s_.seed, terrain), kKitStream + static_cast<std::uint64_t>(run)));
    return gan::draw_inventory(kLimited[static_cast<std::size_t>(run) % kLimited.size()], rng);
  }

  RunRecord query(std::size_t method, int train_seed, const TestTerrain& t, int run) {
    Query q;
    q.seed = mix_seed(mix_seed(s_.seed, t.seed), kQueryStream + static_cast<std::uint64_t>(run));
    q.limits = {limits_for(t.seed, run), kit_for(t.seed, run)};
    q.timed = t.seed == timed_terrain_ && run == 0;  // searches: the first run on the median terrain
    q.hedge = s_.hedge;
    const Answer a = methods_[method][static_cast<std::size_t>(train_seed)]->query(t, q);
    const std::vector<Design>& c = a.candidates;
    RunRecord r;
    r.method = kMethods[method].name;
    r.train_seed = train_seed;
    r.terrain_seed = t.seed;
    r.run = run;
    std::vector<double> j;
    for (const Design& d : c) j.push_back(j_of(t, d));
    r.candidates = static_cast<int>(c.size());
    r.max_j_m = best_j(t, c);
    r.distinct = distinct_solutions(c, j, r.max_j_m);
    r.near_optimal_found = distinct_solutions(c, j, t.optimum_m);
    r.optimum_m = t.optimum_m;
    r.true_near_optimal = t.near_optimal;
    r.regret_m = t.optimum_m - r.max_j_m;
    r.limits = limits_text(q.limits[0]);
    r.emergency_optimum_m = constrained_optimum(t.table, q.limits[0]);
    r.kit_limits = limits_text(q.limits[1]);
    r.kit_optimum_m = constrained_optimum(t.table, q.limits[1]);
    for (std::size_t i = 0; i < c.size() && i < kTopKept; ++i) r.top.push_back(to_string(c[i]));
    r.query_s = a.query_s;
    r.evaluations = a.evaluations;
    if (!a.constrained.empty()) {
      Rng fallback_rng(mix_seed(q.seed, kFallbackStream)), kit_fallback_rng(mix_seed(q.seed, kKitFallbackStream));
      r.emergency_filter_j_m = best_j(t, filter_or_fallback(c, q.limits[0], fallback_rng));
      r.emergency_constrained_j_m = best_j(t, a.constrained[0]);
      r.kit_filter_j_m = best_j(t, filter_or_fallback(c, q.limits[1], kit_fallback_rng));
      r.kit_constrained_j_m = best_j(t, a.constrained[1]);
    }
    return r;
  }

  void run_queries() {
    std::set<std::tuple<std::string, int, std::uint64_t, int>> done;
    for (const RunRecord& r : runs_) done.insert({r.method, r.train_seed, r.terrain_seed, r.run});
    std::size_t total = 0;
    for (const auto& seeds : methods_) total += seeds.size() * terrains_.size() * static_cast<std::size_t>(s_.runs);
    cli::Progress progress("queries");
    std::size_t n = done.size();
    for (std::size_t m = 0; m < kMethods.size(); ++m)
      for (int k = 0; k < static_cast<int>(methods_[m].size()); ++k)
        for (const TestTerrain& t : terrains_) {
          bool added = false;
          for (int run = 0; run < s_.runs; ++run) {
            if (done.count({std::string(kMethods[m].name), k, t.seed, run})) continue;
            throw_if_stopped(stop_, out_);
            runs_.push_back(query(m, k, t, run));
            added = true;
            progress.update(++n, total);
          }
          if (added) save_runs();
        }
    for (const TestTerrain& t : terrains_)
      if (t.lookup->misses() > 0) throw Failure("experiment: a query needed a design missing from the exhaustive tables");
  }

  void save_runs() {
    json a = json::array();
    for (const RunRecord& r : runs_) a.push_back(experiments::to_json(r));
    cli::write_or_fail(out_ / "runs.json", cli::json_text(a, 1) + "\n");
  }

  // ---- stage 4: the report -------------------------------------------------------------------
  // (cumulative simulator evaluations, mean J of the iteration's designs over kCurveWindow iterations)
  static std::vector<std::pair<double, double>> curve(const Training& training) {
    const std::vector<TrainingMetricsRow> rows = read_training_metrics(training.metrics_csv);
    std::vector<std::pair<double, double>> smooth;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::size_t a = i + 1 >= kCurveWindow ? i + 1 - kCurveWindow : 0;
      double sum = 0;
      for (std::size_t k = a; k <= i; ++k) sum += rows[k].mean_j_m;
      smooth.push_back({static_cast<double>(rows[i].evaluations), sum / static_cast<double>(i - a + 1)});
    }
    return smooth;
  }

  void pictures(ReportInputs& in, double mean_optimum_m) {
    std::vector<std::string> labels;
    for (const auto& m : in.summary) labels.push_back(m.info.label);
    auto bars = [&](const std::string& file, const std::string& title, const std::string& y,
                    std::vector<std::pair<std::string, Stat MethodSummary::*>> metrics, double ref, const std::string& ref_label) {
      BarChart chart;
      chart.title = title;
      chart.y_label = y;
      chart.categories = labels;
      chart.reference = ref;
      chart.reference_label = ref_label;
      std::size_t k = 0;
      for (const auto& [name, member] : metrics) {
        BarSeries series;
        series.name = name;
        series.rgb = metrics.size() > 1 ? method_colour(7 + k++) : 0x6699cc;
        for (const auto& m : in.summary) {
          series.value.push_back((m.*member).mean);
          series.error.push_back((m.*member).sd);
        }
        chart.series.push_back(series);
      }
      cli::write_or_fail(out_ / file, bar_chart_png(chart));
      in.pictures.push_back(file);
    };
    using MS = MethodSummary;
    char near[32];
    std::snprintf(near, sizeof near, "%g", kNearOptimal_m);
    bars("max_distance.png", "Max distance travelled (best of a query's designs)", "m", {{"max distance", &MS::max_j}}, mean_optimum_m,
         "mean exhaustive optimum");
    bars("distinct.png", std::string("Distinct solutions within ") + near + " m of the set's best", "designs", {{"distinct", &MS::distinct}},
         kNaN, "");
    bars("emergency.png", "Max distance under random emergency constraints", "m",
         {{"filter + random fallback", &MS::emergency_filter},
          {"constrained query", &MS::emergency_constrained},
          {"random inventory, constrained query", &MS::kit_constrained}},
         kNaN, "");
    bars("regret.png", "Regret against the exhaustive optimum", "m", {{"regret", &MS::regret}}, kNaN, "");

    LineChart lc;
    lc.title = "Learning curves: mean J of the designs proposed in training";
    lc.x_label = "simulator evaluations";
    lc.y_label = "mean J, m (10-iteration mean)";
    for (std::size_t i = 0; i < kMethods.size(); ++i) {
      if (!methods_[i].front()->training) continue;
      const auto pts = curve(*methods_[i].front()->training);  // the first training seed's
      if (pts.empty()) continue;
      LineSeries ls;
      ls.name = kMethods[i].label;
      ls.rgb = method_colour(i);
      for (const auto& [x, y] : pts) ls.x.push_back(x), ls.y.push_back(y);
      lc.series.push_back(ls);
    }
    cli::write_or_fail(out_ / "learning_curves.png", line_chart_png(lc));
    in.pictures.push_back("learning_curves.png");

    // The best of the pictured method's first proposals on each pictured terrain, moving
    // (render.hpp: the same picture as robogan-train render draws).
    for (std::size_t k = 0; k < terrains_.size() && k < kPicturedTerrains; ++k) {
      const TestTerrain& t = terrains_[k];
      for (const RunRecord& r : runs_) {
        if (r.method != kPicturedMethod || r.terrain_seed != t.seed || r.run != 0 || r.train_seed != 0 || r.top.empty())
          continue;  // one picture per terrain: training seed 0's first run
        Design best = *parse_design(r.top.front());
        for (const auto& name : r.top)
          if (j_of(t, *parse_design(name)) > j_of(t, best)) best = *parse_design(name);
        RenderRequest req;
        req.design = best;
        req.terrain = t.terrain;
        char label[160];
        std::snprintf(label, sizeof label, "terrain %llu (%s's best of its first %zu proposals; optimum %.2f m)",
                      static_cast<unsigned long long>(t.seed), std::string(find_method(kPicturedMethod)->label).c_str(), r.top.size(),
                      t.optimum_m);
        req.terrain_label = label;
        req.config = s_.sim();
        const std::string file = "top_design_" + std::to_string(t.seed) + ".png";
        cli::write_or_fail(out_ / file, render_episode(req).png);
        in.pictures.push_back(file);
      }
    }
  }

  // The suite's wall time over all its sessions, saved after every stage and when a session stops,
  // so that only a kill -9 loses time (back to the last finished stage).
  double save_wall() {
    const double wall = previous_s_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    cli::write_or_fail(out_ / "wall_s", std::to_string(wall) + "\n");
    return wall;
  }

  SuiteResult write_report() {
    std::vector<MethodInfo> methods;
    for (std::size_t i = 0; i < kMethods.size(); ++i) {
      MethodInfo m{std::string(kMethods[i].name), std::string(kMethods[i].label), kMethods[i].kind == MethodKind::kRealTime};
      for (const auto& method : methods_[i])
        if (const auto& t = method->training)
          m.trainings.push_back({t->evaluations, t->wall_s, t->iterations, t->chosen_iteration, t->chosen_score,
                                 failed_evaluations(read_training_metrics(t->metrics_csv))});
      methods.push_back(m);
    }
    ReportInputs in;
    in.protocol = {.quick = s_.quick,
                   .runs = s_.runs,
                   .controller = s_.controller_label(),
                   .episodes = s_.robogan.episodes,
                   .duration_s = s_.robogan.duration_s,
                   .dt_s = s_.robogan.dt_s,
                   .candidates = s_.candidates,
                   .samples = s_.samples,
                   .ga_iterations = s_.ga_iterations,
                   .q_query_epsilon = baselines::BaselineConfig{}.q_query_epsilon,
                   .train_seeds = s_.train_seeds,
                   .robogan_iterations = s_.robogan.iterations,
                   .robogan_head = s_.robogan_head,
                   .hedge = s_.hedge,
                   .validation_terrains = s_.validation_terrains};
    in.summary = summarise(methods, runs_);
    in.runs = runs_;
    double mean_optimum_m = 0;
    for (const TestTerrain& t : terrains_) {
      const auto best = std::max_element(t.table.begin(), t.table.end());
      in.terrains.push_back({t.seed, t.terrain.params.max_height_m, to_string(design_from_index(static_cast<int>(best - t.table.begin()))),
                             t.optimum_m, t.near_optimal});
      mean_optimum_m += t.optimum_m / static_cast<double>(terrains_.size());
    }
    pictures(in, mean_optimum_m);
    const double wall = save_wall();  // the pictures' simulations counted in
    in.wall_s = wall;

    SuiteResult result;
    result.claims = check_claims(in.summary);
    cli::write_or_fail(out_ / "runs.csv", runs_csv(runs_));
    result.report = out_ / "report.md";
    cli::write_or_fail(result.report, report_markdown(in));
    result.summary = summary_json(in, result.claims);
    cli::write_or_fail(out_ / "summary.json", cli::json_text(result.summary, 2) + "\n");
    result.methods = in.summary;
    result.wall_s = wall;
    return result;
  }

  const SuiteSettings& s_;
  fs::path out_, truth_dir_;
  DirLock lock_;  // on out_, from before its first write until the suite ends
  const std::atomic<bool>& stop_;
  std::vector<TestTerrain> terrains_;
  std::vector<TestTerrain> validation_;
  std::uint64_t timed_terrain_ = 0;  // the test terrain the searches are timed on
  std::unique_ptr<sim::CachedEvaluator> simulator_;  // the training runs' shared simulator and J cache
  // As kMethods; per method one instance per training seed (one for a method that does not learn).
  std::vector<std::vector<std::unique_ptr<SuiteMethod>>> methods_ = std::vector<std::vector<std::unique_ptr<SuiteMethod>>>(kMethods.size());
  std::vector<RunRecord> runs_;
  double previous_s_ = 0;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

SuiteResult run_suite(const SuiteSettings& s, const fs::path& out, const fs::path& truth_dir) {
  return SuiteRunner(s, out, truth_dir).run();
}

}  // namespace robogan::experiments
