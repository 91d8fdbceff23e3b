// robogan-train: the offline trainer's command line.
//   terrain     make a terrain file
//   eval        J of one design on one terrain
//   exhaustive  all 4096 designs on one terrain, ranked
//   fidelity    ranking at the shipped step against a 4x finer dWorldStep reference
//   landscape, sweep: what the terrains ask for (landscape_command.cpp, sweep_command.cpp)
//   train, export, quality: see training_commands.cpp
//   urdf, render: see robot_commands.cpp
// Exit codes: 0 success, 1 failure, 2 usage error.
#include <csignal>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>

#include "common.hpp"
#include "gan/evolution.hpp"
#include "progress.hpp"
#include "robogan/atomic_file.hpp"
#include "robogan/random.hpp"
#include "robogan/terrain_file.hpp"
#include "sim/evaluator.hpp"
#include "sim/rank_correlation.hpp"
#ifdef ROBOGAN_HAVE_MPI
#include "sim/mpi_evaluator.hpp"
#endif

namespace {

using namespace robogan;
using namespace robogan::cli;
using nlohmann::json;

json result_json(const Design& d, const sim::EvalResult& r) {
  return {{"design", to_string(d)},
          {"distance_m", r.distance_m},
          {"stop", sim::stop_reason_name(r.reason)},
          {"sim_time_s", r.sim_time_s}};
}

// ---- terrain ----------------------------------------------------------------------------
struct TerrainCmd {
  std::uint64_t seed = 0;
  std::optional<double> max_height_m, spacing_m;
  bool flat = false, as_json = false;
  std::string out;
  void add(CLI::App& app) {
    auto* c = app.add_subcommand("terrain", "Make a terrain file. Parameters not given are drawn from the "
                                            "training distribution with --seed, as --terrain-seed does.");
    c->add_option("--seed", seed, "seed for the parameters and the block layout");
    auto* height = c->add_option("--max-height", max_height_m, "highest block, m")->check(CLI::Range(0.0, 2.0));
    auto* spacing = c->add_option("--spacing", spacing_m, "minimum distance between block centres, m")->check(CLI::Range(0.05, 10.0));
    c->add_flag("--flat", flat, "no blocks")->excludes(height)->excludes(spacing);
    c->add_option("--out", out, "terrain file to write")->required();
    c->add_flag("--json", as_json, "print a JSON summary");
    c->callback([this] { run(); });
  }
  void run() {
    TerrainParams p = draw_terrain_params(seed);
    if (max_height_m) p.max_height_m = *max_height_m;
    if (spacing_m) p.min_spacing_m = *spacing_m;
    p.flat = flat;
    const Terrain t = generate_terrain(p);
    write_or_fail(out, terrain_to_json(t));
    if (as_json) {
      std::cout << json_text(json{{"file", out}, {"blocks", t.blocks.size()}, {"flat", p.flat}, {"max_height_m", p.max_height_m},
                        {"min_spacing_m", p.min_spacing_m}, {"terrain_id", terrain_id(t)}})
                << "\n";
    } else if (p.flat) {
      std::printf("%s: flat, no blocks\n", out.c_str());
    } else {
      std::printf("%s: %zu blocks, max height %.3f m, spacing %.2f m\n", out.c_str(), t.blocks.size(),
                  p.max_height_m, p.min_spacing_m);
    }
  }
};

// ---- eval -------------------------------------------------------------------------------
struct EvalCmd {
  std::string design;
  TerrainChoice terrain;
  SimOptions sim;
  bool as_json = false;
  void add(CLI::App& app) {
    auto* c = app.add_subcommand("eval", "Simulate one design on one terrain: J = forward distance, m.");
    c->add_option("--design", design, "six letters of n l w b, ports 0-5 (README)")->required();
    terrain.add_to(c);
    sim.add_to(c);
    c->add_flag("--json", as_json, "machine-readable output");
    c->callback([this] { run(); });
  }
  void run() {
    const Design d = parse_design_or_throw(design, "--design");
    const Terrain t = terrain.load();
    sim::ProcessPoolEvaluator pool(sim.config(), 1);  // a crash in ODE cannot take this process down
    const sim::EvalJob job{d, &t};
    const sim::EvalResult r = pool.evaluate({&job, 1})[0];
    if (as_json) std::cout << json_text(result_json(d, r)) << "\n";
    else std::printf("%s  %.3f m  %s after %.1f s\n", design.c_str(), r.distance_m, sim::stop_reason_name(r.reason), r.sim_time_s);
    if (sim::is_failure(r.reason)) throw Failure("design " + design + ": evaluation failed (" + sim::stop_reason_name(r.reason) + ")");
  }
};

// ---- exhaustive -------------------------------------------------------------------------
struct ExhaustiveCmd {
  TerrainChoice terrain;
  SimOptions sim;
  int threads = 0;
  int top = 10;
  bool as_json = false;
  std::string csv;
  void add(CLI::App& app) {
    auto* c = app.add_subcommand("exhaustive", "Simulate all 4096 designs on one terrain, best first.");
    terrain.add_to(c);
    sim.add_to(c);
    c->add_option("--threads", threads, "worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    c->add_option("--top", top, "designs to show (0 = all)")->check(CLI::Range(0, kDesignCount));
    c->add_flag("--json", as_json, "machine-readable output");
    c->add_option("--out", csv, "write the full ranking as CSV");
    c->callback([this] { run(); });
  }
  void run() {
    const Terrain t = terrain.load();
    check_output_path(csv, "--out");
    if (!csv.empty()) {  // an earlier run's write of this file killed mid-way; an hour old, so not a running one's
      const std::filesystem::path out(csv);
      remove_interrupted_writes(out.parent_path().empty() ? "." : out.parent_path().string(), std::chrono::hours(1),
                                out.filename().string() + ".tmp.");
    }
    std::vector<sim::EvalJob> jobs;
    for (int i = 0; i < kDesignCount; ++i) jobs.push_back({design_from_index(i), &t});
    const auto pool = make_batch_evaluator(sim.config(), threads);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<sim::EvalResult> res;
    {
      cli::Progress progress("exhaustive");
      res = pool->evaluate(jobs, [&](std::size_t d, std::size_t n) { progress.update(d, n); });
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<double> j(kDesignCount);
    for (std::size_t i = 0; i < j.size(); ++i) j[i] = res[i].distance_m;
    const std::vector<int> order = gan::rank_order(j);  // best first, ties by design index, as the tables
    const int failures = static_cast<int>(std::count_if(res.begin(), res.end(), [](const sim::EvalResult& r) { return sim::is_failure(r.reason); }));
    const int shown = top == 0 ? kDesignCount : top;
    if (as_json) {
      json ranking = json::array();
      for (int k = 0; k < shown; ++k) {
        const int i = order[static_cast<std::size_t>(k)];
        ranking.push_back({{"design", to_string(design_from_index(i))}, {"distance_m", res[static_cast<std::size_t>(i)].distance_m}});
      }
      std::cout << json_text(json{{"terrain", terrain.describe()}, {"terrain_id", terrain_id(t)}, {"evaluations", kDesignCount},
                        {"failures", failures}, {"seconds", seconds}, {"threads", pool->workers()}, {"ranking", ranking}})
                << "\n";
    } else {
      std::printf("%d designs on %s in %.1f s with %d workers (%d failed)\n", kDesignCount, terrain.describe().c_str(),
                  seconds, pool->workers(), failures);
      for (int k = 0; k < shown; ++k) {
        const int i = order[static_cast<std::size_t>(k)];
        std::printf("%4d  %s  %7.3f m  %s\n", k + 1, to_string(design_from_index(i)).c_str(), res[static_cast<std::size_t>(i)].distance_m,
                    sim::stop_reason_name(res[static_cast<std::size_t>(i)].reason));
      }
    }
    // After the ranking is shown: a failed --out write (a full disk) does not hide minutes of work.
    // The CSV is written even with a failed job (its stop column says so, and no ground-truth
    // reader takes it), so the other 4095 measurements are kept.
    std::fflush(stdout);
    if (!csv.empty()) write_or_fail(csv, exhaustive_csv(res, order, sim::j_identity(sim.config())));
    refuse_worker_failures(jobs, res, "exhaustive");
  }
};

// ---- fidelity ---------------------------------------------------------------------------
struct FidelityCmd {
  int designs = 200;
  std::vector<std::string> terrain_seed_items{"1-3"};  // "1 2 3" (as before) or "1-3", "1,5"
  std::uint64_t seed = 1;
  int threads = 0;
  int refine = 4;
  int reference_episodes = 0;  // 0: as --episodes
  double min_rho = 0.9;
  double min_top_ratio = 0.97;
  bool as_json = false;
  std::string csv;
  SimOptions sim;
  void add(CLI::App& app) {
    auto* c = app.add_subcommand("fidelity", "Rank random designs at the shipped step and against a finer "
                                             "dWorldStep reference; fails when Spearman's rho < --min-rho.");
    c->add_option("--designs", designs, "designs per terrain, sampled without repetition")->check(CLI::Range(2, kDesignCount));
    c->add_option("--terrain-seeds", terrain_seed_items, "terrains, e.g. 1-3, 1,5 or 1 2 3 (default 1-3)");
    c->add_option("--seed", seed, "seed for the design sample");
    c->add_option("--threads", threads, "worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    c->add_option("--refine", refine, "reference step = shipped step / refine")->check(CLI::Range(1, 64));
    c->add_option("--reference-episodes", reference_episodes,
                  "episodes averaged per reference J (default: as --episodes); more asks whether a cheap J ranks like an accurate one")
        ->check(CLI::IsMember({1, 2, 4, 8}));
    c->add_option("--min-rho", min_rho, "lowest acceptable rank correlation")->check(CLI::Range(-1.0, 1.0));
    c->add_option("--min-top-ratio", min_top_ratio,
                  "lowest acceptable reference J of the shipped step's first choice over the reference's best")
        ->check(CLI::Range(0.0, 1.0));
    sim.add_to(c);
    c->add_flag("--json", as_json, "machine-readable output");
    c->add_option("--out", csv, "write every design's J at both steps as CSV (also when the rule fails: the measurement is the result)");
    c->callback([this] { run(); });
  }
  void run() {
    check_output_path(csv, "--out");
    const sim::SimConfig shipped = sim.config();
    sim::SimConfig reference = shipped;
    reference.dt_s = shipped.dt_s / refine;
    reference.stepper = sim::Stepper::kAccurate;
    const int ref_episodes = reference_episodes > 0 ? reference_episodes : sim.episodes;
    sim::set_episodes(reference, ref_episodes);
    // Sample designs without repetition (partial Fisher-Yates).
    std::vector<int> pool_idx(kDesignCount);
    std::iota(pool_idx.begin(), pool_idx.end(), 0);
    Rng rng(mix_seed(seed, 0xf1de));
    for (int i = 0; i < designs; ++i) {
      std::swap(pool_idx[static_cast<std::size_t>(i)], pool_idx[static_cast<std::size_t>(i) + rng.below(static_cast<std::uint32_t>(kDesignCount - i))]);
    }
    std::string seeds_text;
    for (const std::string& item : terrain_seed_items) seeds_text += (seeds_text.empty() ? "" : ",") + item;
    const std::vector<std::uint64_t> terrain_seeds = parse_seed_range(seeds_text, "--terrain-seeds");
    std::vector<Terrain> terrains;
    for (auto s : terrain_seeds) terrains.push_back(terrain_from_seed(s));
    std::vector<sim::EvalJob> jobs;
    for (const Terrain& t : terrains) {
      for (int i = 0; i < designs; ++i) jobs.push_back({design_from_index(pool_idx[static_cast<std::size_t>(i)]), &t});
    }
    const auto fast = make_batch_evaluator(shipped, threads), slow = make_batch_evaluator(reference, threads);
    std::vector<sim::EvalResult> a, b;
    {
      cli::Progress p("shipped");
      a = fast->evaluate(jobs, [&](std::size_t d, std::size_t n) { p.update(d, n); });
    }
    {
      cli::Progress p("reference");
      b = slow->evaluate(jobs, [&](std::size_t d, std::size_t n) { p.update(d, n); });
    }
    refuse_worker_failures(jobs, a, "fidelity (shipped step)");
    refuse_worker_failures(jobs, b, "fidelity (reference)");
    if (!csv.empty()) {
      std::string out = "terrain_seed,design,shipped_m,reference_m,shipped_stop,reference_stop\n";
      char line[200];
      for (std::size_t j = 0; j < jobs.size(); ++j) {
        std::snprintf(line, sizeof line, "%llu,%s,%.17g,%.17g,%s,%s\n",
                      static_cast<unsigned long long>(terrain_seeds[j / static_cast<std::size_t>(designs)]),
                      to_string(jobs[j].design).c_str(), a[j].distance_m, b[j].distance_m, sim::stop_reason_name(a[j].reason),
                      sim::stop_reason_name(b[j].reason));
        out += line;
      }
      write_or_fail(csv, out);
    }
    json per = json::array();
    double worst = 1.0, worst_top = 1.0;
    for (std::size_t k = 0; k < terrains.size(); ++k) {
      std::vector<double> x, y;
      double max_err = 0;
      for (int i = 0; i < designs; ++i) {
        const std::size_t j = k * static_cast<std::size_t>(designs) + static_cast<std::size_t>(i);
        x.push_back(a[j].distance_m);
        y.push_back(b[j].distance_m);
        max_err = std::max(max_err, std::abs(a[j].distance_m - b[j].distance_m));
      }
      const double rho = sim::spearman(x, y);
      const double top = sim::top_choice_ratio(x, y);
      worst = std::min(worst, rho);
      worst_top = std::min(worst_top, top);
      per.push_back({{"terrain_seed", terrain_seeds[k]}, {"spearman", rho}, {"top_choice_ratio", top}, {"max_abs_diff_m", max_err}});
      if (!as_json) {
        std::printf("terrain seed %llu: spearman %.4f, first choice %.3f of the reference's best, max |dJ| %.3f m\n",
                    static_cast<unsigned long long>(terrain_seeds[k]), rho, top, max_err);
      }
    }
    const bool ok = worst >= min_rho && worst_top >= min_top_ratio;
    if (as_json) {
      std::cout << json_text(json{{"designs", designs}, {"shipped_dt_s", shipped.dt_s}, {"reference_dt_s", reference.dt_s},
                        {"reference_stepper", "dWorldStep"}, {"episodes", sim.episodes},
                        {"reference_episodes", ref_episodes}, {"terrains", per}, {"min_spearman", worst},
                        {"min_top_choice_ratio", worst_top}, {"ok", ok}})
                << "\n";
    } else {
      std::printf("min spearman %.4f (threshold %.2f), min first choice %.3f (threshold %.2f): %s\n", worst, min_rho,
                  worst_top, min_top_ratio, ok ? "ok" : "FAIL");
    }
    if (worst < min_rho) throw Failure("fidelity: rank correlation " + std::to_string(worst) + " below " + std::to_string(min_rho));
    if (worst_top < min_top_ratio) {
      throw Failure("fidelity: the shipped step's first choice scores " + std::to_string(worst_top) +
                    " of the reference's best, below " + std::to_string(min_top_ratio));
    }
  }
};

// The command itself: exit status 0, 1 or 2.
int run_command(int argc, char** argv) {
  CLI::App app{"robogan-train: simulate modular robot designs on block terrains and train RoboGAN"};
  app.require_subcommand(1);
  robogan::cli::add_training_commands(app);
  robogan::cli::add_experiment_command(app);
  robogan::cli::add_landscape_command(app);
  robogan::cli::add_sweep_command(app);
  robogan::cli::add_control_commands(app);
  robogan::cli::add_head_commands(app);
  robogan::cli::add_robot_commands(app);
  TerrainCmd terrain_cmd;
  EvalCmd eval_cmd;
  ExhaustiveCmd exhaustive_cmd;
  FidelityCmd fidelity_cmd;
  terrain_cmd.add(app);
  eval_cmd.add(app);
  exhaustive_cmd.add(app);
  fidelity_cmd.add(app);
  return robogan::cli::parse_and_run(app, argc, argv, "robogan-train");
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) then fails the write with EFBIG, reported and cleaned up,
  // instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  // A reader that goes early (`exhaustive --out t.csv | head`) must not kill minutes of work
  // before its file is written: the lost output is reported at the end instead (exit 1).
  std::signal(SIGPIPE, SIG_IGN);
#ifdef ROBOGAN_HAVE_MPI
  // Under mpirun rank 0 runs the command and the other ranks evaluate for it (README: Scale-out).
  if (sim::launched_by_mpi()) {
    int rc = 0;
    try {
      rc = sim::mpi_init(&argc, &argv) == 0 ? run_command(argc, argv) : sim::mpi_worker_loop();
    } catch (const std::exception& e) {
      print_error("robogan-train", e.what());
      rc = 1;
    }
    std::fflush(stdout);
    if (sim::mpi_broken()) sim::mpi_abort(rc);
    sim::mpi_finish();
    return rc;
  }
#endif
  return run_command(argc, argv);
}
