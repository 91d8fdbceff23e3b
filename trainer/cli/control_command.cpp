// robogan-train control-train: trains the learned modular controller (trainer/control/policy_es.hpp)
// in a run directory: checkpoint.bin after every iteration (atomic; --resume continues exactly
// where the last one left off, also after kill -9), metrics.csv, and policy.rgc, the best
// validated policy so far (what --controller learned=FILE takes; models/controller.rgc ships one).
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "control/policy_es.hpp"
#include "gan/performance_head.hpp"
#include "experiments/plots.hpp"
#include "sim/learned_controller.hpp"
#include "progress.hpp"
#include "robogan/atomic_file.hpp"
#ifdef ROBOGAN_HAVE_MPI
#include "sim/mpi_evaluator.hpp"
#endif

namespace robogan::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kMetricsHeader = "iteration,episodes,wall_s,train_mean_m,validation_m,best_validation_m\n";

struct ControlTrainCmd {
  std::string run_dir;
  bool resume = false;
  std::vector<const CLI::Option*> run_settings;  // what the run's checkpoint fixes: refused with --resume
  int threads = 0;
  bool as_json = false;
  control::EsConfig config;
  std::optional<int> iterations;
  std::string init_policy;
  bool knees = false;
  std::string elite_data;
  int elite_rescore = 0;  // 0: elites by the samples' own J
  bool keep_policies = false;
  DirLock lock;  // held from before the first write to the run dir until exit
  static constexpr int kElitesPerTerrain = 3;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("control-train", "Train the learned modular controller by evolution strategies on J's objective "
                                                  "(README, Learned controller); writes checkpoint.bin, metrics.csv and policy.rgc.");
    c->add_option("--run-dir", run_dir, "directory of the run")->required();
    c->add_flag("--resume", resume, "continue the run in --run-dir from its checkpoint (its settings; --iterations may extend it)");
    c->add_option("--threads", threads, "simulation worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    c->add_option("--iterations", iterations, "iterations in all (default 300)")->check(CLI::Range(1, 1000000));
    c->add_option("--seed", config.seed, "seed of the whole run");
    c->add_option("--pairs", config.pairs, "antithetic pairs (tasks) per iteration")->check(CLI::Range(1, 4096));
    c->add_option("--sigma", config.sigma, "perturbation std")->check(CLI::Range(1e-6, 10.0));
    c->add_option("--learning-rate", config.learning_rate, "Adam step size")->check(CLI::Range(1e-6, 10.0));
    c->add_option("--episode", config.episode_s, "simulated seconds per training episode")->check(CLI::Range(0.5, 600.0));
    c->add_option("--validate-every", config.validate_every, "iterations between validations")->check(CLI::Range(1, 100000));
    c->add_option("--validation-tasks", config.validation_tasks, "validation (design, terrain) tasks")->check(CLI::Range(1, 4096));
    c->add_option("--rough-fraction", config.rough_fraction, "share of training tasks on the distribution's rougher half")
        ->check(CLI::Range(0.0, 1.0));
    c->add_option("--mix-fraction", config.mix_fraction, "share of training designs mixing two limb types port by port (default 0)")
        ->check(CLI::Range(0.0, 1.0));
    c->add_option("--init-policy", init_policy, "start from this policy file (.rgc) instead of the tripod, e.g. to fine-tune the shipped one");
    c->add_flag("--knees", knees,
                "the policy drives the knees too: the start (the tripod or --init-policy) gains knee inputs and outputs at zero, "
                "and its knees are simulated as servos instead of rigid");
    auto* fraction = c->add_option("--elite-fraction", config.elite_fraction,
                                   "share of training and validation tasks that are elites from --elite-data")
                         ->check(CLI::Range(0.0, 1.0));
    c->add_option("--elite-data", elite_data,
                  "head-data directory: each training terrain's 3 best sampled designs are the elites (1 terrain in 8 for validation)")
        ->needs(fraction);
    fraction->needs(c->get_option("--elite-data"));
    c->add_option("--elite-rescore", elite_rescore,
                  "pick the training elites under the starting policy: each training terrain's K best sampled designs run "
                  "again with the J, and its 3 best of them by that J are its elites (validation keeps the samples' own)")
        ->check(CLI::Range(kElitesPerTerrain, 4096))
        ->needs(fraction);
    for (const char* name : {"--seed", "--pairs", "--sigma", "--learning-rate", "--episode", "--validate-every",
                             "--validation-tasks", "--rough-fraction", "--mix-fraction", "--init-policy", "--knees", "--elite-fraction",
                             "--elite-data", "--elite-rescore"})
      run_settings.push_back(c->get_option(name));
    c->add_flag("--keep-policies", keep_policies,
                "also keep every validated policy as policies/policy-ITERATION.rgc, to compare them by other checks than validation");
    c->add_flag("--json", as_json, "print the run's summary as JSON");
    c->callback([this] { run(); });
  }

  static void save_policy(const fs::path& path, const std::vector<double>& theta) {
    std::string err;
    if (!sim::save_policy_file(path.string(), control::policy_of(theta), &err)) throw Failure(err);
  }

  // The checkpoint last: a run killed between these writes resumes from the previous checkpoint,
  // drops the metrics rows after it and writes the same rows and policy again.
  void save(const control::EsState& s, const std::vector<std::string>& rows) {
    std::string err;
    std::string csv = kMetricsHeader;
    for (const std::string& r : rows) csv += r;
    write_or_fail(fs::path(run_dir) / "metrics.csv", csv);
    if (s.best_iteration >= 0) save_policy(fs::path(run_dir) / "policy.rgc", s.best_theta);
    if (!write_file_atomic((fs::path(run_dir) / "checkpoint.bin").string(), control::serialize_state(s), &err)) throw Failure(err);
  }

  void run() {
    const fs::path dir(run_dir);
    const fs::path checkpoint = dir / "checkpoint.bin";
    control::EsState state;
    // Signals before the evaluators: under MPI they install their own SIGTERM handler, which must win.
    const std::atomic<bool>& stop = stop_on_signals();
    std::unique_ptr<sim::Evaluator> training, validation;
    auto evaluators = [&]() -> control::EsEvaluators {
      if (!training) {
        training = make_batch_evaluator(control::training_sim_config(state.config), threads);
        validation = make_batch_evaluator(sim::SimConfig{}, threads);
      }
      return {*training, *validation};
    };
    std::vector<std::string> rows;
    if (resume) {
      for (const CLI::Option* o : run_settings)
        if (o->count() > 0)
          throw UsageError(o->get_name() + ": --resume continues with the run's own settings (only --iterations and --threads may change)");
      if (!fs::exists(checkpoint)) throw Failure(checkpoint.string() + ": no checkpoint to resume");
      lock = lock_run_dir(dir, "control-train --resume");
      remove_interrupted_writes(run_dir);
      std::string err;
      if (!control::parse_state(read_or_fail(checkpoint, "checkpoint"), &state, &err)) throw Failure(checkpoint.string() + ": " + err);
      if (iterations) state.config.iterations = *iterations;
      // Row 0 (the tripod's validation score) and the checkpointed iterations; later rows are redone.
      rows = metrics_rows_for_resume((dir / "metrics.csv").string(), state.iteration, 0);
    } else {
      const auto refuse_a_run = [&] {
        if (fs::exists(checkpoint)) throw UsageError(run_dir + ": already holds a run (checkpoint.bin); --resume continues it");
      };
      lock_for_new_run(lock, dir, "control-train", refuse_a_run);
      std::optional<sim::ModularPolicy> start;  // read before the run directory is made: a bad file leaves nothing behind
      if (!init_policy.empty()) {
        std::string err;
        start = sim::load_policy_file(init_policy, &err);
        if (!start) throw Failure("--init-policy: " + err);
      }
      control::Elites elites;
      gan::HeadData data;
      if (!elite_data.empty()) {
        try {
          data = gan::load_head_data(elite_data);
        } catch (const std::runtime_error& e) {
          throw Failure(std::string("--elite-data: ") + e.what());
        }
        // Its terrains are remade from their seeds and its designs built by this robot model: data
        // of another terrain or robot version named other terrains and robots.
        const std::string versions = "terrain " + std::to_string(kTerrainVersion) + ", robot " + std::to_string(sim::kRobotModelVersion) + ",";
        if (data.j_identity.rfind(versions, 0) != 0)
          throw Failure("--elite-data " + elite_data + ": its J is \"" + data.j_identity + "\", not of " + versions.substr(0, versions.size() - 1) +
                        " (make it again with this build's head-data)");
        elites = control::elites_from_samples(data.terrain_seeds, data.designs, data.j_m, kElitesPerTerrain);
        if (elites.training.empty() || elites.validation.empty())
          throw Failure("--elite-data " + elite_data + ": " + std::to_string(data.terrain_seeds.size()) +
                        " terrains, too few to hold some out for validation (at least 8)");
      }
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec) throw Failure(run_dir + ": cannot create: " + ec.message());
      lock_for_new_run(lock, dir, "control-train", refuse_a_run);
      if (iterations) config.iterations = *iterations;
      state = control::initial_state(config, start ? &*start : nullptr, std::move(elites), knees);
      if (elite_rescore > 0) {
        const auto t0 = std::chrono::steady_clock::now();
        Progress rescoring("elite rescoring");
        state.elites = control::rescored_elites(data.terrain_seeds, data.designs, data.j_m, elite_rescore, kElitesPerTerrain,
                                                control::policy_of(state.theta),
                                                evaluators().validation, &state.episodes,
                                                [&](std::size_t done, std::size_t all) { rescoring.update(done, all); });
        state.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();  // part of the run's time
      }
      // Iteration 0: the starting policy's score (from the tripod: the network adds nothing, so the tripod's).
      state.best_validation_m = control::validation_score(state, control::policy_of(state.theta), evaluators().validation, &state.episodes);
      state.best_iteration = 0;
      state.best_theta = state.theta;
      char row[200];
      std::snprintf(row, sizeof row, "0,%llu,%.1f,,%.6f,%.6f\n", static_cast<unsigned long long>(state.episodes), state.wall_s,
                    state.best_validation_m, state.best_validation_m);
      rows.push_back(row);
      save(state, rows);
    }
    Progress progress("control-train");
    const int total = state.config.iterations;
    const int first = state.iteration;
    auto session_start = std::chrono::steady_clock::now();
    const double wall_before = state.wall_s;
    int saved = state.iteration;  // the iteration checkpoint.bin holds
    auto run_iterations = [&] {
      while (state.iteration < total && !stop) {
        const control::IterationReport rep = control::es_iteration(state, evaluators());
        state.wall_s = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count();
        char row[240];
        std::snprintf(row, sizeof row, "%d,%llu,%.1f,%.6f,%s,%.6f\n", rep.iteration, static_cast<unsigned long long>(state.episodes),
                      state.wall_s, rep.train_mean_m, rep.validated ? std::to_string(rep.validation_m).c_str() : "",
                      state.best_validation_m);
        rows.push_back(row);
        if (keep_policies && rep.validated) {  // before the checkpoint: a run killed between them writes the same file again
          char name[40];
          std::snprintf(name, sizeof name, "policy-%06d.rgc", rep.iteration);
          const fs::path kept = dir / "policies";
          std::error_code ec;
          fs::create_directories(kept, ec);
          if (ec) throw Failure(kept.string() + ": cannot create: " + ec.message());
          save_policy(kept / name, state.theta);
        }
        save(state, rows);
        saved = state.iteration;
        progress.update(static_cast<std::size_t>(state.iteration - first), static_cast<std::size_t>(total - first));
      }
    };
    // A lost rank or a failed episode: the iteration is not taken, the checkpoint is the one to continue from.
    auto resumable = [&](const char* what) {
      return std::string(what) + "; " + checkpoint.string() + " holds iteration " + std::to_string(saved) +
             ": continue with --resume, with any number of ranks";
    };
    try {
      run_iterations();
#ifdef ROBOGAN_HAVE_MPI
    } catch (const sim::RankFailure& e) {
      throw sim::RankFailure(resumable(e.what()));
#endif
    } catch (const std::runtime_error& e) {
      throw Failure(resumable(e.what()));
    }
    progress.finish();
    const bool stopped = state.iteration < total;  // a signal after the last iteration stops nothing
    const json summary = {{"run_dir", run_dir},
                          {"iterations", state.iteration},
                          {"episodes", state.episodes},
                          {"wall_s", state.wall_s},
                          {"best_iteration", state.best_iteration},
                          {"best_validation_m", state.best_validation_m},
                          {"elites", {{"training", state.elites.training.size()}, {"validation", state.elites.validation.size()}}},
                          {"policy", (dir / "policy.rgc").string()},
                          {"stopped", stopped}};
    if (as_json) std::cout << json_text(summary) << "\n";
    else if (!stopped)
      std::printf("%d iterations, %llu episodes, %.0f s; best validation %.3f m at iteration %d -> %s\n", state.iteration,
                  static_cast<unsigned long long>(state.episodes), state.wall_s, state.best_validation_m, state.best_iteration,
                  (dir / "policy.rgc").c_str());
    // As train: a script's `control-train ... && ship policy.rgc` must not ship a policy half trained.
    if (stopped)
      throw Failure("interrupted after iteration " + std::to_string(state.iteration) + "; " + checkpoint.string() +
                    " saved, continue with --resume");
  }
};

// control-plot: the pictures of a run: its learning curve, and the tripod against the learned
// policy on the same designs and terrain (forward distance against time, one episode each from
// the centre start).
struct ControlPlotCmd {
  std::string run_dir, policy_file, out_dir;
  std::vector<std::string> designs{"llllll", "bbbbbb"};
  TerrainChoice terrain;
  bool as_json = false;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("control-plot", "Draw a controller-training run: learning-curve.png from its metrics.csv, and "
                                                 "trajectories.png, the tripod against the learned policy on the same designs "
                                                 "and terrain.");
    c->add_option("--run-dir", run_dir, "directory of the run (metrics.csv; policy.rgc unless --policy)")->required();
    c->add_option("--policy", policy_file, "policy file to compare with the tripod (default: RUN_DIR/policy.rgc)");
    c->add_option("--designs", designs, "designs to drive")->delimiter(',');
    terrain.add_to(c);
    c->add_option("--out", out_dir, "directory for the PNG files (default: RUN_DIR)");
    c->add_flag("--json", as_json, "print what was written as JSON");
    c->callback([this] { run(); });
  }

  void run() {
    const fs::path dir(run_dir);
    const fs::path out = out_dir.empty() ? dir : fs::path(out_dir);
    std::vector<Design> ds;
    for (const std::string& d : designs) ds.push_back(parse_design_or_throw(d, "--designs"));
    const Terrain t = terrain.load();
    std::string err;
    const std::string pfile = policy_file.empty() ? (dir / "policy.rgc").string() : policy_file;
    auto loaded = sim::load_policy_file(pfile, &err);
    if (!loaded) throw Failure(err);
    const auto policy = std::make_shared<const sim::ModularPolicy>(std::move(*loaded));

    // The learning curve: validation J (the full J, fixed tasks) and the training episodes' mean.
    experiments::LineChart curve{"controller training, run " + dir.filename().string(), "simulated episodes", "mean distance, m", {}};
    experiments::LineSeries val{"validation J", {}, {}, 0x4477aa}, train{"training", {}, {}, 0xcc6677};
    std::istringstream csv(read_or_fail(dir / "metrics.csv", "metrics"));
    std::string line;
    std::getline(csv, line);  // the header
    for (int row = 2; std::getline(csv, line); ++row) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
      if (f.size() < 5) continue;
      // A number that is not one, or not finite, is damage to report, not a point to drop.
      const auto number = [&](const std::string& cell, const char* column) {
        double v = 0;
        const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
        if (ec != std::errc() || end != cell.data() + cell.size() || !std::isfinite(v) || std::fabs(v) > 1e15)
          throw Failure((dir / "metrics.csv").string() + ":" + std::to_string(row) + ": " + column + " \"" + cell + "\" is not a finite number");
        return v;
      };
      const double episodes = number(f[1], "episodes");
      if (!f[3].empty()) {
        train.x.push_back(episodes);
        train.y.push_back(number(f[3], "train_mean_m"));
      }
      if (!f[4].empty()) {
        val.x.push_back(episodes);
        val.y.push_back(number(f[4], "validation_m"));
      }
    }
    if (val.x.empty()) throw Failure((dir / "metrics.csv").string() + ": no validation rows to draw");
    curve.series = {train, val};
    // After every input is read (a failed command leaves nothing behind) and before the
    // simulations (a bad --out costs none of them).
    if (!out_dir.empty()) {
      std::error_code ec;
      fs::create_directories(out, ec);
      if (ec) throw Failure("--out " + out.string() + ": cannot create: " + ec.message());
    }
    write_or_fail(out / "learning-curve.png", experiments::line_chart_png(curve));

    experiments::LineChart paths{"tripod and learned on " + terrain.describe(), "time, s", "forward distance, m", {}};
    json drawn = json::array();
    for (std::size_t i = 0; i < ds.size(); ++i) {
      for (int learned = 0; learned < 2; ++learned) {
        sim::TripodController tripod;
        sim::LearnedController net(policy);
        sim::Controller& c = learned ? static_cast<sim::Controller&>(net) : tripod;
        sim::EpisodeTrace trace;
        const sim::EvalResult r = sim::simulate_episode(ds[i], t, sim::SimConfig{}, c, &trace);
        experiments::LineSeries s{designs[i] + (learned ? " learned" : " tripod"), {}, {}, experiments::method_colour(2 * i + static_cast<std::size_t>(learned))};
        for (const auto& p : trace.path) {
          s.x.push_back(p[0]);
          s.y.push_back(p[1]);
        }
        paths.series.push_back(std::move(s));
        drawn.push_back({{"design", designs[i]}, {"controller", learned ? "learned" : "tripod"}, {"distance_m", r.distance_m},
                         {"stop", sim::stop_reason_name(r.reason)}});
      }
    }
    write_or_fail(out / "trajectories.png", experiments::line_chart_png(paths));
    const json summary = {{"learning_curve", (out / "learning-curve.png").string()},
                          {"trajectories", (out / "trajectories.png").string()},
                          {"episodes", drawn}};
    if (as_json) std::cout << json_text(summary) << "\n";
    else
      for (const auto& e : drawn)
        std::printf("%s %-8s %7.3f m  %s\n", e["design"].get<std::string>().c_str(), e["controller"].get<std::string>().c_str(),
                    e["distance_m"].get<double>(), e["stop"].get<std::string>().c_str());
  }
};

}  // namespace

void add_control_commands(CLI::App& app) {
  static ControlTrainCmd train;
  static ControlPlotCmd plot;
  train.add(app);
  plot.add(app);
}

}  // namespace robogan::cli
