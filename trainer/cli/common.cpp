#include "common.hpp"

#include <cstdio>

#ifdef ROBOGAN_HAVE_MPI
#include "sim/mpi_evaluator.hpp"
#endif

namespace robogan::cli {

#ifdef ROBOGAN_HAVE_MPI
namespace {
double g_rank_timeout_s = 0;  // 0: the evaluator's default
}

void add_mpi_options(CLI::App* cmd) {
  cmd->add_option("--rank-timeout", g_rank_timeout_s, "under mpirun: seconds without word from a working rank before it counts as hung (default 150)")
      ->check(CLI::Range(0.5, 86400.0));
}

std::unique_ptr<sim::Evaluator> make_batch_evaluator(const sim::SimConfig& config, int threads) {
  if (sim::world_size() > 1) return std::make_unique<sim::MpiEvaluator>(config, 120.0, g_rank_timeout_s);
  return std::make_unique<sim::ProcessPoolEvaluator>(config, threads);
}
#else
void add_mpi_options(CLI::App*) {}

std::unique_ptr<sim::Evaluator> make_batch_evaluator(const sim::SimConfig& config, int threads) {
  return std::make_unique<sim::ProcessPoolEvaluator>(config, threads);
}
#endif

std::string exhaustive_csv(const std::vector<sim::EvalResult>& res, const std::vector<int>& order) {
  std::string out = "rank,design,distance_m,stop,sim_time_s\n";
  char line[160];
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& r = res[static_cast<std::size_t>(order[k])];
    std::snprintf(line, sizeof line, "%zu,%s,%.17g,%s,%.3f\n", k + 1, to_string(design_from_index(order[k])).c_str(), r.distance_m,
                  sim::stop_reason_name(r.reason), static_cast<double>(r.sim_time_s));
    out += line;
  }
  return out;
}

}  // namespace robogan::cli
