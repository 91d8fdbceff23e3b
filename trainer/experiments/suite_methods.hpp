// The experiment suite's methods, in the order of the paper's tables: a name, a kind and one
// factory each. A factory returns the method ready to query; a learned method trains there first
// (or continues its training run, or loads the finished one).
#pragma once

#include <array>
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/suite_runner.hpp"
#include "robogan/module_limits.hpp"
#include "sim/evaluator.hpp"

namespace robogan::experiments {

// A test terrain as the queries see it.
struct TestTerrain {
  std::uint64_t seed = 0;
  Terrain terrain;
  std::vector<double> table;                     // exhaustive J by design index
  std::unique_ptr<sim::CachedEvaluator> lookup;  // the table in front of the simulator: no simulation needed
  double optimum_m = 0;
  int near_optimal = 0;  // count_near_optimal of the table
};

// J of a design on a test terrain, from its table; the best of several (0 for none).
double j_of(const TestTerrain& t, const Design& d);
double best_j(const TestTerrain& t, std::span<const Design> ds);

struct Query {
  std::uint64_t seed = 0;            // the query's own random stream
  std::vector<ModuleLimits> limits;  // emergency constraints: a real-time method also answers under each
  bool timed = false;                // searches: repeat this run with the real simulator for its wall time
  int hedge = 0;                     // real-time methods: hedged candidates (SuiteSettings::hedge)
};

struct Answer {
  std::vector<Design> candidates;  // best guess first
  double query_s = kNaN;           // measured wall time of the query
  long long evaluations = 0;       // designs simulated to answer it
  std::vector<std::vector<Design>> constrained;  // real-time methods: their answer under each of the query's limits
};

// A learned method's training run, and the checkpoint its queries use.
struct Training {
  long long evaluations = 0;  // simulator evaluations spent
  double wall_s = 0;
  int iterations = 0;
  std::string metrics_csv;     // its metrics.csv
  int chosen_iteration = -1;   // the checkpoint that scored best on the validation terrains
  double chosen_score = kNaN;  // its validation_score
};

class SuiteMethod {
 public:
  virtual ~SuiteMethod() = default;
  virtual Answer query(const TestTerrain& t, const Query& q) = 0;
  std::optional<Training> training;  // learned methods only
};

struct MethodContext {
  std::string_view name;
  const SuiteSettings& suite;
  std::filesystem::path out;         // the suite's directory; a training run goes in train/<name>/seed-<k>
  long long budget_evaluations = 0;  // RoboGAN's training evaluations (same seed); 0 while RoboGAN itself trains
  const std::atomic<bool>& stop;
  int train_seed = 0;                         // k of the suite's training seeds: the method's seed is the suite's + k
  std::span<const TestTerrain> validation;    // terrains on which every checkpoint is scored (validation_score)
  // The suite's simulator with a J cache shared by all training runs (the methods of one training
  // seed draw the same training terrains), made on first use. Each run still counts its own
  // evaluations in a cache of its own in front of it, so budgets are as without it; J is
  // deterministic, so the records are too.
  std::function<sim::Evaluator&()> simulator;
};

// The suite's checkpoint rule, the same for every learned method: per validation terrain, the best
// of the method's candidates over the terrain's optimum, averaged with the best of its answers under
// four random inventories (one of each limited kind of the emergency-answers figures) over the best
// design within them; then the mean over terrains.
double validation_score(SuiteMethod& method, std::span<const TestTerrain> terrains, std::uint64_t seed);

enum class MethodKind { kRealTime, kSearch };  // Table I (constant query time), or a search (Table II)

struct MethodEntry {
  std::string_view name;   // as in RunRecord::method
  std::string_view label;  // as the paper's tables print it
  MethodKind kind;
  bool learned;  // trains: one instance per training seed
  std::unique_ptr<SuiteMethod> (*make)(const MethodContext& c);
};
extern const std::array<MethodEntry, 9> kMethods;
const MethodEntry* find_method(std::string_view name);  // nullptr for a name not in kMethods

// RoboGAN trains first: its simulator evaluations are the other learned methods' budget.
inline constexpr std::string_view kBudgetMethod = "robogan";

// Failure saying how to continue, once a stop signal has set `stop`.
void throw_if_stopped(const std::atomic<bool>& stop, const std::filesystem::path& out);

// A training run's metrics.csv row, the columns its learning curve uses.
struct TrainingMetricsRow {
  int iteration = 0;
  long long evaluations = 0;  // cumulative simulator evaluations
  double mean_j_m = 0;        // mean J of the iteration's proposed designs
  long long failures = -1;    // its evaluations that failed (scored 0); -1: not recorded (older runs)
};
// Failed evaluations over a training's rows; -1 when a row did not record them.
long long failed_evaluations(const std::vector<TrainingMetricsRow>& rows);
// Read by column name: RoboGAN's metrics.csv (evaluations per iteration, generated_mean_j_m) or a
// learned baseline's (cumulative evaluations, mean_j_m). std::runtime_error naming a missing column.
std::vector<TrainingMetricsRow> read_training_metrics(const std::string& csv);

}  // namespace robogan::experiments
