// Pictures of one design moving over one terrain (robogan-train render, the experiment report's
// top designs): the terrain from above and from the side, the chassis' path, the robot drawn at
// several moments, and J with the stop reason in the caption. Drawn with cairo from a recorded
// episode (sim::EpisodeTrace); J itself is the one J of the configuration (sim::simulate), so
// the caption's J is what eval and exhaustive report.
#pragma once

#include <string>

#include "robogan/design.hpp"
#include "robogan/terrain.hpp"
#include "sim/simulation.hpp"

namespace robogan::experiments {

struct RenderRequest {
  Design design;
  Terrain terrain;
  std::string terrain_label;  // "terrain seed 7", "terrain file t.json"
  sim::SimConfig config;
  double every_s = 0;         // robot drawn every every_s of the episode; 0: about eight times
};

struct RenderResult {
  std::string png;
  sim::EvalResult j;           // the configuration's J (mean over its episodes)
  sim::EvalResult drawn;       // the episode drawn: the design on the terrain from the centre start
  int snapshots = 0;
};

// Simulates in this process (one J, one recorded episode) and draws.
RenderResult render_episode(const RenderRequest& request);

}  // namespace robogan::experiments
