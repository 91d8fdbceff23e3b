// How good the model's answer is when modules run short: for terrains with exhaustive tables and
// inventories (random ones of each kind, or a list), the best of the model's top feasible designs
// over the constrained optimum (the best design within the limits in the table), beside the two
// answers a person gives without robogan (person_rules.hpp). `robogan-train quality --limits`.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/generator_proposer.hpp"
#include "gan/inventory.hpp"

namespace robogan::experiments {

struct EmergencyQuery {
  std::uint64_t terrain_seed = 0;
  std::string kind;  // inventory_kind_name, or "file"
  ModuleLimits limits;
};

// Per terrain: one query with every module available, then `per_terrain` inventories cycling
// through the four limited kinds, drawn from (seed, terrain seed).
std::vector<EmergencyQuery> random_emergency_queries(const std::vector<std::uint64_t>& terrain_seeds, int per_terrain,
                                                     std::uint64_t seed);
// A list of limits, one per line in --max syntax ("all": every module available); blank lines and
// # comments skipped. Throws std::invalid_argument naming source:line and the bad item.
std::vector<ModuleLimits> parse_limits_list(const std::string& text, const std::string& source);
// Every terrain with every limits of the list.
std::vector<EmergencyQuery> listed_emergency_queries(const std::vector<std::uint64_t>& terrain_seeds,
                                                     const std::vector<ModuleLimits>& limits);

// The best J within the limits over a table (J by design index).
double constrained_optimum(const std::vector<double>& table, const ModuleLimits& limits);

struct EmergencySettings {
  int top = 5;             // feasible designs the model proposes per query
  int hedge = 0;           // of them hedged (runtime::QueryOptions::hedge)
  std::uint64_t seed = 1;  // of the queries' latent samples
};

// tables[i]: the exhaustive table of terrain_seeds[i]; every query's terrain must be among them.
// JSON: per query its figures and designs; per inventory kind and over all limited queries the
// mean ratio and the mean of the worst tenth, for the model and for each person's rule.
nlohmann::json emergency_quality(GeneratorProposer& model, const std::vector<std::uint64_t>& terrain_seeds,
                                 const std::vector<std::vector<double>>& tables, const std::vector<EmergencyQuery>& queries,
                                 const EmergencySettings& s);

}  // namespace robogan::experiments
