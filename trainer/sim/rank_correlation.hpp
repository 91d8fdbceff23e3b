// Spearman rank correlation, used to check that a cheaper physics setting ranks designs as the
// reference setting does.
#pragma once

#include <span>
#include <vector>

namespace robogan::sim {

// Ranks 1..n, ties sharing their average rank.
std::vector<double> average_ranks(std::span<const double> values);
// Pearson correlation of the average ranks; 0 when either side is constant.
double spearman(std::span<const double> a, std::span<const double> b);
// How good the cheap setting's first choice is by the reference: reference[argmax cheap] over
// max reference (1 when it picks the reference's best, whatever its sign; ties on cheap take the
// first). 0 when it picks another and the reference's best is not positive, or the inputs are empty.
double top_choice_ratio(std::span<const double> cheap, std::span<const double> reference);

}  // namespace robogan::sim
