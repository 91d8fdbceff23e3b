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
// J by design index; nullopt when the file does not exist; throws Failure on a damaged table.
std::optional<std::vector<double>> read_table(const std::string& path);
// The table of `seed` in `dir`, computed with `pool` (with progress) and written there when missing.
std::vector<double> exhaustive_table(const std::string& dir, std::uint64_t seed, const gan::TrainConfig& c,
                                     const Terrain& terrain, sim::Evaluator& pool,
                                     sim::ControllerKind controller = sim::ControllerKind::kTripod);

}  // namespace robogan::cli
