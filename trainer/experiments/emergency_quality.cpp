#include "experiments/emergency_quality.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <sstream>
#include <map>
#include <numeric>
#include <stdexcept>

#include "experiments/person_rules.hpp"
#include "experiments/solution_metrics.hpp"

namespace robogan::experiments {

std::vector<EmergencyQuery> random_emergency_queries(const std::vector<std::uint64_t>& terrain_seeds, int per_terrain,
                                                     std::uint64_t seed) {
  // The kinds after "all available", in turn.
  constexpr auto kLimited = std::span(gan::kInventoryKinds).subspan(1);
  std::vector<EmergencyQuery> out;
  for (std::uint64_t t : terrain_seeds) {
    out.push_back({t, std::string(gan::inventory_kind_name(gan::InventoryKind::kAllAvailable)), ModuleLimits{}});
    Rng rng(mix_seed(seed, t));
    for (int i = 0; i < per_terrain; ++i) {
      const gan::InventoryKind kind = kLimited[static_cast<std::size_t>(i) % kLimited.size()];
      out.push_back({t, std::string(gan::inventory_kind_name(kind)), gan::draw_inventory(kind, rng)});
    }
  }
  return out;
}

std::vector<EmergencyQuery> listed_emergency_queries(const std::vector<std::uint64_t>& terrain_seeds,
                                                     const std::vector<ModuleLimits>& limits) {
  std::vector<EmergencyQuery> out;
  for (std::uint64_t t : terrain_seeds)
    for (const ModuleLimits& l : limits) out.push_back({t, "file", l});
  return out;
}

std::vector<ModuleLimits> parse_limits_list(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::vector<ModuleLimits> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    line.erase(std::remove_if(line.begin(), line.end(), [](unsigned char c) { return std::isspace(c) != 0; }), line.end());
    if (line.empty()) continue;
    ModuleLimits l;
    std::string_view where;
    const LimitsParseError e = line == "all" ? LimitsParseError::kOk : parse_module_limits(line, &l, &where);
    if (e != LimitsParseError::kOk) {
      std::string item(where);  // quoted as printable text: a binary file's bytes stay off the terminal
      for (char& ch : item)
        if (!std::isprint(static_cast<unsigned char>(ch))) ch = '?';
      throw std::invalid_argument(source + ":" + std::to_string(n) + ": \"" + item + "\": " + limits_error_reason(e) +
                                  " (or \"all\")");
    }
    if (l.none_left())  // as `robogan design` refuses it: no query, not a perfect answer
      throw std::invalid_argument(source + ":" + std::to_string(n) + ": \"" + line + "\": leaves no module to build with");
    out.push_back(l);
  }
  if (out.empty()) throw std::invalid_argument(source + ": no limits in it");
  return out;
}

double constrained_optimum(const std::vector<double>& table, const ModuleLimits& limits) {
  double best = 0;
  for (int i = 0; i < kDesignCount; ++i)
    if (satisfies(design_from_index(i), limits)) best = std::max(best, table[static_cast<std::size_t>(i)]);
  return best;
}

namespace {

struct Ratios {
  std::vector<double> model, fill, drop;
};

// Mean, and the mean of the worst tenth (at least one query).
nlohmann::json summary(std::vector<double> r) {
  if (r.empty()) return nullptr;
  std::sort(r.begin(), r.end());
  const std::size_t tenth = std::max<std::size_t>(1, (r.size() + 9) / 10);
  return {{"mean", std::accumulate(r.begin(), r.end(), 0.0) / static_cast<double>(r.size())},
          {"worst_tenth_mean", std::accumulate(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(tenth), 0.0) / static_cast<double>(tenth)},
          {"queries", r.size()}};
}

nlohmann::json summaries(const Ratios& r) {
  return {{"model", summary(r.model)}, {"fill_most_plentiful", summary(r.fill)}, {"drop_missing", summary(r.drop)}};
}

}  // namespace

nlohmann::json emergency_quality(GeneratorProposer& model, const std::vector<std::uint64_t>& terrain_seeds,
                                 const std::vector<std::vector<double>>& tables, const std::vector<EmergencyQuery>& queries,
                                 const EmergencySettings& s) {
  std::map<std::uint64_t, std::size_t> at;
  for (std::size_t i = 0; i < terrain_seeds.size(); ++i) at[terrain_seeds[i]] = i;
  std::map<std::uint64_t, Terrain> terrains;
  std::map<std::uint64_t, Design> unconstrained_top;
  std::map<std::string, Ratios> by_kind;
  Ratios limited;
  nlohmann::json rows = nlohmann::json::array();
  for (const EmergencyQuery& q : queries) {
    const auto it = at.find(q.terrain_seed);
    if (it == at.end()) throw std::invalid_argument("emergency quality: no table for terrain " + std::to_string(q.terrain_seed));
    const std::vector<double>& table = tables[it->second];
    if (!terrains.count(q.terrain_seed)) {
      terrains[q.terrain_seed] = terrain_from_seed(q.terrain_seed);
      const std::vector<Design> top = model.propose(terrains[q.terrain_seed], 1, s.seed, ModuleLimits{}, true);
      unconstrained_top[q.terrain_seed] = top.empty() ? Design{} : top[0];
    }
    const auto j = [&](const Design& d) { return table[static_cast<std::size_t>(design_index(d))]; };
    const double optimum = constrained_optimum(table, q.limits);
    const auto ratio = [&](double v) { return optimum > 0 ? v / optimum : 1.0; };
    const std::vector<Design> proposed = model.propose(terrains[q.terrain_seed], s.top, s.seed, q.limits, true, nullptr, s.hedge);
    // Negative J (a robot that backs off) counts as it is, as the person's rules' J does.
    double best = proposed.empty() ? 0.0 : -std::numeric_limits<double>::infinity();
    nlohmann::json designs = nlohmann::json::array();
    for (const Design& d : proposed) {
      best = std::max(best, j(d));
      designs.push_back({{"design", to_string(d)}, {"j_m", j(d)}});
    }
    const Design fill = fill_most_plentiful(q.limits), drop = drop_missing(unconstrained_top[q.terrain_seed], q.limits);
    Ratios& k = by_kind[q.kind];
    for (Ratios* r : {&k, q.limits.unlimited() ? nullptr : &limited}) {
      if (!r) continue;
      r->model.push_back(ratio(best));
      r->fill.push_back(ratio(j(fill)));
      r->drop.push_back(ratio(j(drop)));
    }
    rows.push_back({{"terrain_seed", q.terrain_seed},
                    {"kind", q.kind},
                    {"limits", limits_text(q.limits)},
                    {"constrained_optimum_m", optimum},
                    {"model_best_m", best},
                    {"model_ratio", ratio(best)},
                    {"fill_most_plentiful", {{"design", to_string(fill)}, {"j_m", j(fill)}, {"ratio", ratio(j(fill))}}},
                    {"drop_missing", {{"design", to_string(drop)}, {"j_m", j(drop)}, {"ratio", ratio(j(drop))}}},
                    {"designs", designs}});
  }
  nlohmann::json kinds = nlohmann::json::object();
  for (const auto& [name, r] : by_kind) kinds[name] = summaries(r);
  return {{"top", s.top}, {"seed", s.seed}, {"queries", rows}, {"by_kind", kinds},
          {"limited", summaries(limited)}};
}

}  // namespace robogan::experiments
