// robogan-train sweep: J of a few designs against block height and spacing, on block fields made
// like the training distribution's (heights from half the maximum up, its block sides) but with
// the maximum and the spacing fixed per cell. The measurement behind the terrain distribution's
// parameters (README, Terrains): where each module family wins, and where none does.
#include <cstdio>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "progress.hpp"
#include "robogan/random.hpp"

namespace robogan::cli {

namespace {

using nlohmann::json;

struct SweepCmd {
  std::vector<std::string> designs{"llllll", "bbbbbb", "wwwwww"};
  std::vector<double> max_heights_m{0.04, 0.08, 0.12, 0.16, 0.20, 0.24};
  std::vector<double> spacings_m{0.3, 0.5, 0.7, 1.0};
  int terrains = 4;
  std::uint64_t seed = 1;
  int threads = 0;
  bool as_json = false;
  SimOptions sim;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("sweep", "J of a few designs against block height and spacing: block fields as the training "
                                          "distribution makes them, with the highest block and the spacing fixed per cell.");
    c->add_option("--designs", designs, "designs to compare")->delimiter(',');
    c->add_option("--max-heights", max_heights_m, "highest block per cell, m (blocks from half that up)")
        ->delimiter(',')
        ->check(CLI::Range(0.0, 2.0));
    c->add_option("--spacings", spacings_m, "minimum distance between block centres per cell, m")
        ->delimiter(',')
        ->check(CLI::Range(0.05, 10.0));
    c->add_option("--terrains", terrains, "terrains per cell (block layouts seeded from --seed)")->check(CLI::Range(1, 1000));
    c->add_option("--seed", seed, "seed of the block layouts");
    c->add_option("--threads", threads, "simulation worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    sim.add_to(c);
    c->add_flag("--json", as_json, "machine-readable output");
    c->callback([this] { run(); });
  }

  void run() {
    std::vector<Design> ds;
    for (const std::string& s : designs) ds.push_back(parse_design_or_throw(s, "--designs"));
    if (ds.empty()) throw UsageError("--designs: give at least one design");
    // A repeat would be a second column of the text table under the same key of the JSON.
    const auto refuse_repeats = [](const auto& values, const char* option) {
      for (std::size_t i = 0; i < values.size(); ++i)
        for (std::size_t k = 0; k < i; ++k)
          if (values[i] == values[k]) {
            std::ostringstream v;
            v << values[i];
            throw UsageError(std::string(option) + ": " + v.str() + " is given twice");
          }
    };
    refuse_repeats(designs, "--designs");
    refuse_repeats(max_heights_m, "--max-heights");
    refuse_repeats(spacings_m, "--spacings");
    using D = TerrainDistribution;
    std::vector<Terrain> fields;
    for (double h : max_heights_m) {
      for (double s : spacings_m) {
        for (int k = 0; k < terrains; ++k) {
          TerrainParams p;
          p.seed = mix_seed(seed, static_cast<std::uint64_t>(k));  // the same draws in every cell
          p.max_height_m = h;
          p.min_height_fraction = D::kMinHeightFraction;
          p.min_spacing_m = s;
          p.block_side_min_m = D::kBlockSideMin_m;
          p.block_side_max_m = D::kBlockSideMax_m;
          fields.push_back(generate_terrain(p));
        }
      }
    }
    std::vector<sim::EvalJob> jobs;
    for (const Terrain& t : fields) {
      for (const Design& d : ds) jobs.push_back({d, &t});
    }
    const sim::SimConfig config = sim.config();
    std::vector<sim::EvalResult> res;
    {
      Progress p("sweep");
      res = make_batch_evaluator(config, threads)->evaluate(jobs, [&](std::size_t d, std::size_t n) { p.update(d, n); });
    }
    for (std::size_t j = 0; j < res.size(); ++j) {
      if (sim::is_failure(res[j].reason)) {
        throw Failure("sweep: " + to_string(jobs[j].design) + " failed (" + sim::stop_reason_name(res[j].reason) + ")");
      }
    }

    json cells = json::array();
    if (!as_json) {
      std::printf("max height  spacing");
      for (const Design& d : ds) std::printf("  %8s", to_string(d).c_str());
      std::printf("  best (mean J over %d terrains, m)\n", terrains);
    }
    const std::size_t per_cell = static_cast<std::size_t>(terrains) * ds.size();
    std::size_t cell = 0;
    for (double h : max_heights_m) {
      for (double s : spacings_m) {
        std::vector<double> mean(ds.size(), 0.0);
        for (std::size_t j = cell * per_cell; j < (cell + 1) * per_cell; ++j) {
          mean[(j - cell * per_cell) % ds.size()] += res[j].distance_m / terrains;
        }
        std::size_t best = 0;
        for (std::size_t i = 1; i < ds.size(); ++i) best = mean[i] > mean[best] ? i : best;
        if (as_json) {
          json m = json::object();
          for (std::size_t i = 0; i < ds.size(); ++i) m[to_string(ds[i])] = mean[i];
          cells.push_back({{"max_height_m", h}, {"spacing_m", s}, {"mean_j_m", m}, {"best", to_string(ds[best])}});
        } else {
          std::printf("%8.2f m %6.2f m", h, s);
          for (double v : mean) std::printf("  %8.2f", v);
          std::printf("  %s\n", to_string(ds[best]).c_str());
        }
        ++cell;
      }
    }
    if (as_json) {
      std::cout << json_text(json{{"j_identity", sim::j_identity(config)}, {"terrains_per_cell", terrains}, {"seed", seed}, {"cells", cells}})
                << "\n";
    }
  }
};

}  // namespace

void add_sweep_command(CLI::App& app) {
  static SweepCmd cmd;
  cmd.add(app);
}

}  // namespace robogan::cli
