#include "baselines/molgan.hpp"

#include "baselines/random_search.hpp"
#include "gan/bgan_loss.hpp"
#include "nn/port_softmax.hpp"
#include "nn/state_io.hpp"

namespace robogan::baselines {

MolGan::MolGan(const BaselineConfig& config)
    : LearnedBaseline(config),
      g_(seeded_generator(config_, 0x301A0001)),
      d_(seeded_discriminator(config_, 0x301A0002)),
      g_opt_(g_.params(), config_.adam),
      d_opt_(d_.params(), config_.adam) {}

LearnedBaseline::StepResult MolGan::train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) {
  const auto n = static_cast<int>(batch.terrain_of.size());
  const Mat logits = g_.forward(batch.maps, batch.terrain_of, gan::latent_batch(config_.net.feature_dim, n, rng), true);
  const Mat probs = nn::port_softmax(logits);
  std::vector<Design> fake;
  for (int i = 0; i < n; ++i) fake.push_back(nn::sample_design(probs, i, rng));
  StepResult r;
  r.j_m = simulate_batch(evaluator, fake, batch);

  // Discriminator: random designs real, generated ones fake.
  std::vector<Design> both = random_designs(n, rng);
  both.insert(both.end(), fake.begin(), fake.end());
  std::vector<int> both_terrain = batch.terrain_of;
  both_terrain.insert(both_terrain.end(), batch.terrain_of.begin(), batch.terrain_of.end());
  const Mat d_logits = d_.forward(batch.maps, both_terrain, gan::one_hot_batch(both));
  const gan::BceLoss bce = gan::discriminator_bce(d_logits.leftCols(n), d_logits.rightCols(n));
  Mat d_grad(1, 2 * n);
  d_grad << bce.dreal, bce.dfake;
  d_.backward(d_grad);
  d_opt_.step();

  // Generator: BGAN against the updated discriminator, plus the reward term.
  const int m_count = config_.bgan_samples;
  std::vector<Design> samples;
  std::vector<int> sample_terrain;
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < m_count; ++m) {
      samples.push_back(nn::sample_design(probs, i, rng));
      sample_terrain.push_back(batch.terrain_of[static_cast<std::size_t>(i)]);
    }
  const Mat s_logits = d_.forward(batch.maps, sample_terrain, gan::one_hot_batch(samples));
  const std::vector<double> sl(s_logits.data(), s_logits.data() + s_logits.size());
  const gan::BganGeneratorLoss adversarial = gan::bgan_generator_loss(logits, samples, sl, m_count);
  nn::zero_grad(d_.params());
  const double lambda = config_.molgan_lambda;
  g_.backward(lambda * adversarial.dlogits + (1 - lambda) * policy_gradient_dlogits(probs, fake, r.j_m, batch.terrain_of));
  g_opt_.step();
  r.loss = adversarial.loss;
  return r;
}

void MolGan::write_state(nn::ByteWriter& w) const {
  auto& self = const_cast<MolGan&>(*this);  // params() hands out mutable pointers; we only read
  nn::write_params(w, self.g_.params());
  nn::write_norm_stats(w, self.g_.norms());
  nn::write_params(w, self.d_.params());
  nn::write_adam(w, g_opt_);
  nn::write_adam(w, d_opt_);
}

void MolGan::read_state(nn::ByteReader& r) {
  nn::read_params(r, g_.params());
  nn::read_norm_stats(r, g_.norms());
  nn::read_params(r, d_.params());
  nn::read_adam(r, g_opt_);
  nn::read_adam(r, d_opt_);
}

}  // namespace robogan::baselines
