// Exhaustive ground truth: J of all 4096 designs on a terrain, as a CSV table per terrain in a
// directory (`exhaustive` writes the same format), computed once and reused by `quality` and
// `experiment`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gan/train_config.hpp"
#include "sim/evaluator.hpp"

namespace robogan::cli {

// exhaustive-seed<N>-e<episodes>[-d<duration>-dt<dt>][-<controller>].csv
std::string table_name(std::uint64_t seed, const gan::TrainConfig& c, sim::ControllerKind controller);
// A table: J by design index and the identity of the J it holds (sim/j_identity.hpp), from its
// first line "# j: ...". Tables written before identities were recorded have none ("").
struct Table {
  std::vector<double> j;
  std::string j_identity;
};
// nullopt when the file does not exist; throws Failure on a damaged table.
std::optional<Table> read_table(const std::string& path);
// The J of the table at path when it holds J of `identity`. nullopt when it is missing, or when
// it holds another J: then one line says so on stderr, and the caller recomputes it (a table of
// another J is never mixed with this one).
std::optional<std::vector<double>> current_table(const std::string& path, const std::string& identity);
// The identity of the J that exhaustive_table computes for c and controller.
std::string table_identity(const gan::TrainConfig& c, sim::ControllerKind controller);
// The table of `seed` in `dir`, computed with `pool` (with progress) and written there when missing.
std::vector<double> exhaustive_table(const std::string& dir, std::uint64_t seed, const gan::TrainConfig& c,
                                     const Terrain& terrain, sim::Evaluator& pool,
                                     sim::ControllerKind controller = sim::ControllerKind::kTripod);

}  // namespace robogan::cli
