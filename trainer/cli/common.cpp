#include "common.hpp"

#include <cstdio>

namespace robogan::cli {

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
