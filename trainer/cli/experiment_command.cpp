// robogan-train experiment: the experiment suite (experiments/suite_runner.hpp) from the command
// line: its options, and the summary it prints.
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "common.hpp"
#include "experiments/suite_runner.hpp"
#include "robogan/hedge.hpp"

namespace robogan::cli {
namespace {

namespace fs = std::filesystem;

struct ExperimentCmd {
  std::string suite = "paper", out, ground_truth, controller = "tripod", terrain_seeds, validation_seeds;
  bool quick = false, as_json = false, robogan_head = true;
  int runs = 0, threads = 0, train_seeds = 0, hedge = 0, iterations = 0;
  std::uint64_t seed = 1;

  void add(CLI::App& app) {
    auto* c = app.add_subcommand("experiment",
                                 "Run every method of the paper's tables on unseen terrains against their exhaustive optimum; "
                                 "writes CSV, JSON and report.md with pictures into --out. Resumable: run it again to continue.");
    c->add_option("--suite", suite, "which comparison: paper (Tables I and II, §V-D)")->check(CLI::IsMember({"paper"}));
    c->add_flag("--quick", quick, "smoke run of 2-3 minutes: 2 terrains, 2 runs, short episodes, tiny training budgets");
    c->add_option("--out", out, "directory for the results, training runs and report")->required();
    c->add_option("--ground-truth", ground_truth, "directory of exhaustive tables (default: OUT/ground-truth); missing ones are computed there");
    c->add_option("--controller", controller,
                  "the robots' controller (paper §V-D): tripod (the hand-crafted gait) or learned[=FILE] (default: the shipped "
                  "controller.rgc)");
    c->add_option("--terrain-seeds", terrain_seeds, "test terrains (default 1001-1010; --quick: 1001-1002)");
    c->add_option("--validation-seeds", validation_seeds,
                  "terrains on which each learned method's checkpoint is chosen (default 2001-2015; --quick: 2001); never test terrains");
    c->add_option("--train-seeds", train_seeds, "training runs per learned method, figures mean ± sd over them (default 2; --quick: 2)")
        ->check(CLI::Range(1, 100));
    c->add_flag("--robogan-head,!--no-robogan-head", robogan_head,
                "RoboGAN's rows rank designs with a performance head trained on the run's own evaluations (the default; "
                "--no-robogan-head: by the generator alone, as the paper's; README, Experiments)");
    c->add_option("--hedge", hedge,
                  "each real-time method's last N proposals (0-3) do without the module type its proposals above rely on most, "
                  "its own best answer without it (default 0, the paper's protocol; README, Experiments)")
        ->check(CLI::Range(0, kMaxHedge));
    c->add_option("--iterations", iterations,
                  "RoboGAN's training iterations; its simulator evaluations are every learned method's budget (default " +
                      std::to_string(experiments::kSuiteIterations) + "; --quick: 6)")
        ->check(CLI::Range(1, 100000));
    c->add_option("--runs", runs, "independent runs per method and terrain (default 20; --quick: 2)")->check(CLI::Range(1, 1000));
    // Training seed k is this + k, kept in each run's config.json as a JSON number, exact to 2^53:
    // beyond, a run could never be read back, and would fail only after its training.
    c->add_option("--seed", seed, "seed of every random choice of the suite (0 to 2^53 - 100)")
        ->check(CLI::Range(std::uint64_t{0}, (std::uint64_t{1} << 53) - 100));
    c->add_option("--threads", threads, "simulation worker processes (default: one per core)")->check(CLI::Range(1, 256));
    add_mpi_options(c);
    c->add_flag("--json", as_json, "print the summary as JSON");
    c->callback([this] { run(); });
  }

  void run() {
    experiments::SuiteSettings s = experiments::paper_suite(quick, seed);
    s.threads = threads;
    apply_controller(controller, s.robogan);  // loads and registers a learned policy
    if (!terrain_seeds.empty()) s.terrains = parse_seed_range(terrain_seeds, "--terrain-seeds");
    if (!validation_seeds.empty()) s.validation_terrains = parse_seed_range(validation_seeds, "--validation-seeds");
    for (std::uint64_t v : s.validation_terrains)
      if (std::find(s.terrains.begin(), s.terrains.end(), v) != s.terrains.end())
        throw UsageError("--validation-seeds: terrain " + std::to_string(v) + " is also a test terrain (--terrain-seeds)");
    if (train_seeds > 0) s.train_seeds = train_seeds;
    s.robogan_head = robogan_head;
    s.hedge = hedge;
    if (runs > 0) s.runs = runs;
    if (iterations > 0) s.robogan.iterations = iterations;
    const fs::path dir(out);
    const experiments::SuiteResult r = experiments::run_suite(s, dir, ground_truth.empty() ? dir / "ground-truth" : fs::path(ground_truth));
    if (as_json) {
      std::cout << json_text(r.summary) << "\n";
      return;
    }
    std::printf("%-18s %14s %10s %14s %10s %12s\n", "method", "max J (m)", "distinct", "emergency (m)", "regret", "query");
    for (const auto& m : r.methods)
      std::printf("%-18s %7.2f ± %4.2f %10.1f %14.2f %10.2f %12.3g s\n", m.info.name.c_str(), m.max_j.mean, m.max_j.sd, m.distinct.mean,
                  m.emergency_filter.mean, m.regret.mean, m.query_s_median);
    for (const auto& c : r.claims) std::printf("%s: %s (%s)\n", c.held ? "held" : "NOT held", c.text.c_str(), c.evidence.c_str());
    std::printf("report: %s (%.0f s)\n", r.report.c_str(), r.wall_s);
  }
};

}  // namespace

void add_experiment_command(CLI::App& app) {
  static ExperimentCmd cmd;
  cmd.add(app);
}

}  // namespace robogan::cli
