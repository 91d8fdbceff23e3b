// The design distribution of the generator: 6 x 4 logits laid out [port][type], one softmax per
// port; ports are independent given the logits.
#pragma once

#include <array>

#include "nn/layers.hpp"
#include "robogan/design.hpp"

namespace robogan::nn {

inline constexpr int kLogits = kPortCount * kModuleTypeCount;

// Per-port softmax of each column (kLogits x batch).
Mat port_softmax(const Mat& logits);
// log P(design) = sum over ports of log softmax of the chosen type, for one column of logits.
double log_prob(const Mat& logits, Eigen::Index column, const Design& d);
// One design drawn port by port from a column of probabilities.
Design sample_design(const Mat& probs, Eigen::Index column, Rng& rng);
// One-hot encoding (kLogits x 1) as the discriminator reads a design.
void one_hot(const Design& d, Eigen::Ref<Vec> out);

}  // namespace robogan::nn
