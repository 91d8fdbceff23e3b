#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>

#include "sim/simulation.hpp"

namespace robogan::sim {
namespace {

Design D(const char* s) { return *parse_design(s); }
Terrain flat() { return Terrain{}; }

}  // namespace

TEST(Simulation, EmptyDesignDoesNotMove) {
  const EvalResult r = simulate(D("nnnnnn"), terrain_from_seed(2));
  EXPECT_NEAR(r.distance_m, 0.0, 0.01);
  EXPECT_FALSE(is_failure(r.reason));
}

TEST(Simulation, EachModuleTypeMovesForwardOnFlatGround) {
  for (const char* d : {"llllll", "wwwwww", "bbbbbb"}) {
    const EvalResult r = simulate(D(d), flat());
    EXPECT_GT(r.distance_m, 1.0) << d;
    EXPECT_FALSE(is_failure(r.reason)) << d;
  }
}

TEST(Simulation, WheelsOutrunLegsOnFlatGround) {
  EXPECT_GT(simulate(D("wwwwww"), flat()).distance_m, 2 * simulate(D("llllll"), flat()).distance_m);
}

// A wall across the course, `height_m` high and 0.6 m deep, 1.2 m ahead.
static Terrain wall(double height_m) {
  Terrain t;
  t.blocks.push_back({1.5, 0.0, 0.6, 4.0, height_m});
  return t;
}

// The terrain decides the design (README, Terrains): a wheel of 0.105 m climbs a low step but
// not a 0.12-m one; legs step over 0.12 m and 0.16 m; leg-wheels roll like wheels on flat ground
// and walk over the 0.12-m step when rolling stalls.
TEST(Simulation, LegsClimbWhatStopsWheels) {
  for (double h : {0.12, 0.16}) {
    const double legs = simulate(D("llllll"), wall(h)).distance_m;
    const double wheels = simulate(D("wwwwww"), wall(h)).distance_m;
    EXPECT_LT(wheels, 1.2) << h;  // stopped at the wall's face
    EXPECT_GT(legs, 3.0) << h;    // on and over it
  }
  EXPECT_GT(simulate(D("wwwwww"), wall(0.06)).distance_m, 10.0);
}

TEST(Simulation, LegWheelsRollAndClimb) {
  const double on_flat = simulate(D("bbbbbb"), flat()).distance_m;
  EXPECT_GT(on_flat, 2 * simulate(D("llllll"), flat()).distance_m);
  EXPECT_GT(on_flat, 0.9 * simulate(D("wwwwww"), flat()).distance_m);
  const double over_step = simulate(D("bbbbbb"), wall(0.12)).distance_m;
  EXPECT_GT(over_step, 3.0);
  EXPECT_GT(over_step, 2 * simulate(D("wwwwww"), wall(0.12)).distance_m);
}

// On flat ground wheels roll at the drive's top speed (ramped up over the gait's first half
// second) without slipping or creeping sideways: the drive, its limits and the tyre friction agree.
TEST(Simulation, WheelsRollAtTheDrivesTopSpeedOnFlatGround) {
  SimConfig one;
  set_episodes(one, 1);
  const TripodGait gait;
  const double rim_m_s = kWheelDrive.speed_rad_s * kWheelRadius_m;
  const double expected_m = rim_m_s * (one.duration_s - gait.ramp_s / 2);
  for (const char* d : {"wwwwww", "wnwwnw", "nwwwwn"}) {
    const EvalResult r = simulate(D(d), flat(), one);
    EXPECT_EQ(r.reason, StopReason::kTimeUp) << d;
    EXPECT_NEAR(r.distance_m, expected_m, 0.02 * expected_m) << d;
  }
}

// --episodes 4 is the mirror pairs started 5 cm to either side, without the centre pair of the
// default J: tools/j-repeatability.py reads it as a measurement from other starts.
TEST(Simulation, FourEpisodesAreThePairsStartedAside) {
  const Terrain t = terrain_from_seed(3);
  const Design d = D("lwblwb");
  SimConfig four;
  set_episodes(four, 4);
  const auto controller = make_controller(four);
  double sum_m = 0;
  for (double dy_m : {-0.05, 0.05}) {
    Terrain shifted = t;
    for (Block& b : shifted.blocks) b.y_m -= dy_m;
    sum_m += simulate_episode(d, shifted, four, *controller).distance_m;
    sum_m += simulate_episode(mirror(d), mirror(shifted), four, *controller).distance_m;
  }
  EXPECT_NEAR(simulate(d, t, four).distance_m, sum_m / 4, 1e-9);
}

TEST(Simulation, SameInputsGiveBitIdenticalResults) {
  const Terrain t = terrain_from_seed(3);
  const EvalResult a = simulate(D("lwblwb"), t);
  simulate(D("bbbbbb"), t);  // other work in between must not leak into the next episode
  simulate(D("wnwlnl"), flat());
  const EvalResult b = simulate(D("lwblwb"), t);
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::memcmp(&a.distance_m, &b.distance_m, sizeof(double)), 0);
}

// robogan-train render records an episode: recording changes nothing the episode does, and
// what it records is the episode (the path ends where the chassis ends, snapshots every 2.5 s).
TEST(Simulation, RecordingAnEpisodeChangesNothing) {
  const EvalResult before = simulate(D("lwblwb"), terrain_from_seed(3));
  for (const char* design : {"lwblwb", "wwwbbw", "llllll"}) {
    for (std::uint64_t seed : {3, 7}) {
      const Terrain t = terrain_from_seed(seed);
      const SimConfig cfg;
      const auto plain = make_controller(cfg), traced = make_controller(cfg);
      const EvalResult a = simulate_episode(D(design), t, cfg, *plain);
      EpisodeTrace trace;
      trace.snapshot_every_s = 2.5;
      const EvalResult b = simulate_episode(D(design), t, cfg, *traced, &trace);
      EXPECT_EQ(std::memcmp(&a.distance_m, &b.distance_m, sizeof(double)), 0) << design << " on " << seed;
      EXPECT_EQ(a, b);
      EXPECT_EQ(trace.result, a);
      ASSERT_FALSE(trace.path.empty());
      EXPECT_EQ(trace.path.size(), static_cast<std::size_t>(std::lround(a.sim_time_s / cfg.dt_s)) + 1);
      EXPECT_EQ(trace.path.back()[1], a.distance_m);
      ASSERT_GE(trace.snapshots.size(), 2u);
      EXPECT_EQ(trace.snapshots.front().t_s, 0.0);
      EXPECT_NEAR(trace.snapshots[1].t_s, 2.5, 1e-9);
      EXPECT_NEAR(trace.snapshots.back().t_s, a.sim_time_s, 1e-4);
      // Three points per leg or leg-wheel (hip, knee, foot or wheel), two per wheel.
      std::size_t points = 0;
      for (Module m : D(design).ports) points += m == Module::kWheel ? 2 : m == Module::kNone ? 0 : 3;
      EXPECT_EQ(trace.points.size(), points);
      for (const TraceSnapshot& s : trace.snapshots) EXPECT_EQ(s.points_m.size(), points);
    }
  }
  // And the J of the configuration is unchanged by the episodes recorded since.
  EXPECT_EQ(simulate(D("lwblwb"), terrain_from_seed(3)), before);
}

TEST(Simulation, MirroredDesignOnMirroredTerrainTravelsTheSame) {
  const Terrain t = terrain_from_seed(5);
  for (const char* d : {"llllll", "wwwwww", "bbbbbb", "lwllwl", "bbwbbw", "lllwww", "lbwnnn"}) {
    EXPECT_EQ(simulate(D(d), t), simulate(mirror(D(d)), mirror(t))) << d;
  }
}

TEST(Simulation, SingleEpisodesAreMirrorSymmetricOnFlatGround) {
  // The model itself, without the mirror average. Wheels have no gait phase; six legs swap
  // tripods under the mirror, which is the same gait half a period later. (Designs with legs on
  // one side only get a different gait from the swap, so they are not compared.)
  SimConfig one;
  one.mirror_average = false;
  for (const char* d : {"wwwwww", "wnwwnw", "nwwnww", "llllll"}) {
    const EvalResult a = simulate(D(d), flat(), one);
    const EvalResult b = simulate(mirror(D(d)), flat(), one);
    EXPECT_NEAR(a.distance_m, b.distance_m, 0.05 + 0.02 * std::abs(a.distance_m)) << d;
  }
}

TEST(Simulation, ExplosionIsReportedWithADefinedScore) {
  SimConfig cfg;
  cfg.dt_s = 0.05;          // far too coarse for these joints
  cfg.torque_scale = 1e6;   // and absurd motors
  cfg.stepper = Stepper::kQuick;
  cfg.quick_iterations = 1;
  const EvalResult r = simulate(D("bbbbbb"), terrain_from_seed(1), cfg);
  EXPECT_EQ(r.reason, StopReason::kExploded);
  EXPECT_EQ(r.distance_m, 0.0);
  EXPECT_LT(r.sim_time_s, cfg.duration_s);
}

// Memory that runs out mid-episode (ulimit -v on a batch machine, strict overcommit) ends the
// episode as an error or a crash, never as a J: ODE's step then leaves every body where it was
// while the controller's clock runs on, and the J read after it would be wrong with no sign of
// it. Each run caps its address space a little more above what it uses; caps from "nothing
// left" to "plenty" cross the ones where only a step's memory is short. Exit status: 0 an
// error, 1 a wrong J, 3 the right J (the cap did not bite).
[[noreturn]] void episode_under_memory_cap(const Terrain& terrain, const SimConfig& cfg, double unlimited_j_m,
                                           rlim_t headroom) {
  long pages = 0;
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr || std::fscanf(f, "%ld", &pages) != 1) std::_Exit(2);
  std::fclose(f);
  const rlim_t cap = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + headroom;
  const rlimit limit{cap, cap};
  if (setrlimit(RLIMIT_AS, &limit) != 0) std::_Exit(2);
  try {
    const EvalResult r = simulate(D("bbbbbb"), terrain, cfg);
    std::_Exit(r.distance_m == unlimited_j_m ? 3 : 1);
  } catch (const std::exception&) {
    std::_Exit(0);
  }
}

// J simulated in a child, so that the calling process's heap does not grow to what the episode
// needs (a capped episode would reuse that memory and never run short).
double j_simulated_apart(const Terrain& terrain, const SimConfig& cfg) {
  int fds[2];
  if (pipe(fds) != 0) return std::nan("");
  const pid_t pid = fork();
  if (pid == 0) {
    const double j_m = simulate(D("bbbbbb"), terrain, cfg).distance_m;
    std::_Exit(write(fds[1], &j_m, sizeof j_m) == sizeof j_m ? 0 : 1);
  }
  close(fds[1]);
  double j_m = std::nan("");
  if (pid < 0 || read(fds[0], &j_m, sizeof j_m) != sizeof j_m) j_m = std::nan("");
  close(fds[0]);
  if (pid > 0) waitpid(pid, nullptr, 0);
  return j_m;
}

TEST(SimulationDeathTest, MemoryThatRunsOutIsNeverAJ) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator aborts when memory runs out";
#endif
  // Each run in a fresh process (the test binary run again up to it), whose heap the tests
  // before this one have not grown.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Terrain rough = terrain_from_seed(1);
  SimConfig cfg;
  cfg.duration_s = 5.0;
  const double j_m = j_simulated_apart(rough, cfg);
  ASSERT_TRUE(std::isfinite(j_m));
  int errors = 0, ran = 0;
  for (rlim_t headroom = 0; headroom <= (2u << 20); headroom += 64u << 10) {
    const auto never_a_wrong_j = [&](int status) {
      const bool wrong = WIFEXITED(status) && WEXITSTATUS(status) == 1;
      errors += WIFEXITED(status) && WEXITSTATUS(status) == 0;
      ran += WIFEXITED(status) && WEXITSTATUS(status) == 3;
      return !wrong;
    };
    EXPECT_EXIT(episode_under_memory_cap(rough, cfg, j_m, headroom), never_a_wrong_j, "")
        << "a wrong J with " << headroom / 1024 << " KiB to spare";
  }
  EXPECT_GT(errors, 0) << "no cap made the episode run short";
  EXPECT_GT(ran, 0) << "no cap left the episode enough";
}

TEST(Simulation, StuckRobotStopsEarly) {
  // An empty chassis never moves: the stuck check ends it after its first 2 s windows.
  const EvalResult r = simulate(D("nnnnnn"), flat());
  EXPECT_EQ(r.reason, StopReason::kStuck);
  EXPECT_LT(r.sim_time_s, 5.0f);
}

TEST(Simulation, NoNonFiniteResultsAcrossModuleMixes) {
  const Terrain t = terrain_from_seed(9);
  SimConfig cfg;
  cfg.duration_s = 4.0;
  for (int i = 0; i < kDesignCount; i += 37) {
    const EvalResult r = simulate(design_from_index(i), t, cfg);
    EXPECT_TRUE(std::isfinite(r.distance_m)) << to_string(design_from_index(i));
  }
}

}  // namespace robogan::sim
