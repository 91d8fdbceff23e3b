#include <gtest/gtest.h>

#include <algorithm>
#include <random>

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

TEST(ProcessPool, AStalledWorkerIsReplacedAndItsJobReported) {
  // A timeout far below one episode's cost: every job's worker is killed and replaced, the call
  // still returns, and every job says its worker failed.
  const Terrain t = terrain_from_seed(1);
  const std::vector<EvalJob> jobs(3, EvalJob{*parse_design("bbbbbb"), &t});
  SimConfig slow;
  slow.duration_s = 3600;  // minutes of work per job
  slow.early_stops = false;
  const auto res = ProcessPoolEvaluator(slow, 2, 0.2).evaluate(jobs);
  ASSERT_EQ(res.size(), jobs.size());
  for (const EvalResult& r : res) {
    EXPECT_EQ(r.reason, StopReason::kWorkerFailed);
    EXPECT_EQ(r.distance_m, 0.0);
  }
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
