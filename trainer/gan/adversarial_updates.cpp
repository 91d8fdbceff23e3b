#include "gan/adversarial_updates.hpp"

#include "nn/port_softmax.hpp"
#include "nn/state_io.hpp"

namespace robogan::gan {

GeneratedBatch generate_batch(Generator& g, const Mat& maps, const Mat& inventory, std::span<const int> terrain_of, Rng& rng) {
  const auto n = static_cast<int>(terrain_of.size());
  GeneratedBatch b;
  b.logits = g.forward(maps, inventory, terrain_of, latent_batch(g.config.feature_dim, n, rng), /*training=*/true);
  b.probs = nn::port_softmax(b.logits);
  for (int i = 0; i < n; ++i) b.designs.push_back(nn::sample_design(b.probs, i, rng));
  return b;
}

BceLoss discriminator_step(Discriminator& d, nn::Adam& opt, const Mat& maps, const Mat& inventory, std::span<const int> terrain_of,
                           std::span<const Design> real, std::span<const Design> fake) {
  std::vector<Design> both(real.begin(), real.end());
  both.insert(both.end(), fake.begin(), fake.end());
  std::vector<int> both_terrain(terrain_of.begin(), terrain_of.end());
  both_terrain.insert(both_terrain.end(), terrain_of.begin(), terrain_of.end());
  const auto n = static_cast<Eigen::Index>(real.size());
  const Mat logits = d.forward(maps, inventory, both_terrain, one_hot_batch(both));
  BceLoss bce = discriminator_bce(logits.leftCols(n), logits.rightCols(n));
  Mat grad(1, 2 * n);
  grad << bce.dreal, bce.dfake;
  d.backward(grad);
  opt.step();
  return bce;
}

BganGeneratorLoss bgan_generator_gradient(Discriminator& d, const Mat& maps, const Mat& inventory, std::span<const int> terrain_of,
                                          const Mat& logits, const Mat& probs, int samples_per_z, Rng& rng) {
  std::vector<Design> samples;
  std::vector<int> sample_terrain;
  for (std::size_t i = 0; i < terrain_of.size(); ++i)
    for (int m = 0; m < samples_per_z; ++m) {
      samples.push_back(nn::sample_design(probs, static_cast<Eigen::Index>(i), rng));
      sample_terrain.push_back(terrain_of[i]);
    }
  const Mat s_logits = d.forward(maps, inventory, sample_terrain, one_hot_batch(samples));
  const std::vector<double> sl(s_logits.data(), s_logits.data() + s_logits.size());
  BganGeneratorLoss gl = bgan_generator_loss(logits, samples, sl, samples_per_z);
  nn::zero_grad(d.params());
  return gl;
}

void write_gan_state(nn::ByteWriter& w, Generator& g, Discriminator& d, const nn::Adam& g_opt, const nn::Adam& d_opt) {
  nn::write_params(w, g.params());
  nn::write_norm_stats(w, g.norms());
  nn::write_params(w, d.params());
  nn::write_adam(w, g_opt);
  nn::write_adam(w, d_opt);
}

void read_gan_state(nn::ByteReader& r, Generator& g, Discriminator& d, nn::Adam& g_opt, nn::Adam& d_opt) {
  nn::read_params(r, g.params());
  nn::read_norm_stats(r, g.norms());
  nn::read_params(r, d.params());
  nn::read_adam(r, g_opt);
  nn::read_adam(r, d_opt);
}

}  // namespace robogan::gan
