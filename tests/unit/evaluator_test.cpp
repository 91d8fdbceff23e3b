#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <random>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "gan/trainer.hpp"
#include "sim/evaluator.hpp"

namespace robogan::sim {
namespace {

SimConfig short_episodes() {
  SimConfig c;
  c.duration_s = 3.0;
  return c;
}

std::vector<EvalJob> some_jobs(const std::vector<Terrain>& terrains, int stride) {
  std::vector<EvalJob> jobs;
  for (const Terrain& t : terrains) {
    for (int i = 0; i < kDesignCount; i += stride) jobs.push_back({design_from_index(i), &t});
  }
  return jobs;
}

// Episodes long enough (tens of ms) for a kill or a stop to land in the middle of one.
SimConfig long_episodes() {
  SimConfig c;
  c.duration_s = 30;
  c.early_stops = false;
  return c;
}

std::vector<EvalJob> spread_jobs(const Terrain& t, int count, int stride) {
  std::vector<EvalJob> jobs;
  for (int i = 0; i < count; ++i) jobs.push_back({design_from_index(i * stride), &t});
  return jobs;
}

}  // namespace

TEST(ProcessPool, ResultsDoNotDependOnWorkerCountOrOrder) {
  const std::vector<Terrain> terrains{terrain_from_seed(1), terrain_from_seed(2)};
  const auto jobs = some_jobs(terrains, 97);
  const auto serial = SerialEvaluator(short_episodes()).evaluate(jobs);
  const auto one = ProcessPoolEvaluator(short_episodes(), 1).evaluate(jobs);
  const auto two = ProcessPoolEvaluator(short_episodes(), 2).evaluate(jobs);
  EXPECT_EQ(serial, one);
  EXPECT_EQ(one, two);

  std::vector<std::size_t> perm(jobs.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(4));
  std::vector<EvalJob> shuffled;
  for (std::size_t i : perm) shuffled.push_back(jobs[i]);
  const auto three = ProcessPoolEvaluator(short_episodes(), 3).evaluate(shuffled);
  for (std::size_t k = 0; k < perm.size(); ++k) EXPECT_EQ(three[k], one[perm[k]]);
}

TEST(ProcessPool, ReportsProgressUpToTheTotal) {
  const std::vector<Terrain> terrains{terrain_from_seed(1)};
  const auto jobs = some_jobs(terrains, 512);
  std::size_t last = 0, calls = 0;
  ProcessPoolEvaluator(short_episodes(), 2).evaluate(jobs, [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, jobs.size());
    EXPECT_EQ(done, last + 1);
    last = done;
    ++calls;
  });
  EXPECT_EQ(calls, jobs.size());
}

// The pids of this process's children, from /proc.
std::vector<pid_t> children() {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');  // "pid (comm) state ppid ..."; comm may hold spaces
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == getpid()) out.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

TEST(ProcessPool, AKilledWorkersJobRunsAgainWithTheSameResult) {
  // kill -9 of a worker mid-episode (OOM killer, an operator): its job runs on a fresh worker and
  // every J is a straight run's, so a table or a training run is not changed by it.
  const Terrain t = terrain_from_seed(1);
  const std::vector<EvalJob> jobs = spread_jobs(t, 6, 683);
  const SimConfig c = long_episodes();
  const auto straight = SerialEvaluator(c).evaluate(jobs);
  int killed = 0;
  const auto res = ProcessPoolEvaluator(c, 2).evaluate(jobs, [&](std::size_t done, std::size_t) {
    if (done != 1 || killed > 0) return;
    for (const pid_t child : children()) killed += kill(child, SIGKILL) == 0;
  });
  EXPECT_GT(killed, 0);
  EXPECT_EQ(res, straight);
}

std::size_t open_fds() {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator("/proc/self/fd"), {}));
}

TEST(ProcessPool, AnAbandonedBatchLeavesNoWorkerNorPipe) {
  // A caller's progress callback that throws (a stop it checks, a full disk) ends the batch: the
  // exception reaches the caller, and no worker is left blocked on its pipe, nor a pipe open,
  // nor SIGPIPE ignored for the rest of the process.
  const Terrain t = terrain_from_seed(1);
  const std::vector<EvalJob> jobs = spread_jobs(t, 40, 97);
  const std::size_t fds_before = open_fds();
  struct Stop {};
  EXPECT_THROW(ProcessPoolEvaluator(short_episodes(), 2).evaluate(jobs, [](std::size_t done, std::size_t) {
    if (done == 3) throw Stop{};
  }),
               Stop);
  EXPECT_TRUE(children().empty());
  EXPECT_EQ(open_fds(), fds_before);
  struct sigaction now{};
  sigaction(SIGPIPE, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
}

TEST(ProcessPool, AStalledWorkerIsReplacedAndItsJobReported) {
  // A timeout far below one episode's cost: every job's worker is killed and replaced, each job
  // runs kJobAttempts times, the call still returns, and every job says its worker failed.
  const Terrain t = terrain_from_seed(1);
  const std::vector<EvalJob> jobs(3, EvalJob{*parse_design("bbbbbb"), &t});
  SimConfig slow;
  slow.duration_s = 3600;  // minutes of work per job
  slow.early_stops = false;
  int calls = 0;  // one per failed attempt, the last of each job counting it as done
  const auto res = ProcessPoolEvaluator(slow, 2, 0.2).evaluate(jobs, [&](std::size_t, std::size_t) { ++calls; });
  EXPECT_EQ(calls, static_cast<int>(jobs.size()) * kJobAttempts);
  ASSERT_EQ(res.size(), jobs.size());
  for (const EvalResult& r : res) {
    EXPECT_EQ(r.reason, StopReason::kWorkerFailed);
    EXPECT_EQ(r.distance_m, 0.0);
  }
  EXPECT_EQ(worker_failure_text(jobs[0]), "design bbbbbb on terrain seed 1: its worker failed 2 times (a crash, or no result in 120 s)");
  // Training never takes such a job for J 0: it stops (train then names its checkpoint).
  ProcessPoolEvaluator stalling(slow, 2, 0.2);
  const std::vector<Design> designs{*parse_design("bbbbbb")};
  const std::vector<int> on{0};
  EXPECT_THROW(gan::score(stalling, designs, on, {&t, 1}), WorkerFailure);
}

TEST(StoppedBetween, IsTheWholeGapWhenLongerThanOneTurnElseZero) {
  using namespace std::chrono;
  const steady_clock::time_point t0{};
  EXPECT_EQ(stopped_between(t0, t0 + seconds(5), seconds(1)), seconds(5));
  EXPECT_EQ(stopped_between(t0, t0 + milliseconds(300), seconds(1)), steady_clock::duration::zero());
  EXPECT_EQ(stopped_between(t0, t0 + seconds(1), seconds(1)), steady_clock::duration::zero());
}

TEST(ProcessPool, APausedRunComesBackWithTheSameResults) {
  // kill -STOP of the whole job (Ctrl-Z) for longer than the timeout, mid-evaluation: on SIGCONT
  // no episode counts as failed and the results are a straight run's. The test runs in a process
  // group of its own so that the stop reaches only it and its workers.
  ASSERT_EQ(setpgid(0, 0), 0);
  const Terrain t = terrain_from_seed(1);
  const std::vector<EvalJob> jobs = spread_jobs(t, 8, 331);
  const SimConfig c = long_episodes();
  const auto straight = SerialEvaluator(c).evaluate(jobs);
  const pid_t group = getpgrp();
  const pid_t stopper = fork();
  ASSERT_GE(stopper, 0);
  if (stopper == 0) {
    setpgid(0, 0);  // outside the group it stops
    usleep(200'000);
    kill(-group, SIGSTOP);
    sleep(3);
    kill(-group, SIGCONT);
    _exit(0);
  }
  const auto paused = ProcessPoolEvaluator(c, 2, 2.0).evaluate(jobs);
  int status = 0;
  waitpid(stopper, &status, 0);
  EXPECT_EQ(paused, straight);
}

TEST(Cache, SecondLookupIsAHitWithTheSameResult) {
  const std::vector<Terrain> terrains{terrain_from_seed(1), terrain_from_seed(2)};
  auto jobs = some_jobs(terrains, 401);
  jobs.push_back(jobs.front());  // a duplicate inside one batch runs once
  CachedEvaluator cached(std::make_unique<SerialEvaluator>(short_episodes()));
  const auto first = cached.evaluate(jobs);
  EXPECT_EQ(cached.misses(), jobs.size() - 1);
  EXPECT_EQ(cached.hits(), 1u);
  EXPECT_EQ(first.front(), first.back());
  const auto second = cached.evaluate(jobs);
  EXPECT_EQ(second, first);
  EXPECT_EQ(cached.misses(), jobs.size() - 1);
  EXPECT_EQ(cached.hits(), 1u + jobs.size());
  // The same design on another terrain is another key.
  Terrain other = terrains[0];
  other.blocks[0].height_m += 0.01;
  const EvalJob changed{jobs[0].design, &other};
  cached.evaluate({&changed, 1});
  EXPECT_EQ(cached.misses(), jobs.size());
}

}  // namespace robogan::sim
