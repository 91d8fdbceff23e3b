// Exhaustive ground truth: J of all 4096 designs on a terrain, as a CSV table per terrain in a
// directory (`exhaustive` writes the same format), computed once and reused by `quality` and
// `experiment`.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gan/train_config.hpp"
#include "sim/evaluator.hpp"

namespace robogan::cli {

// exhaustive-seed<N>-e<episodes>[-d<duration>-dt<dt>][-learned-<policy hash>].csv
std::string table_name(std::uint64_t seed, const gan::TrainConfig& c);
// The identity of the J that exhaustive_table computes for c (its controller included).
std::string table_identity(const gan::TrainConfig& c);
// The table of `seed` in `dir`, computed with `pool()` (with progress) and written there when
// missing or of another J (its first line "# j: ..." names the J; a table of another J gets one
// line on stderr and is recomputed, never mixed in); `pool` is called only then, so callers can create it lazily.
std::vector<double> exhaustive_table(const std::string& dir, std::uint64_t seed, const gan::TrainConfig& c,
                                     const Terrain& terrain, const std::function<sim::Evaluator&()>& pool);

}  // namespace robogan::cli
