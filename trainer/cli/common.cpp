#include "common.hpp"

#include <algorithm>
#include <charconv>
#include <string_view>

#include "sim/modular_policy.hpp"

#include "gan/trainer.hpp"
#include "robogan/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#ifdef ROBOGAN_HAVE_MPI
#include "sim/mpi_evaluator.hpp"
#endif

namespace robogan::cli {

namespace fs = std::filesystem;

#ifdef ROBOGAN_HAVE_MPI
namespace {
double g_rank_timeout_s = 0;  // 0: the evaluator's default
}

void add_mpi_options(CLI::App* cmd) {
  cmd->add_option("--rank-timeout", g_rank_timeout_s, "under mpirun: seconds without word from a working rank before it counts as hung (default 150)")
      ->check(CLI::Range(0.5, 86400.0));
}

std::unique_ptr<sim::Evaluator> make_batch_evaluator(const sim::SimConfig& config, int threads) {
  if (sim::world_size() > 1) return std::make_unique<sim::MpiEvaluator>(config, sim::kJobTimeout_s, g_rank_timeout_s);
  return std::make_unique<sim::ProcessPoolEvaluator>(config, threads);
}
#else
void add_mpi_options(CLI::App*) {}

std::unique_ptr<sim::Evaluator> make_batch_evaluator(const sim::SimConfig& config, int threads) {
  return std::make_unique<sim::ProcessPoolEvaluator>(config, threads);
}
#endif

DirLock lock_run_dir(const fs::path& dir, const std::string& command) {
  DirLock lock;
  std::string err;
  if (!lock.lock(dir, "robogan-train", command, DirLock::Mode::kTry, &err)) throw Failure(err);
  return lock;
}

void lock_for_new_run(DirLock& lock, const fs::path& dir, const std::string& command, const std::function<void()>& refuse_existing) {
  if (lock.held() || !fs::is_directory(dir)) return;
  lock = lock_run_dir(dir, command);
  refuse_existing();
}

namespace {
std::atomic<bool> g_stop{false};
bool g_note_on_stderr = false;  // stderr is a terminal: say what a Ctrl-C does
// The first signal asks the command to stop at its next safe point (a checkpoint); a second one
// ends it at once (the default action), which loses nothing written: every file is atomic.
extern "C" void on_stop_signal(int sig) {
  const int saved_errno = errno;
  if (g_stop.exchange(true)) {
    signal(sig, SIG_DFL);
    raise(sig);
  } else if (sig == SIGINT && g_note_on_stderr) {
    static const char kNote[] = "\nrobogan-train: stopping at the next checkpoint; press Ctrl-C again to quit at once\n";
    (void)!write(STDERR_FILENO, kNote, sizeof kNote - 1);
  }
  errno = saved_errno;
}
}  // namespace

const std::atomic<bool>& stop_on_signals() {
  struct sigaction sa{};
  g_note_on_stderr = isatty(STDERR_FILENO) != 0;
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

Design parse_design_or_throw(const std::string& text, const std::string& option) {
  std::string err;
  const auto d = parse_design(text, &err);
  if (!d) throw UsageError(option + ": " + err);
  return *d;
}

namespace {
// A whole decimal number and nothing else ("7", not "7x", " 7", "+7" or "-7").
bool whole_number(std::string_view text, std::uint64_t* out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}
}  // namespace

std::vector<std::uint64_t> parse_seed_range(const std::string& text, const std::string& option) {
  constexpr std::uint64_t kMaxSeeds = 100000;
  std::vector<std::uint64_t> seeds;
  const auto bad = [&] { return UsageError(option + " \"" + text + "\": expected seeds and ranges such as 1001-1020,7"); };
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    if (comma != std::string_view::npos && rest.empty()) throw bad();  // "1001,"
    const std::size_t dash = item.find('-');
    std::uint64_t a = 0, b = 0;
    if (!whole_number(item.substr(0, dash), &a)) throw bad();
    b = a;
    if (dash != std::string_view::npos && (!whole_number(item.substr(dash + 1), &b) || b < a)) throw bad();
    if (b - a >= kMaxSeeds || seeds.size() + (b - a) >= kMaxSeeds)
      throw UsageError(option + " \"" + text + "\": more than " + std::to_string(kMaxSeeds) + " seeds");
    // Training draws its terrains there (gan::training_terrain_seed): one given here would be
    // scored on ground the model may have trained on.
    if (b >> 63)
      throw UsageError(option + ": " + std::to_string(std::max<std::uint64_t>(a, std::uint64_t{1} << 63)) +
                       " is a training terrain's seed (bit 63 set); evaluation terrains are 0 to 2^63 - 1");
    for (std::uint64_t s = a;; ++s) {  // to b inclusive without wrapping at 2^64 - 1
      seeds.push_back(s);
      if (s == b) break;
    }
  }
  if (seeds.empty()) throw UsageError(option + ": no seeds given");
  // A seed given twice would count its terrain twice in every mean.
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    throw UsageError(option + " \"" + text + "\": seed " + std::to_string(*twice) + " is given twice");
  return seeds;
}

std::string read_or_fail(const std::filesystem::path& path, const std::string& what) {
  std::string err;
  auto bytes = read_file(path.string(), &err);
  if (!bytes) throw Failure(what + " " + err);
  return *bytes;
}

std::unique_ptr<gan::Trainer> load_trainer(const std::string& run_dir, const std::string& file) {
  const std::string path = (fs::path(run_dir) / file).string();
  if (!fs::exists(path)) {
    if (file == "best.bin") throw Failure("run dir " + run_dir + ": no best.bin (train it with --validate-seeds)");
    throw Failure("run dir " + run_dir + ": no checkpoint.bin (not a training run, or not started)");
  }
  const std::string bytes = read_or_fail(path, "checkpoint");
  gan::TrainConfig config;
  try {
    config = gan::Trainer::checkpoint_config(bytes);
  } catch (const std::exception& e) {
    throw Failure("checkpoint " + path + ": " + e.what());
  }
  // A run trained with a learned policy keeps the file: its J simulates with that policy again.
  // Loaded before the checkpoint's J is checked, since a knee policy's J names its servo knees.
  load_controller_of(config, (fs::path(run_dir) / kRunControllerFile).string(), "run dir " + run_dir);
  try {
    return gan::Trainer::load_checkpoint(bytes);
  } catch (const std::exception& e) {
    throw Failure("checkpoint " + path + ": " + e.what());
  }
}

void save_run_policy(const std::filesystem::path& run_dir) {
  std::string err;
  if (!sim::save_policy_file((run_dir / kRunControllerFile).string(), *sim::learned_policy(), &err)) throw Failure(err);
}

void write_or_fail(const std::filesystem::path& path, std::string_view bytes) {
  std::string err;
  if (!write_file_atomic(path.string(), bytes, &err)) throw Failure(err);
}

void check_output_path(const std::string& path, const std::string& option) {
  if (path.empty()) return;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Failure(option + " " + path + ": is a directory");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  // A file made and removed there: what the atomic write will need (access(2) says yes to root where no file can be made, e.g. /proc).
  std::string probe = ((parent.empty() ? std::filesystem::path(".") : parent) / ".robogan-probe-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) throw Failure(option + " " + path + ": cannot write there: " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

std::string shipped_controller_path() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path() / ROBOGAN_DATA_FROM_BIN / "controller.rgc").lexically_normal().string();
}

namespace {

// Loads the policy file and makes config drive with it (registered for the process and its
// workers); Failure starting with `what` when it cannot be read.
void use_policy_file(const std::string& path, const std::string& what, sim::SimConfig& config) {
  std::string err;
  auto policy = sim::load_policy_file(path, &err);
  if (!policy) throw Failure(what + ": " + err);
  sim::use_learned_policy(config, std::make_shared<const sim::ModularPolicy>(std::move(*policy)));
}

}  // namespace

void apply_controller(const std::string& choice, sim::SimConfig& config) {
  const std::string name = choice.substr(0, choice.find('='));
  const auto kind = sim::parse_controller(name);
  if (!kind) throw UsageError("--controller " + choice + ": not a controller (tripod, learned or learned=FILE)");
  if (*kind != sim::ControllerKind::kLearned) {
    if (name != choice) throw UsageError("--controller " + choice + ": only learned takes a file");
    config.controller = *kind;
    return;
  }
  const std::string file = name == choice ? shipped_controller_path() : choice.substr(choice.find('=') + 1);
  if (file.empty()) throw UsageError("--controller " + choice + ": the policy file name is empty");
  use_policy_file(file, "--controller", config);
}

void apply_controller(const std::string& choice, gan::TrainConfig& config) {
  sim::SimConfig s;
  apply_controller(choice, s);
  config.controller = s.controller;
  config.policy_hash = s.policy_hash.data();
}

void load_controller_of(const gan::TrainConfig& config, const std::string& file, const std::string& what) {
  if (config.controller != sim::ControllerKind::kLearned) return;  // a tripod J needs no policy file
  const std::string path = file.empty() ? shipped_controller_path() : file;
  sim::SimConfig s;
  use_policy_file(path, what, s);
  if (config.policy_hash != s.policy_hash.data())
    throw Failure(what + ": " + path + " is the learned policy " + s.policy_hash.data() + ", not " + config.policy_hash +
                  ", the one its J names");
}

std::vector<std::string> iteration_rows_up_to(const std::string& path, int up_to, int from) {
  std::vector<std::string> rows;
  std::string err;
  auto text = read_file(path, &err);
  // Missing: no rows yet. There but unreadable (too large, no permission): never taken for no
  // rows, which the caller would write back as the whole file.
  if (!text && fs::exists(path)) throw Failure("metrics " + err);
  std::istringstream in(text.value_or(""));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    // A last line without its newline is a write a kill cut short ("1" of "15,0.92..."): dropped,
    // as a row of an iteration the checkpoint does not hold is.
    if (in.eof()) break;
    const int it = std::atoi(line.c_str());
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) && line.find(',') != std::string::npos && it >= from &&
        it <= up_to)
      rows.push_back(line + "\n");
  }
  return rows;
}

std::vector<std::string> metrics_rows_for_resume(const std::string& path, int up_to, int from) {
  std::vector<std::string> rows = iteration_rows_up_to(path, up_to, from);
  const std::size_t expected = up_to >= from ? static_cast<std::size_t>(up_to - from + 1) : 0;
  if (rows.size() != expected)
    std::fprintf(stderr, "robogan-train: warning: %s holds %zu of the %zu rows of iterations %d-%d the checkpoint holds; "
                 "the missing rows are lost from the record (the run continues unchanged)\n", path.c_str(), rows.size(), expected, from, up_to);
  return rows;
}

void refuse_worker_failures(std::span<const sim::EvalJob> jobs, const std::vector<sim::EvalResult>& res, const std::string& what) {
  if (const auto failure = sim::worker_failure(jobs, res)) throw Failure(what + ": " + *failure);
}

std::string exhaustive_csv(const std::vector<sim::EvalResult>& res, const std::vector<int>& order,
                           const std::string& j_identity) {
  std::string out = kTableIdentityPrefix + j_identity + "\nrank,design,distance_m,stop,sim_time_s\n";
  char line[160];
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& r = res[static_cast<std::size_t>(order[k])];
    std::snprintf(line, sizeof line, "%zu,%s,%.17g,%s,%.3f\n", k + 1, to_string(design_from_index(order[k])).c_str(), r.distance_m,
                  sim::stop_reason_name(r.reason), static_cast<double>(r.sim_time_s));
    out += line;
  }
  return out;
}

}  // namespace robogan::cli
