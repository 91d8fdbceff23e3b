// Training the learned controller (issue 17): evolution strategies on J's own objective, forward
// distance on block terrains (README, Learned controller, argues the choice). Each iteration
// draws `pairs` (design, terrain) tasks; each task runs the policy once at theta + sigma*eps and
// once at theta - sigma*eps (antithetic, common random numbers); the gradient estimate weighs
// eps by the signed rank of the difference, and Adam takes the step. Every `validate_every`
// iterations the policy is scored on fixed validation tasks with the full J; the best validated
// parameters are the run's policy.
//
// Deterministic from the seed: an iteration's tasks and perturbations are functions of (seed,
// iteration) alone, so a run resumed from its checkpoint continues exactly as if never stopped,
// and the number of worker processes changes nothing.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sim/evaluator.hpp"
#include "sim/modular_policy.hpp"
#include "sim/simulation.hpp"

namespace robogan::control {

struct EsConfig {
  std::uint64_t seed = 1;
  int iterations = 300;
  int pairs = 48;                 // antithetic pairs (tasks) per iteration: 2x episodes
  double sigma = 0.1;             // perturbation std in parameter units
  double learning_rate = 0.003;   // Adam (0.01 drifted: README, Learned controller)
  double weight_decay = 0.002;    // L2 pull per step, times the learning rate
  double episode_s = 10.0;        // training episodes (validation uses the J's 20 s)
  int validate_every = 20;
  int validation_tasks = 96;
  // Share of training tasks on the rougher half of the distribution (highest block at least
  // half the ceiling), where a controller can gain most; validation keeps the distribution.
  double rough_fraction = 0.5;
  // Share of training designs that mix two limb types port by port (wwwbbw, lblblb): the optima
  // of rough terrains are such mixes, which the other two kinds of draw rarely give. 0 keeps the
  // draw of the runs made before it existed.
  double mix_fraction = 0.0;
  // CRC32 of the policy the run started from (--init-policy); 0: from the tripod (zero outputs).
  std::uint32_t init_policy_crc = 0;
  // Share of training and validation tasks taken from the elites (EsState::elites): designs that
  // did well on their own training terrain, where the optimum a design answer gets is decided.
  // 0 keeps the draws of the runs made before it existed.
  double elite_fraction = 0.0;
  friend bool operator==(const EsConfig&, const EsConfig&) = default;
};

// A (design, terrain) task: designs half uniform over all 4096 (empty ports included), half
// mostly of one limb type (each port that type with probability 0.8), and in training
// mix_fraction of them, drawn first, two limb types mixed (each port either, one in eight empty);
// terrains from the training distribution, seeds with bit 63 set (training: rough_fraction of
// them on its rougher half). Validation tasks keep the first two kinds, so validation scores of
// runs with different mixes compare.
struct Task {
  Design design;
  std::uint64_t terrain_seed = 0;
  friend bool operator==(const Task&, const Task&) = default;
};
// With elites and config.elite_fraction > 0, that share of the tasks is drawn first, uniformly
// from the elites (training: rough_fraction of them on the rougher half, as the others).
Task training_task(const EsConfig& config, int iteration, int index, std::span<const Task> elites = {});
Task validation_task(std::uint64_t seed, int index, double elite_fraction = 0.0, std::span<const Task> elites = {});

// Elites from J samples grouped by terrain (head-data's chunks): each terrain's `per_terrain`
// best designs, as tasks on that terrain. Terrain k goes to validation when k % 8 == 7, else to
// training, so validation scores a policy on terrains its training never saw.
struct Elites {
  std::vector<Task> training, validation;
};
Elites elites_from_samples(std::span<const std::uint64_t> terrain_seeds, std::span<const std::vector<Design>> designs,
                           std::span<const std::vector<double>> j_m, int per_terrain);
// Each terrain's `per_terrain` best sampled designs, best first (equal J in sample order).
std::vector<std::vector<Design>> best_samples(std::span<const std::vector<Design>> designs, std::span<const std::vector<double>> j_m,
                                              int per_terrain);
// Training elites picked under `policy` rather than under the controller that made the samples:
// each training terrain's `candidates` best sampled designs run again with `full_j` (the J)
// driven by the policy, and the `per_terrain` best of them by that J are its elites. What is best
// under the tripod is not what is best under the policy being fine-tuned, and the optimum a
// design answer gets is the latter. The validation elites stay the samples' own best: picked by
// the starting policy's own J, they would score that policy highest by construction (J is
// chaotic, so any other policy's J of them regresses to the mean). Adds the episodes run to
// *episodes.
Elites rescored_elites(std::span<const std::uint64_t> terrain_seeds, std::span<const std::vector<Design>> designs,
                       std::span<const std::vector<double>> j_m, int candidates, int per_terrain, const sim::ModularPolicy& policy,
                       sim::Evaluator& full_j, std::uint64_t* episodes = nullptr, const sim::ProgressFn& progress = {});

struct EsState {
  EsConfig config;
  int iteration = 0;                // iterations done
  std::uint64_t episodes = 0;       // simulated episodes so far, validation included
  double wall_s = 0;                // time spent so far, over all sessions
  std::vector<double> theta, adam_m, adam_v;
  double best_validation_m = -1e300;
  int best_iteration = -1;          // -1: not validated yet
  std::vector<double> best_theta;
  Elites elites;                    // what config.elite_fraction draws from; empty without
};

// From the tripod (a network whose output layers are zero), or, with `start`, from its
// parameters; the state's config.init_policy_crc names the start (0: the tripod).
// knees: the run's policy drives the knees too (the start, the tripod's zero network or the
// policy given, gains knee inputs and outputs at zero weight; a checkpoint's parameter count
// records it).
EsState initial_state(const EsConfig& config, const sim::ModularPolicy* start = nullptr, Elites elites = {}, bool knees = false);
// The policy of a run's parameters (EsState::theta, best_theta), of either shape.
sim::ModularPolicy policy_of(const std::vector<double>& theta);

// What one iteration measured (a row of metrics.csv).
struct IterationReport {
  int iteration = 0;
  double train_mean_m = 0;           // mean distance over the iteration's 2 * pairs episodes
  double validation_m = 0;           // mean J over the validation tasks, when validated
  bool validated = false;
};

// What a run simulates with, local forked workers or MPI ranks alike (make_batch_evaluator):
// `training` with training_sim_config (one episode of episode_s from the centre start), and
// `validation` with the full J (sim::SimConfig{}). Every job carries its own policy
// (EvalJob::policy), so results depend on the jobs alone, not on who ran them.
sim::SimConfig training_sim_config(const EsConfig& config);
struct EsEvaluators {
  sim::Evaluator& training;
  sim::Evaluator& validation;
};

// One iteration. std::runtime_error when an episode fails (its worker died or ran away): a lost
// episode would bias the gradient, so the iteration is not taken; resume from the checkpoint.
IterationReport es_iteration(EsState& state, const EsEvaluators& evaluators);

// Mean J of a policy over the validation tasks; also what the tripod scores there when policy
// has zero output layers.
double validation_score(const EsState& state, const sim::ModularPolicy& policy, sim::Evaluator& validation,
                        std::uint64_t* episodes = nullptr);

// The checkpoint file: "RGES", version, payload bytes, CRC32, then the state.
std::string serialize_state(const EsState& state);
bool parse_state(std::string_view bytes, EsState* state, std::string* error);

}  // namespace robogan::control
