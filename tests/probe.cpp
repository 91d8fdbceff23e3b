#include <chrono>
#include <cstdio>
#include <cstdlib>
#include "sim/simulation.hpp"
using namespace robogan;
int main(int argc, char** argv) {
  const char* d = argc > 1 ? argv[1] : "llllll";
  int seed = argc > 2 ? atoi(argv[2]) : -1;
  double dt = argc > 3 ? atof(argv[3]) : 0.01;
  int acc = argc > 4 ? atoi(argv[4]) : 0;
  Terrain t = seed < 0 ? Terrain{} : terrain_from_seed(seed);
  sim::SimConfig c; c.dt_s = dt; if (getenv("IT")) c.quick_iterations = atoi(getenv("IT")); if (getenv("HM")) { auto pp = draw_terrain_params(seed); pp.max_height_m = atof(getenv("HM")); t = generate_terrain(pp);} if (acc) c.stepper = sim::Stepper::kAccurate;
  auto t0 = std::chrono::steady_clock::now();
  auto r = sim::simulate(*parse_design(d), t, c);
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  printf("%s seed %d hmax %.3f blocks %zu: %.3f m %s t=%.1f  %.1f ms\n", d, seed, max_block_height_m(t), t.blocks.size(), r.distance_m, sim::stop_reason_name(r.reason), r.sim_time_s, ms);
}
