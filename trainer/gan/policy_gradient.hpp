// Policy gradient (REINFORCE) on the generator's per-port softmax logits, for designs scored by
// the simulator: J is not differentiable in the design, so the gradient of expected J is
// E[(J - baseline) d log P(x) / d logits]. Used by the Fit2form and MolGAN baselines and by
// RoboGAN's optional reward term (TrainConfig::reward_weight).
#pragma once

#include <span>

#include "nn/layers.hpp"
#include "robogan/design.hpp"

namespace robogan::gan {

// dL/dlogits for L = -mean_i a_i log P(x_i), a_i = (J_i - mean J of x_i's terrain) / (std of J
// over the batch): probs and designs column by column, terrain_of groups the samples.
nn::Mat policy_gradient_dlogits(const nn::Mat& probs, std::span<const Design> designs, std::span<const double> j_m,
                                std::span<const int> terrain_of);

}  // namespace robogan::gan
