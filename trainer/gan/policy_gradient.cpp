#include "gan/policy_gradient.hpp"

#include <cmath>
#include <vector>

#include "nn/port_softmax.hpp"

namespace robogan::gan {

nn::Mat policy_gradient_dlogits(const nn::Mat& probs, std::span<const Design> designs, std::span<const double> j_m,
                                std::span<const int> terrain_of) {
  const std::size_t n = designs.size();
  std::vector<double> sum, count;
  double mean = 0, sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto t = static_cast<std::size_t>(terrain_of[i]);
    if (t >= sum.size()) sum.resize(t + 1, 0.0), count.resize(t + 1, 0.0);
    sum[t] += j_m[i];
    count[t] += 1;
    mean += j_m[i] / static_cast<double>(n);
  }
  for (std::size_t i = 0; i < n; ++i) sq += (j_m[i] - mean) * (j_m[i] - mean) / static_cast<double>(n);
  const double scale = 1.0 / (std::sqrt(sq) + 1e-6);
  nn::Mat d = nn::Mat::Zero(nn::kLogits, static_cast<Eigen::Index>(n));
  nn::Vec hot(nn::kLogits);
  for (std::size_t i = 0; i < n; ++i) {
    const auto t = static_cast<std::size_t>(terrain_of[i]);
    const double advantage = (j_m[i] - sum[t] / count[t]) * scale;
    nn::one_hot(designs[i], hot);
    // d log P / d logits = one-hot - softmax, per port.
    const auto c = static_cast<Eigen::Index>(i);
    d.col(c) = -advantage / static_cast<double>(n) * (hot - probs.col(c));
  }
  return d;
}

}  // namespace robogan::gan
