// The experiment suite's results: one record per (method, test terrain, run), their aggregation
// into the paper's Tables I and II plus ground-truth columns, the paper's claims checked against
// them, and the markdown report.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace robogan::experiments {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RunRecord {
  std::string method;
  int train_seed = 0;              // which training run of a learned method answered (0 for the others)
  std::uint64_t terrain_seed = 0;
  int run = 0;
  double max_j_m = 0;              // best J among the method's candidates
  int candidates = 0;
  int distinct = 0;                // distinct near-optimal solutions against the set's own best (paper)
  int near_optimal_found = 0;      // distinct candidates near-optimal against the terrain's optimum
  double optimum_m = 0;            // exhaustive optimum of the terrain
  int true_near_optimal = 0;       // near-optimal designs of all 4096
  double regret_m = 0;             // optimum - max_j
  std::string limits;              // the run's random emergency constraint, e.g. "wheel=1"
  double emergency_optimum_m = 0;  // the best design within those limits
  double emergency_filter_j_m = kNaN;       // paper: candidates within limits, else a random feasible design
  double emergency_constrained_j_m = kNaN;  // the method queried with the limits (runtime sampler, masked Q)
  std::string kit_limits;                   // the run's random inventory (emergency-answers kinds), e.g. "leg=2,wheel=1"
  double kit_optimum_m = 0;                 // the best design within it
  double kit_filter_j_m = kNaN;             // as emergency_filter_j_m, under the random inventory
  double kit_constrained_j_m = kNaN;        // as emergency_constrained_j_m, under the random inventory
  double query_s = kNaN;           // measured wall time of the query (GA: on its timed run only)
  long long evaluations = 0;       // distinct designs simulated to answer the query
  std::vector<std::string> top;    // the first candidates (up to 4), best guess first
};
nlohmann::json to_json(const RunRecord& r);
RunRecord run_from_json(const nlohmann::json& j);  // throws nlohmann::json::exception on a bad record
std::string runs_csv(const std::vector<RunRecord>& runs);

// One training run of a learned method, and the checkpoint the suite chose from it.
struct TrainingInfo {
  long long evaluations = 0;
  double wall_s = 0;
  int iterations = 0;
  int chosen_iteration = -1;   // best on the validation terrains
  double chosen_score = kNaN;  // its validation score
  long long failures = -1;     // failed evaluations (scored 0) in training; -1: not recorded
};

struct MethodInfo {
  std::string name;        // as in RunRecord::method
  std::string label;       // as the paper's tables print it
  bool real_time = false;  // Table I (constant query time) as opposed to a search
  std::vector<TrainingInfo> trainings{};  // per training seed; empty for a method that does not learn
};

// Per training seed, the mean over runs of the terrain-averaged value (the paper's "averaged over
// 10 terrains, each with 20 independent runs"); mean is the mean of those over seeds. sd is their
// standard deviation over training seeds when there are two or more, else (a method that does not
// learn, or one seed) the standard deviation over runs. query_sd: the query-to-query spread, the
// standard deviation over runs on one terrain with one training seed, averaged over both.
struct Stat {
  double mean = kNaN, sd = kNaN;
  int n = 0;                // runs, over all seeds
  double query_sd = kNaN;
  int seeds = 0;
};

struct MethodSummary {
  MethodInfo info;
  Stat max_j, distinct, near_optimal_found, regret, emergency_filter, emergency_constrained, emergency_filter_regret,
      emergency_constrained_regret, kit_filter, kit_constrained, kit_constrained_regret;
  double query_s_median = kNaN;  // over the runs that measured it
  // Mean wall time of a query: real-time methods, query_s_median; searches, their timed runs'
  // seconds per simulation times their mean simulations per query.
  double runtime_s = kNaN;
  double evaluations_mean = 0;
  int runs = 0;
  double training_evaluations = 0;  // mean over training seeds (0: does not learn)
};

std::vector<MethodSummary> summarise(const std::vector<MethodInfo>& methods, const std::vector<RunRecord>& runs);

struct Claim {
  std::string text;      // the paper's claim
  bool held = false;
  std::string evidence;  // our figures
};
std::vector<Claim> check_claims(const std::vector<MethodSummary>& s);
// The product's goals (issue 18): the better RoboGAN variant is the best real-time method on max
// distance and on each emergency column by more than the training-seed spread (the larger sd of
// the two methods compared), and RoboGAN-crowding finds the most near-optimal designs.
std::vector<Claim> check_goals(const std::vector<MethodSummary>& s);

struct TerrainTruth {
  std::uint64_t seed = 0;
  double max_height_m = 0;
  std::string optimum_design;
  double optimum_m = 0;
  int near_optimal = 0;  // count_near_optimal of its table
};

// The suite's settings that the report's protocol paragraph states.
struct Protocol {
  bool quick = false;
  int runs = 0;
  std::string controller;
  int episodes = 0;
  double duration_s = 0, dt_s = 0;
  int candidates = 0;      // designs a real-time method proposes per query
  int samples = 0;         // latent samples of a runtime query
  int ga_iterations = 0;
  double q_query_epsilon = 0;
  int train_seeds = 1;
  int robogan_iterations = 0;
  bool robogan_head = false;  // RoboGAN's rows rank with a head trained on the run's own evaluations
  int hedge = 0;              // real-time methods' hedged proposals per query (SuiteSettings::hedge)
  std::vector<std::uint64_t> validation_terrains;
};

struct ReportInputs {
  Protocol protocol;
  std::vector<TerrainTruth> terrains;  // the test terrains, in the suite's order
  std::vector<MethodSummary> summary;
  std::vector<RunRecord> runs;
  std::vector<std::string> pictures;  // file names beside report.md
  double wall_s = 0;
};
std::string report_markdown(const ReportInputs& in);
nlohmann::json summary_json(const ReportInputs& in, const std::vector<Claim>& claims);

}  // namespace robogan::experiments
