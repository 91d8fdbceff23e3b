// Freezing a trained generator into the field runtime's model file: batch normalisation is
// folded into the dense layer before it, weights become float, and the result is the
// GeneratorWeights of shared/model_writer.hpp.
#pragma once

#include <string>

#include "gan/performance_head.hpp"
#include "gan/trainer.hpp"
#include "robogan/model_writer.hpp"

namespace robogan::gan {

// Inference-mode generator as plain layers: for a hidden layer Dense(W, b) -> BN(gamma, beta,
// mean, var) -> ReLU, the folded layer is W' = diag(s) W, b' = s (b - mean) + beta with
// s = gamma / sqrt(var + eps).
GeneratorWeights fold_generator(Generator& g);
// The performance head as model-file layers, j_scale_m folded into its output layer (the
// runtime's output is J in metres).
HeadWeights head_weights(const PerformanceHead& head);
// export --head's default prior weight (m per nat), measured on the validation terrains (README).
inline constexpr float kDefaultPriorWeight_m = 0.3f;
// fold_generator plus the training record of the run.
GeneratorWeights export_weights(Trainer& trainer);

}  // namespace robogan::gan
