// Batch evaluation of (design, terrain) pairs. Implementations:
//   SerialEvaluator       in this process, one after another;
//   ProcessPoolEvaluator  forked worker processes, one episode at a time each. ODE's QuickStep
//                         draws from a process-global random state, so threads would make results
//                         depend on scheduling (PHYSICS.md); separate processes, each episode starting
//                         from the same random state, give results that depend only on the job;
//   CachedEvaluator       a memo cache in front of any other, keyed by (terrain id, design).
// A distributed backend implements the same interface.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "simulation.hpp"

namespace robogan::sim {

struct EvalJob {
  Design design;
  const Terrain* terrain = nullptr;  // must outlive the evaluate() call
  // When set, the job drives with this learned policy instead of the evaluator's controller:
  // the controller's training (control/policy_es.hpp) runs a batch of perturbed policies at once.
  // Must outlive the evaluate() call; CachedEvaluator refuses such jobs (a policy has no cache key).
  const ModularPolicy* policy = nullptr;
};

// J of one job with `config` (its own policy, if it names one): what every evaluator computes.
EvalResult evaluate_job(const EvalJob& job, const SimConfig& config);

// Called as results arrive: (done, total).
using ProgressFn = std::function<void(std::size_t, std::size_t)>;

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // One result per job, in job order, whatever order the work was done in.
  virtual std::vector<EvalResult> evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress = {}) = 0;
  virtual int workers() const = 0;
};

class SerialEvaluator final : public Evaluator {
 public:
  explicit SerialEvaluator(SimConfig config = {}) : config_(config) {}
  std::vector<EvalResult> evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress = {}) override;
  int workers() const override { return 1; }

 private:
  SimConfig config_;
};

// An episode takes 30-90 ms here; one still running after this many wall seconds is taken as hung.
inline constexpr double kJobTimeout_s = 120.0;
// A job whose worker dies or hangs runs again on a fresh worker, up to this many runs in all.
inline constexpr int kJobAttempts = 2;

// "design D on terrain seed N: its worker failed 2 times (a crash, or no result in 120 s)": a job
// whose result is StopReason::kWorkerFailed measured nothing, and is never to be taken as J 0.
std::string worker_failure_text(const EvalJob& job);
// That text for the first such job of a batch (with how many more, and "nothing of it is
// measured"), or nullopt when every job has a J: the one check every consumer of J makes.
std::optional<std::string> worker_failure(std::span<const EvalJob> jobs, std::span<const EvalResult> results);
struct WorkerFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ProcessPoolEvaluator final : public Evaluator {
 public:
  // workers <= 0: one per online core. A job running longer than job_timeout_s wall seconds,
  // or whose worker dies, runs again on a fresh worker; after kJobAttempts such runs it gets
  // StopReason::kWorkerFailed. Time the whole pool was stopped (SIGSTOP, Ctrl-Z) does not count.
  explicit ProcessPoolEvaluator(SimConfig config = {}, int workers = 0, double job_timeout_s = kJobTimeout_s);
  std::vector<EvalResult> evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress = {}) override;
  int workers() const override { return workers_; }

 private:
  SimConfig config_;
  int workers_;
  double job_timeout_s_;
};

class CachedEvaluator final : public Evaluator {
 public:
  explicit CachedEvaluator(std::unique_ptr<Evaluator> inner) : inner_(std::move(inner)) {}
  std::vector<EvalResult> evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress = {}) override;
  int workers() const override { return inner_->workers(); }

  // Preloads a result known from elsewhere (an exhaustive table of the same configuration).
  void insert(const EvalJob& job, const EvalResult& result) { cache_[key(job)] = result; }
  std::uint64_t hits() const { return hits_; }
  std::uint64_t misses() const { return misses_; }
  std::size_t size() const { return cache_.size(); }

 private:
  static std::uint64_t key(const EvalJob& job);
  std::unique_ptr<Evaluator> inner_;
  std::unordered_map<std::uint64_t, EvalResult> cache_;
  std::uint64_t hits_ = 0, misses_ = 0;
};

int online_cores();

// The time between two turns of a polling loop when it exceeds `turn`, the longest a turn may
// take, else zero: then the whole job was stopped (Ctrl-Z, kill -STOP), and the pool's episode
// limit and rank 0's hang check leave out all of it, since nobody was watching during it. (Leaving
// out only the excess gave a rank just its limit less `turn` to speak again after the job went
// on, which a loaded machine sometimes missed.)
inline std::chrono::steady_clock::duration stopped_between(std::chrono::steady_clock::time_point before,
                                                           std::chrono::steady_clock::time_point now,
                                                           std::chrono::steady_clock::duration turn) {
  return now - before > turn ? now - before : std::chrono::steady_clock::duration::zero();
}

}  // namespace robogan::sim
