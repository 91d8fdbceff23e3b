// Losses of the conditional boundary-seeking GAN (paper §IV; Hjelm et al., BGAN; settings in METHOD.md).
//
// Generator: for each latent z_i, M designs x_im are drawn from the per-port softmax; their
// importance weights are w_im = softmax over m of the discriminator's logit l(x_im) (the logit is
// log D/(1-D), so this is D/(1-D) normalised over the M samples; the paper's eq. 2 writes the
// same idea with D / sum D, METHOD.md); no gradient flows
// through the weights. L_G = -mean_i sum_m w_im log P(x_im | z_i, T).
// Discriminator: binary cross-entropy, evolved designs labelled real, generated ones fake (eq. 3).
#pragma once

#include <span>
#include <vector>

#include "nn/layers.hpp"
#include "robogan/design.hpp"

namespace robogan::gan {

struct BganGeneratorLoss {
  double loss = 0.0;
  double mean_ess = 0.0;  // effective sample size 1 / sum w^2, averaged over z; in [1, M]
  nn::Mat dlogits;        // dL/dlogits, 24 x N
};

// logits: 24 x N generator outputs; samples[i * M + m] and d_logits[i * M + m] the M samples of
// column i and the discriminator's logits for them.
BganGeneratorLoss bgan_generator_loss(const nn::Mat& logits, std::span<const Design> samples,
                                      std::span<const double> d_logits, int samples_per_z);

struct BceLoss {
  double loss = 0.0;
  nn::Mat dreal, dfake;  // gradients with respect to the logits, 1 x N each
};

// -mean log sigmoid(real) - mean log(1 - sigmoid(fake)), computed stably from logits.
BceLoss discriminator_bce(const nn::Mat& real_logits, const nn::Mat& fake_logits);

}  // namespace robogan::gan
