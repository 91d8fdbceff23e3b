// Fit2form-style baseline (paper §V-B, its ref. [6]): a terrain-conditioned generator trained to
// maximise the expected J of its designs. Designs are discrete and J is not differentiable, so,
// as in the paper, the gradient is a policy gradient (REINFORCE with a per-terrain mean
// baseline). The network is RoboGAN's generator, so it exports to and samples in the runtime.
#pragma once

#include "baselines/learned_baseline.hpp"

namespace robogan::baselines {

class Fit2Form final : public LearnedBaseline {
 public:
  explicit Fit2Form(const BaselineConfig& config);
  std::string_view name() const override { return "fit2form"; }
  gan::Generator* generator() override { return &g_; }

 private:
  StepResult train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) override;
  void write_state(nn::ByteWriter& w) const override;
  void read_state(nn::ByteReader& r) override;

  gan::Generator g_;
  nn::Adam opt_;
};

}  // namespace robogan::baselines
