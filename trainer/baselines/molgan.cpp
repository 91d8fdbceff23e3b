#include "baselines/molgan.hpp"

#include "baselines/random_search.hpp"
#include "gan/adversarial_updates.hpp"

namespace robogan::baselines {

MolGan::MolGan(const BaselineConfig& config)
    : LearnedBaseline(config),
      g_(seeded_generator(config_, 0x301A0001)),
      d_(seeded_discriminator(config_, 0x301A0002)),
      g_opt_(g_.params(), config_.adam),
      d_opt_(d_.params(), config_.adam) {}

LearnedBaseline::StepResult MolGan::train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) {
  const auto n = static_cast<int>(batch.terrain_of.size());
  const gan::GeneratedBatch gen = gan::generate_batch(g_, batch.maps, batch.inventory, batch.terrain_of, rng);
  StepResult r;
  r.j_m = simulate_batch(evaluator, gen.designs, batch, &r.failures);
  // Random designs are the real data; then BGAN against the updated discriminator, plus the reward term.
  gan::discriminator_step(d_, d_opt_, batch.maps, batch.inventory, batch.terrain_of, random_designs(n, rng), gen.designs);
  const gan::BganGeneratorLoss adversarial =
      gan::bgan_generator_gradient(d_, batch.maps, batch.inventory, batch.terrain_of, gen.logits, gen.probs, config_.bgan_samples, rng);
  const double lambda = config_.molgan_lambda;
  g_.backward(lambda * adversarial.dlogits + (1 - lambda) * policy_gradient_dlogits(gen.probs, gen.designs, r.j_m, batch.terrain_of));
  g_opt_.step();
  r.loss = adversarial.loss;
  return r;
}

void MolGan::write_state(nn::ByteWriter& w) const {
  auto& self = const_cast<MolGan&>(*this);  // write_gan_state only reads the networks
  gan::write_gan_state(w, self.g_, self.d_, g_opt_, d_opt_);
}

void MolGan::read_state(nn::ByteReader& r) {
  gan::read_gan_state(r, g_, d_, g_opt_, d_opt_);
}

}  // namespace robogan::baselines
