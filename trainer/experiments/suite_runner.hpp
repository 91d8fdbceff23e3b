// The experiment suite "paper": every method of the paper's Tables I and II on unseen test
// terrains against each terrain's exhaustive optimum, as one resumable run into a directory:
//
//   ground-truth/   exhaustive tables of the test terrains (or a directory of the caller's)
//   train/<method>/ the learned methods' training runs: checkpoint, metrics.csv
//   runs.json       one record per (method, terrain, run), rewritten after each method and terrain
//   runs.csv        the same as CSV; summary.json; report.md and its PNG pictures
//
// Stages are skipped when their output is there: an interrupted suite continues where it was.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "experiments/report.hpp"
#include "gan/train_config.hpp"
#include "sim/simulation.hpp"

namespace robogan::experiments {

// Test terrains: seeds below 2^63, which training never draws (its terrains have bit 63 set).
inline constexpr std::uint64_t kFirstTestTerrain = 1001;
// Validation terrains: the learned methods' checkpoints are chosen on these, never on test terrains.
inline constexpr std::uint64_t kFirstValidationTerrain = 2001;

// RoboGAN's iterations in the full suite (`experiment --iterations`); its evaluations are every
// learned method's budget. 80: five learned methods on two training seeds fit 150 minutes on this
// 2-core machine at its slower speed (150 iterations took about 220 minutes there; README).
inline constexpr int kSuiteIterations = 80;

struct SuiteSettings {
  bool quick = false;
  std::vector<std::uint64_t> terrains;             // test terrain seeds
  std::vector<std::uint64_t> validation_terrains;  // checkpoint selection (validation_score); disjoint from terrains
  int train_seeds = 2;                  // training runs per learned method: figures are mean ± sd over them
  // RoboGAN's rows with a performance head trained on the run's own evaluations (no simulation
  // beyond its budget), ranking designs under limits as the shipped model does.
  bool robogan_head = false;
  // Hedged answers (README): each real-time method's last `hedge` proposals of a query do without
  // the module type its proposals above rely on most, each its own best answer without that type.
  // 0: the paper's protocol. Queries only: training and the checkpoint choice are the same.
  int hedge = 0;
  int runs = 20;                        // independent runs per method, training seed and terrain
  int candidates = 10;                  // designs a real-time method proposes per query
  int samples = 64;                     // latent samples of a runtime query
  int ga_iterations = 50;
  gan::TrainConfig robogan;             // RoboGAN's training, and the J of every table (its controller too)
  std::uint64_t seed = 1;               // of every random choice of the suite
  int threads = 0;                      // simulation workers: not part of the suite's identity

  sim::SimConfig sim() const;
  std::string controller_label() const;  // "tripod", or "learned" and the policy's hash
  nlohmann::json to_json() const;  // suite.json: a suite continues only with the same
};

// The paper's suite: the default preset on 10 test terrains, 20 runs, 2 training seeds, checkpoints
// chosen on 15 validation terrains; quick: a smoke run of a few minutes that checks every stage and
// method runs, not the paper's numbers.
SuiteSettings paper_suite(bool quick, std::uint64_t seed);

struct SuiteResult {
  nlohmann::json summary;  // as summary.json
  std::vector<MethodSummary> methods;
  std::vector<Claim> claims;
  std::filesystem::path report;  // report.md
  double wall_s = 0;             // of all the suite's sessions
};

// Runs the suite into `out`, or continues it there; exhaustive tables are read from (or computed
// into) truth_dir. Throws cli::UsageError or cli::Failure, also when SIGINT or SIGTERM stops it.
SuiteResult run_suite(const SuiteSettings& s, const std::filesystem::path& out, const std::filesystem::path& truth_dir);

}  // namespace robogan::experiments
