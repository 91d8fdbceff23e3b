#include "evaluator.hpp"

#include <poll.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "learned_controller.hpp"
#include "robogan/random.hpp"

namespace robogan::sim {

int online_cores() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

EvalResult evaluate_job(const EvalJob& job, const SimConfig& config) {
  if (job.policy == nullptr) return simulate(job.design, *job.terrain, config);
  // Not owned: the job's policy outlives the call.
  LearnedController controller(std::shared_ptr<const ModularPolicy>(std::shared_ptr<void>(), job.policy));
  return simulate(job.design, *job.terrain, config, controller);
}

std::vector<EvalResult> SerialEvaluator::evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress) {
  std::vector<EvalResult> out;
  out.reserve(jobs.size());
  for (const EvalJob& job : jobs) {
    out.push_back(evaluate_job(job, config_));
    if (progress) progress(out.size(), jobs.size());
  }
  return out;
}

namespace {

struct WireResult {  // what a worker sends back: fixed size, written in one write()
  std::uint32_t job;
  EvalResult result;
};

bool write_all(int fd, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t w = ::write(fd, c, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    c += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool read_all(int fd, void* p, std::size_t n) {
  char* c = static_cast<char*>(p);
  while (n > 0) {
    const ssize_t r = ::read(fd, c, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    c += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// Longer than poll() can overrun on a busy machine: beyond it the pool was stopped.
constexpr std::chrono::seconds kStallSlack{1};

struct Worker {
  pid_t pid = -1;
  int to_child = -1, from_child = -1;
  long job = -1;  // in flight, or -1
  std::chrono::steady_clock::time_point started;
};

[[noreturn]] void worker_main(int in, int out, std::span<const EvalJob> jobs, const SimConfig& cfg, pid_t parent,
                              const sigset_t& parent_mask) {
  // Ctrl-C reaches the whole process group: the parent decides what to do (a trainer finishes
  // its checkpoint) and retires the workers. A worker whose parent died ends on the closed pipe,
  // or, mid-episode (a parent killed by a second Ctrl-C), by PDEATHSIG.
  signal(SIGINT, SIG_IGN);
  signal(SIGTERM, SIG_IGN);
  sigprocmask(SIG_SETMASK, &parent_mask, nullptr);  // spawn() blocked them across fork
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(0);  // the parent died before prctl
  std::uint32_t index = 0;
  // An exception must not unwind into the parent's code, which this forked copy shares: the
  // worker says why in one line and dies, and the pool treats that as any death (one retry,
  // then the job is reported failed by design).
  try {
    while (read_all(in, &index, sizeof index)) {
      WireResult w{index, evaluate_job(jobs[index], cfg)};
      if (!write_all(out, &w, sizeof w)) break;
    }
  } catch (const std::exception& e) {
    const std::string line = std::string(program_invocation_short_name) + ": worker " + std::to_string(getpid()) +
                             ", design " + to_string(jobs[index].design) + ": " + e.what() + "\n";
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
    _exit(1);
  }
  _exit(0);
}

Worker spawn(std::span<const EvalJob> jobs, const SimConfig& cfg, std::vector<Worker>& others) {
  int down[2], up[2];
  if (pipe(down) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (pipe(up) != 0) {
    const int pipe_errno = errno;
    ::close(down[0]);
    ::close(down[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(pipe_errno));
  }
  // Until the child ignores them, a Ctrl-C would run the parent's handler in it (or, as a second
  // Ctrl-C, kill it): block them across fork; the parent gets a pending one when it unblocks.
  sigset_t stops, before;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  sigprocmask(SIG_BLOCK, &stops, &before);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    for (const Worker& o : others) {  // a worker holds no other worker's pipes
      if (o.pid > 0) { ::close(o.to_child); ::close(o.from_child); }
    }
    ::close(down[1]);
    ::close(up[0]);
    worker_main(down[0], up[1], jobs, cfg, parent, before);
  }
  const int fork_errno = errno;
  sigprocmask(SIG_SETMASK, &before, nullptr);
  if (pid < 0) {
    for (const int fd : {down[0], down[1], up[0], up[1]}) ::close(fd);
    throw std::runtime_error(std::string("fork: ") + std::strerror(fork_errno));
  }
  ::close(down[0]);
  ::close(up[1]);
  Worker w;
  w.pid = pid;
  w.to_child = down[1];
  w.from_child = up[0];
  return w;
}

void retire(Worker& w, bool kill_it) {
  if (w.pid <= 0) return;
  ::close(w.to_child);
  ::close(w.from_child);
  if (kill_it) ::kill(w.pid, SIGKILL);
  int status = 0;
  while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {}
  w = Worker{};
}

}  // namespace

std::string worker_failure_text(const EvalJob& job) {
  char timeout[32];
  std::snprintf(timeout, sizeof timeout, "%g", kJobTimeout_s);
  return "design " + to_string(job.design) + " on terrain seed " + std::to_string(job.terrain->params.seed) + ": its worker failed " +
         std::to_string(kJobAttempts) + " times (a crash, or no result in " + timeout + " s)";
}

std::optional<std::string> worker_failure(std::span<const EvalJob> jobs, std::span<const EvalResult> results) {
  std::size_t failed = 0, first = 0;
  for (std::size_t i = 0; i < results.size(); ++i)
    if (results[i].reason == StopReason::kWorkerFailed && failed++ == 0) first = i;
  if (failed == 0) return std::nullopt;
  return worker_failure_text(jobs[first]) + (failed > 1 ? ", and " + std::to_string(failed - 1) + " more jobs" : std::string()) +
         "; nothing of it is measured";
}

ProcessPoolEvaluator::ProcessPoolEvaluator(SimConfig config, int workers, double job_timeout_s)
    : config_(config), workers_(workers > 0 ? workers : online_cores()), job_timeout_s_(job_timeout_s) {}

std::vector<EvalResult> ProcessPoolEvaluator::evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress) {
  std::vector<EvalResult> out(jobs.size());
  if (jobs.empty()) return out;
  init_physics();  // before fork, so workers start initialised
  // A worker that dies must not kill us with SIGPIPE when we write its next job.
  struct sigaction ignore{}, old{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &old);

  const std::size_t n_workers = std::min<std::size_t>(static_cast<std::size_t>(workers_), jobs.size());
  std::vector<Worker> pool;
  pool.reserve(n_workers);
  // Whatever ends the batch (a progress callback that throws, a failed fork or poll), no worker
  // outlives it: one left would keep its pipes and block on the next job forever.
  struct PoolGuard {
    std::vector<Worker>& pool;
    const struct sigaction& old_sigpipe;
    ~PoolGuard() {
      for (Worker& w : pool) retire(w, true);
      sigaction(SIGPIPE, &old_sigpipe, nullptr);
    }
  } guard{pool, old};
  std::size_t next = 0, done = 0;
  std::vector<std::uint8_t> attempts(jobs.size(), 0);
  auto send = [&](Worker& w, std::uint32_t index) {
    // A worker gone before it could take the job fails the write; its closed pipe then reads as a
    // death in flight, an attempt like any other, so a machine whose new workers all die at once
    // ends each job after kJobAttempts instead of spawning forever.
    (void)write_all(w.to_child, &index, sizeof index);
    w.job = index;
    w.started = std::chrono::steady_clock::now();
    ++attempts[index];
  };
  auto give = [&](Worker& w) {
    if (next < jobs.size()) send(w, static_cast<std::uint32_t>(next++));
    else w.job = -1;
  };
  auto fail_job = [&](Worker& w) {
    const auto index = static_cast<std::uint32_t>(w.job);
    // Each job's episodes start from the same physics state in any process, so a second worker
    // gives the J the first would have: a killed or stalled worker changes no result.
    const bool again = attempts[index] < kJobAttempts;
    if (!again) {
      out[index] = {0.0, StopReason::kWorkerFailed, 0.0f};
      ++done;
    }
    if (progress) progress(done, jobs.size());  // also a sign of life for an MPI rank
    retire(w, true);
    w = spawn(jobs, config_, pool);
    if (again) send(w, index);
    else give(w);
  };
  for (std::size_t i = 0; i < n_workers; ++i) {
    pool.push_back(spawn(jobs, config_, pool));
    give(pool.back());
  }
  std::vector<pollfd> fds(n_workers);
  const int poll_ms = static_cast<int>(std::clamp(job_timeout_s_ * 250.0, 10.0, 1000.0));
  auto polled = std::chrono::steady_clock::now();
  while (done < jobs.size()) {
    for (std::size_t i = 0; i < n_workers; ++i) fds[i] = {pool[i].job >= 0 ? pool[i].from_child : -1, POLLIN, 0};
    const int r = ::poll(fds.data(), fds.size(), poll_ms);
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    const auto now = std::chrono::steady_clock::now();
    const auto stopped = stopped_between(polled, now, std::chrono::milliseconds(poll_ms) + kStallSlack);
    for (Worker& w : pool) w.started += stopped;
    polled = now;
    for (std::size_t i = 0; i < n_workers; ++i) {
      Worker& w = pool[i];
      if (w.job < 0) continue;
      if (r > 0 && (fds[i].revents & (POLLIN | POLLHUP | POLLERR))) {
        WireResult res{};
        if (read_all(w.from_child, &res, sizeof res) && res.job == static_cast<std::uint32_t>(w.job)) {
          out[res.job] = res.result;
          ++done;
          if (progress) progress(done, jobs.size());
          give(w);
        } else {
          fail_job(w);  // died mid-episode (crash, abort, OOM kill)
        }
      } else if (std::chrono::duration<double>(now - w.started).count() > job_timeout_s_) {
        fail_job(w);
      }
    }
  }
  for (Worker& w : pool) retire(w, false);
  return out;
}

std::uint64_t CachedEvaluator::key(const EvalJob& job) {
  return mix_seed(terrain_id(*job.terrain), static_cast<std::uint64_t>(design_index(job.design)));
}

std::vector<EvalResult> CachedEvaluator::evaluate(std::span<const EvalJob> jobs, const ProgressFn& progress) {
  std::vector<EvalResult> out(jobs.size());
  std::vector<EvalJob> todo;
  std::vector<std::uint64_t> todo_keys;
  std::unordered_map<std::uint64_t, std::size_t> in_batch;  // duplicates within the batch run once
  std::vector<std::size_t> slot(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].policy != nullptr) throw std::invalid_argument("CachedEvaluator: a job with its own policy has no cache key");
    const std::uint64_t k = key(jobs[i]);
    if (const auto hit = cache_.find(k); hit != cache_.end()) {
      ++hits_;
      slot[i] = SIZE_MAX;
      out[i] = hit->second;
      continue;
    }
    const auto [it, fresh] = in_batch.try_emplace(k, todo.size());
    if (fresh) {
      todo.push_back(jobs[i]);
      todo_keys.push_back(k);
      ++misses_;
    } else {
      ++hits_;
    }
    slot[i] = it->second;
  }
  const std::vector<EvalResult> fresh = inner_->evaluate(todo, progress);
  for (std::size_t t = 0; t < todo.size(); ++t) {
    // A failed worker is not a property of the design: do not remember it.
    if (fresh[t].reason != StopReason::kWorkerFailed) cache_.emplace(todo_keys[t], fresh[t]);
  }
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (slot[i] != SIZE_MAX) out[i] = fresh[slot[i]];
  }
  return out;
}

}  // namespace robogan::sim
