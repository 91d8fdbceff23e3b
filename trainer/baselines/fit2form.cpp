#include "baselines/fit2form.hpp"

#include "nn/port_softmax.hpp"
#include "nn/state_io.hpp"

namespace robogan::baselines {

Fit2Form::Fit2Form(const BaselineConfig& config)
    : LearnedBaseline(config), g_(seeded_generator(config_, 0xF17F0001)), opt_(g_.params(), config_.adam) {}

LearnedBaseline::StepResult Fit2Form::train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) {
  const auto n = static_cast<int>(batch.terrain_of.size());
  const Mat logits = g_.forward(batch.maps, batch.terrain_of, gan::latent_batch(config_.net.feature_dim, n, rng), true);
  const Mat probs = nn::port_softmax(logits);
  std::vector<Design> designs;
  for (int i = 0; i < n; ++i) designs.push_back(nn::sample_design(probs, i, rng));
  StepResult r;
  r.j_m = simulate_batch(evaluator, designs, batch);
  const Mat d = policy_gradient_dlogits(probs, designs, r.j_m, batch.terrain_of);
  for (int i = 0; i < n; ++i) r.loss -= r.j_m[static_cast<std::size_t>(i)] / n;  // -mean J
  g_.backward(d);
  opt_.step();
  return r;
}

void Fit2Form::write_state(nn::ByteWriter& w) const {
  auto& g = const_cast<gan::Generator&>(g_);  // params() hands out mutable pointers; we only read
  nn::write_params(w, g.params());
  nn::write_norm_stats(w, g.norms());
  nn::write_adam(w, opt_);
}

void Fit2Form::read_state(nn::ByteReader& r) {
  nn::read_params(r, g_.params());
  nn::read_norm_stats(r, g_.norms());
  nn::read_adam(r, opt_);
}

}  // namespace robogan::baselines
