// Pieces shared by robogan-train's commands (errors and exit codes: robogan/cli_errors.hpp): the terrain
// and simulation options of every command that simulates.
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "robogan/cli_errors.hpp"
#include "robogan/json_output.hpp"
#include "robogan/dir_lock.hpp"
#include "robogan/terrain.hpp"
#include "robogan/terrain_file.hpp"
#include "sim/evaluator.hpp"
#include "sim/j_identity.hpp"
#include "sim/simulation.hpp"

namespace robogan::gan {
class Trainer;
struct TrainConfig;
}

namespace robogan::cli {

// --terrain FILE | --terrain-seed N, shared by the commands that simulate.
struct TerrainChoice {
  std::string file;
  std::optional<std::uint64_t> seed;
  void add_to(CLI::App* cmd) {
    auto* f = cmd->add_option("--terrain", file, "terrain file (JSON, from `robogan-train terrain`)");
    auto* s = cmd->add_option("--terrain-seed", seed, "terrain drawn from the training distribution");
    f->excludes(s);
  }
  Terrain load() const {
    if (seed) return terrain_from_seed(*seed);
    if (file.empty()) throw UsageError("one of --terrain FILE or --terrain-seed N is required");
    std::string err;
    auto t = load_terrain_file(file, &err);
    if (!t) throw Failure(err);
    return *t;
  }
  std::string describe() const { return seed ? "seed " + std::to_string(*seed) : file; }
};

// --controller tripod | learned[=FILE] into config: a learned policy is loaded (FILE, else the
// shipped share/robogan/controller.rgc beside this program) and registered for the process and
// its workers. UsageError for another name, Failure naming the file when it cannot be read.
void apply_controller(const std::string& choice, sim::SimConfig& config);
// The same into a training configuration: its controller and the policy's hash.
void apply_controller(const std::string& choice, gan::TrainConfig& config);
// Loads and registers the learned policy `config` names from `file` (empty: the shipped one), for
// a command that simulates with a run's or a model's J; Failure starting with `what` when the
// file is missing, damaged or another policy. Nothing for the tripod.
void load_controller_of(const gan::TrainConfig& config, const std::string& file, const std::string& what);
// The shipped policy file: ../share/robogan/controller.rgc from this program's directory.
std::string shipped_controller_path();

// Simulation options shared by the commands that simulate.
struct SimOptions {
  double dt_s = sim::SimConfig{}.dt_s;
  double duration_s = sim::SimConfig{}.duration_s;
  bool quick = false;
  int episodes = sim::episodes_of(sim::SimConfig{});  // the one J (README)
  std::string controller = "tripod";
  void add_to(CLI::App* cmd) {
    cmd->add_option("--controller", controller,
                    "tripod (the hand-crafted gait) or learned[=FILE] (a policy file; default: the shipped controller.rgc)");
    cmd->add_option("--episodes", episodes, "episodes averaged per J: 1, 2 (with the mirror image), 4 or 8 (and 2 or 4 side-shifted starts)")
        ->check(CLI::IsMember({1, 2, 4, 8}));
    cmd->add_option("--dt", dt_s, "physics step, s")->check(CLI::Range(1e-4, 0.05));
    cmd->add_option("--duration", duration_s, "simulated seconds per episode")->check(CLI::Range(0.1, 600.0));
    cmd->add_flag("--quick", quick, "use ODE's iterative QuickStep instead of the exact dWorldStep");
  }
  sim::SimConfig config() const {
    sim::SimConfig c;
    c.dt_s = dt_s;
    c.duration_s = duration_s;
    c.stepper = quick ? sim::Stepper::kQuick : sim::Stepper::kAccurate;
    sim::set_episodes(c, episodes);
    apply_controller(controller, c);
    return c;
  }
};

// The batch evaluator of the commands that simulate many designs: across the ranks of the MPI job
// when robogan-train runs under mpirun with two or more ranks (README: Scale-out; --threads does
// not apply there), else `threads` forked local workers.
std::unique_ptr<sim::Evaluator> make_batch_evaluator(const sim::SimConfig& config, int threads);
// Adds the options of that evaluator's MPI path (--rank-timeout) to cmd, in builds with MPI.
void add_mpi_options(CLI::App* cmd);

// The ranking of an exhaustive run as CSV (rank,design,distance_m,stop,sim_time_s):
// results by design index, `order` best first.
// The first line, "# j: <identity>", names the J (sim/j_identity.hpp).
inline constexpr const char* kTableIdentityPrefix = "# j: ";
std::string exhaustive_csv(const std::vector<sim::EvalResult>& by_index, const std::vector<int>& order,
                           const std::string& j_identity);

// Failure "<what>: " + sim::worker_failure(jobs, res) when a job's worker failed kJobAttempts times.
void refuse_worker_failures(std::span<const sim::EvalJob> jobs, const std::vector<sim::EvalResult>& res, const std::string& what);

// Whole-file reads and atomic writes that throw Failure with the file named (`what` prefixes it).
std::string read_or_fail(const std::filesystem::path& path, const std::string& what);
void write_or_fail(const std::filesystem::path& path, std::string_view bytes);
// Before minutes of work whose result goes to `path` (given as `option`): Failure now if it could
// not be written then (its directory missing or not writable, or the path a directory).
void check_output_path(const std::string& path, const std::string& option);

// The training run in run_dir (its checkpoint.bin, or another checkpoint file there such as
// best.bin); Failure naming the file when it is missing or damaged. A run trained with a learned
// policy has it registered from the run dir's copy (kRunControllerFile).
inline constexpr const char* kRunControllerFile = "controller.rgc";
// Writes the registered learned policy as run_dir's copy (kRunControllerFile); Failure on error.
void save_run_policy(const std::filesystem::path& run_dir);
std::unique_ptr<gan::Trainer> load_trainer(const std::string& run_dir, const std::string& file = "checkpoint.bin");

// The rows of a per-iteration CSV such as metrics.csv or validation.csv (header dropped) whose
// iteration, the first column, is from..up_to: what a resumed run keeps; later rows are redone. A
// missing file has none.
std::vector<std::string> iteration_rows_up_to(const std::string& path, int up_to, int from = 1);
// metrics.csv as a resume finds it: one row per iteration from..up_to, else a warning on stderr
// that the rows missing from the record are lost (the run itself continues as it would have).
std::vector<std::string> metrics_rows_for_resume(const std::string& path, int up_to, int from = 1);

// A design of six letters; UsageError naming the text (after `option`, when given) otherwise.
Design parse_design_or_throw(const std::string& text, const std::string& option);

// Seeds and ranges such as "1001-1020,7"; UsageError naming `option` otherwise.
std::vector<std::uint64_t> parse_seed_range(const std::string& text, const std::string& option);

// Installs SIGINT and SIGTERM handlers that set the returned flag: long jobs check it between
// steps, checkpoint and exit instead of dying mid-write. A second signal ends the process at once.
const std::atomic<bool>& stop_on_signals();

// Holds `dir`'s DirLock (robogan/dir_lock.hpp) for `command`, from before the command's first
// write there until it ends: Failure "DIR is in use by another robogan-train (pid N, train): ..."
// when another process holds it.
DirLock lock_run_dir(const std::filesystem::path& dir, const std::string& command);
// For a new run in `dir`: where dir exists, locks it (so a run in progress there is "in use",
// not one to resume) and calls refuse_existing, which throws when dir already holds a run. Call
// it before the run's directory is made and again after: once locked it does nothing, and the
// second look catches a run that started there in between.
void lock_for_new_run(DirLock& lock, const std::filesystem::path& dir, const std::string& command,
                      const std::function<void()>& refuse_existing);

// Registers `experiment` (experiment_command.cpp).
void add_experiment_command(CLI::App& app);

// Registers `landscape` (landscape_command.cpp).
void add_landscape_command(CLI::App& app);

// Registers `sweep` (sweep_command.cpp).
void add_sweep_command(CLI::App& app);

// Registers head-data and head-train (head_commands.cpp).
void add_head_commands(CLI::App& app);

// Registers control-train (control_command.cpp).
void add_control_commands(CLI::App& app);

// Registers urdf and render (robot_commands.cpp).
void add_robot_commands(CLI::App& app);

// Registers train, export and quality (training_commands.cpp).
void add_training_commands(CLI::App& app);

}  // namespace robogan::cli
