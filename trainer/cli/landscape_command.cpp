// robogan-train landscape: what the exhaustive tables of a set of terrains say about the task
// (experiments/landscape.hpp): which family wins where, and how far one fixed design or random
// sampling gets. The figure that says whether the task needs a generator at all.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "experiments/landscape.hpp"
#include "experiments/plots.hpp"
#include "gan/train_config.hpp"
#include "ground_truth.hpp"

namespace robogan::cli {

namespace {

using nlohmann::json;

struct LandscapeCmd {
  std::string terrain_seeds = "1001-1020", ground_truth = "ground-truth", picture;
  int threads = 0, picture_terrains = 4;
  gan::TrainConfig config;  // its J: the one J unless --episodes or --duration say otherwise
  std::string controller = "tripod";
  bool as_json = false;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("landscape", "Per terrain, the exhaustive optimum and its module family; over the set, the "
                                              "family histogram, the best single fixed design and random best-of-10.");
    c->add_option("--terrain-seeds", terrain_seeds, "terrains, e.g. 1001-1020");
    c->add_option("--ground-truth", ground_truth, "directory of exhaustive tables (the default J); missing ones are computed "
                                                   "and written there")
        ->capture_default_str();
    c->add_option("--episodes", config.episodes, "episodes per J (default: the one J's)")->check(CLI::IsMember({1, 2, 4, 8}));
    c->add_option("--duration", config.duration_s, "simulated seconds per episode (default: the one J's)")
        ->check(CLI::Range(0.1, 600.0));
    c->add_option("--controller", controller, "tripod, or learned[=FILE] (default: the shipped controller.rgc); tables are "
                                              "named by the controller (and the policy's hash)");
    c->add_option("--threads", threads, "simulation worker processes, when a table is missing")->check(CLI::Range(1, 256));
    auto* picture_opt = c->add_option("--picture", picture, "also draw the first terrains with their optimum and the best fixed design (PNG)");
    c->add_option("--picture-terrains", picture_terrains, "terrains in the picture")->check(CLI::Range(1, 20))->needs(picture_opt);
    add_mpi_options(c);
    c->add_flag("--json", as_json, "machine-readable output");
    c->callback([this] { run(); });
  }

  void run() {
    const std::vector<std::uint64_t> seeds = parse_seed_range(terrain_seeds, "--terrain-seeds");
    check_output_path(picture, "--picture");
    apply_controller(controller, config);
    const sim::SimConfig sim_config = config.sim_config();
    std::unique_ptr<sim::Evaluator> pool;  // only when a table must be computed
    std::vector<std::vector<double>> tables;
    auto lazy_pool = [&]() -> sim::Evaluator& {
      if (!pool) pool = make_batch_evaluator(sim_config, threads);
      return *pool;
    };
    for (std::uint64_t s : seeds) tables.push_back(exhaustive_table(ground_truth, s, config, terrain_from_seed(s), lazy_pool));
    const experiments::LandscapeSummary sum = experiments::summarize_landscape(tables);
    const Design fixed = design_from_index(sum.best_fixed_index);
    if (!picture.empty()) draw(seeds, tables, sum);

    if (as_json) {
      json rows = json::array();
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        const experiments::TerrainLandscape& t = sum.terrains[k];
        const Design opt = design_from_index(t.optimum_index);
        const TerrainParams p = draw_terrain_params(seeds[k]);
        rows.push_back({{"terrain_seed", seeds[k]}, {"max_height_m", p.max_height_m}, {"min_spacing_m", p.min_spacing_m},
                        {"optimum_design", to_string(opt)}, {"optimum_m", t.optimum_m},
                        {"family", experiments::module_family(opt)}, {"random_best_of_10_m", t.random_best_of_10_m},
                        {"fixed_design_m", tables[k][static_cast<std::size_t>(sum.best_fixed_index)]},
                        {"within_0_5_m", t.near_optimal}});
      }
      json hist = json::object();
      for (const auto& [family, n] : sum.family_histogram) hist[family] = n;
      std::cout << json_text(json{{"terrain_version", kTerrainVersion},
                        {"j_identity", table_identity(config)},
                        {"terrains", rows},
                        {"families", hist},
                        {"best_fixed_design", to_string(fixed)},
                        {"best_fixed_mean_ratio", sum.best_fixed_mean_ratio},
                        {"random_best_of_10_mean_ratio", sum.random_best_of_10_mean_ratio}})
                << "\n";
      return;
    }
    // The highest block and the spacing say why a family wins (README, Terrains).
    std::printf("terrain  highest block (m)  spacing (m)  optimum  family     J (m)  fixed %s  random best of 10  within 0.5 m\n",
                to_string(fixed).c_str());
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      const experiments::TerrainLandscape& t = sum.terrains[k];
      const Design opt = design_from_index(t.optimum_index);
      const TerrainParams p = draw_terrain_params(seeds[k]);
      std::printf("%7llu  %17.3f  %11.2f  %s   %-9s %6.2f  %12.2f  %17.2f  %12d\n", static_cast<unsigned long long>(seeds[k]),
                  p.max_height_m, p.min_spacing_m, to_string(opt).c_str(), experiments::module_family(opt).c_str(), t.optimum_m,
                  tables[k][static_cast<std::size_t>(sum.best_fixed_index)], t.random_best_of_10_m, t.near_optimal);
    }
    std::printf("families of the optima:");
    for (const auto& [family, n] : sum.family_histogram) std::printf(" %s %d", family.c_str(), n);
    std::printf("\nbest fixed design %s: %.3f of each optimum on average; random best of 10: %.3f\n", to_string(fixed).c_str(),
                sum.best_fixed_mean_ratio, sum.random_best_of_10_mean_ratio);
  }

  void draw(const std::vector<std::uint64_t>& seeds, const std::vector<std::vector<double>>& tables,
            const experiments::LandscapeSummary& sum) const {
    std::vector<experiments::DesignRow> rows;
    const Design fixed = design_from_index(sum.best_fixed_index);
    for (std::size_t k = 0; k < seeds.size() && static_cast<int>(k) < picture_terrains; ++k) {
      const experiments::TerrainLandscape& t = sum.terrains[k];
      const Design opt = design_from_index(t.optimum_index);
      char caption[160];
      std::snprintf(caption, sizeof caption, "terrain %llu: optimum %s (%s), best fixed design %s",
                    static_cast<unsigned long long>(seeds[k]), to_string(opt).c_str(),
                    experiments::module_family(opt).c_str(), to_string(fixed).c_str());
      rows.push_back({terrain_from_seed(seeds[k]), caption,
                      {{opt, t.optimum_m}, {fixed, tables[k][static_cast<std::size_t>(sum.best_fixed_index)]}}});
    }
    write_or_fail(picture, experiments::designs_png(rows));
  }
};

}  // namespace

void add_landscape_command(CLI::App& app) {
  static LandscapeCmd cmd;
  cmd.add(app);
}

}  // namespace robogan::cli
