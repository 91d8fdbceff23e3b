// Conditional MolGAN-style baseline (paper §V-B, its ref. [10]). MolGAN trains a GAN on a dataset
// for diversity and adds a reinforcement term for the objective. We have no dataset of good
// designs, so, as in the paper, the "real" data are uniformly random designs; the generator's loss
// is lambda * adversarial + (1 - lambda) * reward. The adversarial term is RoboGAN's BGAN loss
// (discrete outputs; trainer/gan/METHOD.md); the reward term is a policy gradient on simulated J (MolGAN uses a
// learned reward network to make J differentiable; the policy gradient needs none).
#pragma once

#include "baselines/learned_baseline.hpp"

namespace robogan::baselines {

class MolGan final : public LearnedBaseline {
 public:
  explicit MolGan(const BaselineConfig& config);
  std::string_view name() const override { return "molgan"; }
  gan::Generator* generator() override { return &g_; }

 private:
  StepResult train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) override;
  void write_state(nn::ByteWriter& w) const override;
  void read_state(nn::ByteReader& r) override;

  gan::Generator g_;
  gan::Discriminator d_;
  nn::Adam g_opt_, d_opt_;
};

}  // namespace robogan::baselines
