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

}  // namespace robogan::sim
