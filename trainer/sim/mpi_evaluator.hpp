// Batch evaluation across the ranks of an MPI job (`mpirun -np N robogan-train ...`). Rank 0 runs the command and hands
// out work; every other rank sits in mpi_worker_loop() and evaluates. Built only with MPI
// (ROBOGAN_MPI, see the top-level CMakeLists.txt).
//
// Protocol (MPI_COMM_WORLD, one message kind per tag, messages between a pair never overtake):
//   0 -> w  context   the SimConfig (with its learned policy, if any) and the terrains of one
//                     evaluate() call, once per call and worker, before that worker's first batch;
//   0 -> w  batch     the jobs' own policies (EvalJob::policy) this worker has not had in this
//                     call, then (design index, terrain slot, policy slot) triples: 6 bytes per job;
//   w -> 0  results   the batch's EvalResults in batch order: 16 bytes per job;
//   w -> 0  alive     a heartbeat, at most one a second, while a long batch runs;
//   0 -> w  stop      leave the worker loop.
// Work goes out in guided batches (large first, shrinking towards the end, so ranks finish
// together although episodes differ in length), two batches in flight per worker so that a
// worker never waits for rank 0. Results depend only on the job (simulation.hpp), so they are
// bit-identical to the single-process run whichever rank did the work.
//
// Faults: a worker evaluates each batch through a one-process ProcessPoolEvaluator, so a crash or
// a runaway episode scores kWorkerFailed exactly as in the local run. A rank from which nothing
// arrives for rank_timeout_s while it holds work is taken for dead or hung. When a rank dies,
// Open MPI's mpirun sends SIGTERM to the others about a second later and SIGKILL one second
// after that (odls_base_sigkill_timeout): rank 0 therefore watches for SIGTERM while it waits.
// Either way evaluate() throws RankFailure, and the process must end with mpi_abort()
// (MPI_Finalize would wait forever for the lost rank); mpi_broken() says so.
#pragma once

#include <stdexcept>

#include "evaluator.hpp"

namespace robogan::sim {

// A rank died or hung: the MPI job cannot go on.
struct RankFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// True when an MPI launcher started this process (Open MPI's mpirun, or a PMI/PMIx launcher
// such as srun): only then does robogan-train call MPI_Init, so a plain run is untouched.
bool launched_by_mpi();

// MPI_Init (once); returns this process' rank. world_size() is 1 before it.
int mpi_init(int* argc, char*** argv);
int world_size();
// Rank 0: tells every worker to stop, then MPI_Finalize. Call at most once.
void mpi_finish();
// Ends the whole job at once with the given exit status (after a RankFailure).
[[noreturn]] void mpi_abort(int status);
// True once a RankFailure was thrown: end with mpi_abort(), not mpi_finish().
bool mpi_broken();

// The loop of ranks 1..N-1: evaluate what rank 0 sends until it says stop. Returns the exit status.
int mpi_worker_loop();

class MpiEvaluator final : public Evaluator {
 public:
  // On rank 0 of a job of at least two ranks. job_timeout_s bounds one episode on a worker as in
  // ProcessPoolEvaluator; rank_timeout_s <= 0 means job_timeout_s + 30 s.
  // While it exists, SIGTERM makes evaluate() throw RankFailure and still reaches the handler
  // installed before it.
  explicit MpiEvaluator(SimConfig config = {}, double job_timeout_s = kJobTimeout_s, double rank_timeout_s = 0.0);
  ~MpiEvaluator() override;
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;
  std::vector<EvalResult> evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress = {}) override;
  int workers() const override { return world_size() - 1; }

 private:
  SimConfig config_;
  double job_timeout_s_;
  double rank_timeout_s_;
};

}  // namespace robogan::sim
