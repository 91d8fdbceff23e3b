#include "rank_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace robogan::sim {

std::vector<double> average_ranks(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return values[i] < values[j]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double rank = (static_cast<double>(i + j) / 2.0) + 1.0;
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

double spearman(std::span<const double> a, std::span<const double> b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n < 2) return 0.0;
  const auto ra = average_ranks(a.first(n)), rb = average_ranks(b.first(n));
  const double mean = (static_cast<double>(n) + 1.0) / 2.0;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sab += (ra[i] - mean) * (rb[i] - mean);
    saa += (ra[i] - mean) * (ra[i] - mean);
    sbb += (rb[i] - mean) * (rb[i] - mean);
  }
  if (saa == 0 || sbb == 0) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

double top_choice_ratio(std::span<const double> cheap, std::span<const double> reference) {
  const std::size_t n = std::min(cheap.size(), reference.size());
  if (n == 0) return 0.0;
  const auto top = static_cast<std::size_t>(std::max_element(cheap.begin(), cheap.begin() + static_cast<std::ptrdiff_t>(n)) - cheap.begin());
  const double best = *std::max_element(reference.begin(), reference.begin() + static_cast<std::ptrdiff_t>(n));
  if (reference[top] == best) return 1.0;  // also when no design moves forward
  return best > 0 ? reference[top] / best : 0.0;
}

}  // namespace robogan::sim
