// The network updates of a conditional GAN on designs, shared by RoboGAN's trainer and the MolGAN
// baseline (they differ only in what counts as "real"): drawing the generator's batch, one
// discriminator step, the generator's BGAN gradient (bgan_loss.hpp) against the discriminator, and
// the checkpoint state of the two networks with their optimisers.
// maps and inventory are the networks' per-terrain inputs (TerrainBatch).
#pragma once

#include <span>
#include <vector>

#include "gan/bgan_loss.hpp"
#include "gan/networks.hpp"
#include "nn/adam.hpp"
#include "nn/serialize.hpp"

namespace robogan::gan {

// One latent vector per entry of terrain_of, the generator in training mode, one design drawn
// per column of its per-port softmax.
struct GeneratedBatch {
  Mat logits, probs;  // 24 x N
  std::vector<Design> designs;
};
GeneratedBatch generate_batch(Generator& g, const Mat& maps, const Mat& inventory, std::span<const int> terrain_of, Rng& rng);

// One discriminator step on real against fake designs (BCE); both lists follow terrain_of. D has
// no batch norm, so real and fake go through it as one batch.
BceLoss discriminator_step(Discriminator& d, nn::Adam& opt, const Mat& maps, const Mat& inventory, std::span<const int> terrain_of,
                           std::span<const Design> real, std::span<const Design> fake);

// The generator's BGAN loss and dL/dlogits: samples_per_z designs drawn from each column of probs,
// weighted by the discriminator. Leaves no gradient in D.
BganGeneratorLoss bgan_generator_gradient(Discriminator& d, const Mat& maps, const Mat& inventory, std::span<const int> terrain_of,
                                          const Mat& logits, const Mat& probs, int samples_per_z, Rng& rng);

// G's parameters and batch-norm statistics, D's parameters, then both Adams' moments. Only reads
// g and d (their params() hand out mutable pointers).
void write_gan_state(nn::ByteWriter& w, Generator& g, Discriminator& d, const nn::Adam& g_opt, const nn::Adam& d_opt);
void read_gan_state(nn::ByteReader& r, Generator& g, Discriminator& d, nn::Adam& g_opt, nn::Adam& d_opt);

}  // namespace robogan::gan
