// robogan-train urdf --design D --out FILE.urdf [--json]
//   the design as URDF: robot_model.hpp's geometry, masses, inertias and joint limits (sim/urdf.hpp)
// robogan-train render --design D (--terrain FILE | --terrain-seed N) --out FILE.png [--every S] [--json]
//   the terrain from above and from the side with the chassis' path, the robot at several
//   moments, J and the stop reason (experiments/render.hpp)
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "experiments/render.hpp"
#include "sim/urdf.hpp"

namespace robogan::cli {

namespace {

using nlohmann::json;

struct UrdfCmd {
  std::string design, out;
  bool as_json = false;
  void add(CLI::App& app) {
    auto* c = app.add_subcommand("urdf", "Write a design as URDF (ROS, RViz, Gazebo): the robot model's geometry, masses, "
                                         "inertias and joint limits, as the simulator builds it.");
    c->add_option("--design", design, "six letters of n l w b, ports 0-5 (README)")->required();
    c->add_option("--out", out, "URDF file to write")->required();
    c->add_flag("--json", as_json, "print a JSON summary {file, design, links, joints, mass_kg}");
    c->callback([this] { run(); });
  }
  void run() const {
    const Design d = parse_design_or_throw(design, "--design");
    const std::string urdf = sim::design_urdf(d);
    write_or_fail(out, urdf);
    std::size_t links = 0, joints = 0;
    for (std::size_t at = urdf.find("<link "); at != std::string::npos; at = urdf.find("<link ", at + 1)) ++links;
    for (std::size_t at = urdf.find("<joint "); at != std::string::npos; at = urdf.find("<joint ", at + 1)) ++joints;
    const double mass_kg = sim::design_mass_kg(d);
    if (as_json) {
      std::cout << json_text(json{{"file", out}, {"design", design}, {"links", links}, {"joints", joints}, {"mass_kg", mass_kg}}) << "\n";
    } else {
      std::printf("%s: %s, %zu links, %zu joints, %.3f kg\n", out.c_str(), design.c_str(), links, joints, mass_kg);
    }
  }
};

struct RenderCmd {
  std::string design, out;
  TerrainChoice terrain;
  SimOptions sim;
  double every_s = 0;
  bool as_json = false;
  void add(CLI::App& app) {
    auto* c = app.add_subcommand("render", "Draw one design moving over one terrain (PNG): from above and from the side, the "
                                           "chassis' path, the robot at several moments, J and the stop reason.");
    c->add_option("--design", design, "six letters of n l w b, ports 0-5 (README)")->required();
    terrain.add_to(c);
    sim.add_to(c);
    c->add_option("--every", every_s, "draw the robot every S simulated seconds (default: eight times an episode)")
        ->check(CLI::Range(0.02, 600.0));
    c->add_option("--out", out, "PNG file to write")->required();
    c->add_flag("--json", as_json, "print a JSON summary {file, design, distance_m, stop, drawn, snapshots}");
    c->callback([this] { run(); });
  }
  void run() const {
    const Design d = parse_design_or_throw(design, "--design");
    const Terrain t = terrain.load();
    experiments::RenderRequest req;
    req.design = d;
    req.terrain = t;
    req.terrain_label = terrain.seed ? "terrain seed " + std::to_string(*terrain.seed) : "terrain file " + terrain.file;
    req.config = sim.config();
    req.every_s = every_s;
    const experiments::RenderResult r = experiments::render_episode(req);
    write_or_fail(out, r.png);
    if (as_json) {
      std::cout << json_text(json{{"file", out},
                        {"design", design},
                        {"terrain", terrain.describe()},
                        {"distance_m", r.j.distance_m},
                        {"stop", sim::stop_reason_name(r.j.reason)},
                        {"sim_time_s", r.j.sim_time_s},
                        {"drawn", {{"distance_m", r.drawn.distance_m}, {"stop", sim::stop_reason_name(r.drawn.reason)}, {"sim_time_s", r.drawn.sim_time_s}}},
                        {"snapshots", r.snapshots},
                        {"bytes", r.png.size()}})
                << "\n";
    } else {
      std::printf("%s: %s on %s, J %.3f m (%s), robot drawn %d times\n", out.c_str(), design.c_str(), req.terrain_label.c_str(),
                  r.j.distance_m, sim::stop_reason_name(r.j.reason), r.snapshots);
    }
    if (sim::is_failure(r.j.reason))
      throw Failure("design " + design + ": evaluation failed (" + sim::stop_reason_name(r.j.reason) + "); " + out + " shows it");
  }
};

}  // namespace

void add_robot_commands(CLI::App& app) {
  // CLI11 keeps pointers to the options' variables: the commands live as long as the app.
  static UrdfCmd urdf;
  static RenderCmd render;
  urdf.add(app);
  render.add(app);
}

}  // namespace robogan::cli
