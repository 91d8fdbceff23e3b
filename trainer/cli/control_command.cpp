// robogan-train control-train: trains the learned modular controller (trainer/control/policy_es.hpp)
// in a run directory: checkpoint.bin after every iteration (atomic; --resume continues exactly
// where the last one left off, also after kill -9), metrics.csv, and policy.rgc, the best
// validated policy so far (what --controller learned=FILE takes; models/controller.rgc ships one).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "control/policy_es.hpp"
#include "progress.hpp"
#include "robogan/atomic_file.hpp"

namespace robogan::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kMetricsHeader = "iteration,episodes,wall_s,train_mean_m,validation_m,best_validation_m\n";

struct ControlTrainCmd {
  std::string run_dir;
  bool resume = false;
  int threads = 0;
  bool as_json = false;
  control::EsConfig config;
  std::optional<int> iterations;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("control-train", "Train the learned modular controller by evolution strategies on J's objective "
                                                  "(README, Learned controller); writes checkpoint.bin, metrics.csv and policy.rgc.");
    c->add_option("--run-dir", run_dir, "directory of the run")->required();
    c->add_flag("--resume", resume, "continue the run in --run-dir from its checkpoint (its settings; --iterations may extend it)");
    c->add_option("--threads", threads, "simulation worker processes (default: one per core)")->check(CLI::Range(1, 256));
    c->add_option("--iterations", iterations, "iterations in all (default 300)")->check(CLI::Range(1, 1000000));
    c->add_option("--seed", config.seed, "seed of the whole run");
    c->add_option("--pairs", config.pairs, "antithetic pairs (tasks) per iteration")->check(CLI::Range(1, 4096));
    c->add_option("--sigma", config.sigma, "perturbation std")->check(CLI::Range(1e-6, 10.0));
    c->add_option("--learning-rate", config.learning_rate, "Adam step size")->check(CLI::Range(1e-6, 10.0));
    c->add_option("--episode", config.episode_s, "simulated seconds per training episode")->check(CLI::Range(0.5, 600.0));
    c->add_option("--validate-every", config.validate_every, "iterations between validations")->check(CLI::Range(1, 100000));
    c->add_option("--validation-tasks", config.validation_tasks, "validation (design, terrain) tasks")->check(CLI::Range(1, 4096));
    c->add_flag("--json", as_json, "print the run's summary as JSON");
    c->callback([this] { run(); });
  }

  void save(const control::EsState& s, const std::vector<std::string>& rows) {
    std::string err;
    if (!write_file_atomic((fs::path(run_dir) / "checkpoint.bin").string(), control::serialize_state(s), &err)) throw Failure(err);
    std::string csv = kMetricsHeader;
    for (const std::string& r : rows) csv += r;
    write_or_fail(fs::path(run_dir) / "metrics.csv", csv);
    if (s.best_iteration >= 0) {
      sim::ModularPolicy p;
      p.parameters() = s.best_theta;
      if (!sim::save_policy_file((fs::path(run_dir) / "policy.rgc").string(), p, &err)) throw Failure(err);
    }
  }

  void run() {
    const fs::path dir(run_dir);
    const fs::path checkpoint = dir / "checkpoint.bin";
    control::EsState state;
    std::vector<std::string> rows;
    if (resume) {
      if (!fs::exists(checkpoint)) throw Failure(checkpoint.string() + ": no checkpoint to resume");
      remove_interrupted_writes(run_dir);
      std::string err;
      if (!control::parse_state(read_or_fail(checkpoint, "checkpoint"), &state, &err)) throw Failure(checkpoint.string() + ": " + err);
      if (iterations) state.config.iterations = *iterations;
      rows = iteration_rows_up_to((dir / "metrics.csv").string(), state.iteration);
    } else {
      if (fs::exists(checkpoint)) throw UsageError(run_dir + ": already holds a run (checkpoint.bin); --resume continues it");
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec) throw Failure(run_dir + ": cannot create: " + ec.message());
      if (iterations) config.iterations = *iterations;
      state = control::initial_state(config);
      // Iteration 0: the initial network adds nothing to the tripod, so this is the tripod's score.
      sim::ModularPolicy p;
      p.parameters() = state.theta;
      const int workers = threads > 0 ? threads : sim::online_cores();
      state.best_validation_m = control::validation_score(state.config, p, workers, &state.episodes);
      state.best_iteration = 0;
      state.best_theta = state.theta;
      char row[200];
      std::snprintf(row, sizeof row, "0,%llu,%.1f,,%.6f,%.6f\n", static_cast<unsigned long long>(state.episodes), 0.0,
                    state.best_validation_m, state.best_validation_m);
      rows.push_back(row);
      save(state, rows);
    }
    const int workers = threads > 0 ? threads : sim::online_cores();
    const std::atomic<bool>& stop = stop_on_signals();
    Progress progress("control-train");
    const int total = state.config.iterations;
    const int first = state.iteration;
    auto session_start = std::chrono::steady_clock::now();
    const double wall_before = state.wall_s;
    while (state.iteration < total && !stop) {
      const control::IterationReport rep = control::es_iteration(state, workers);
      state.wall_s = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count();
      char row[240];
      std::snprintf(row, sizeof row, "%d,%llu,%.1f,%.6f,%s,%.6f\n", rep.iteration, static_cast<unsigned long long>(state.episodes),
                    state.wall_s, rep.train_mean_m, rep.validated ? std::to_string(rep.validation_m).c_str() : "",
                    state.best_validation_m);
      rows.push_back(row);
      save(state, rows);
      progress.update(static_cast<std::size_t>(state.iteration - first), static_cast<std::size_t>(total - first));
    }
    const json summary = {{"run_dir", run_dir},
                          {"iterations", state.iteration},
                          {"episodes", state.episodes},
                          {"wall_s", state.wall_s},
                          {"best_iteration", state.best_iteration},
                          {"best_validation_m", state.best_validation_m},
                          {"policy", (dir / "policy.rgc").string()},
                          {"stopped", stop.load()}};
    if (as_json) std::cout << summary.dump() << "\n";
    else
      std::printf("%d iterations, %llu episodes, %.0f s; best validation %.3f m at iteration %d -> %s\n", state.iteration,
                  static_cast<unsigned long long>(state.episodes), state.wall_s, state.best_validation_m, state.best_iteration,
                  (dir / "policy.rgc").c_str());
  }
};

}  // namespace

void add_control_commands(CLI::App& app) {
  static ControlTrainCmd train;
  train.add(app);
}

}  // namespace robogan::cli
