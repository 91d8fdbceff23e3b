#include "baselines/fit2form.hpp"

#include "gan/adversarial_updates.hpp"
#include "nn/state_io.hpp"

namespace robogan::baselines {

Fit2Form::Fit2Form(const BaselineConfig& config)
    : LearnedBaseline(config), g_(seeded_generator(config_, 0xF17F0001)), opt_(g_.params(), config_.adam) {}

LearnedBaseline::StepResult Fit2Form::train_step(const gan::TerrainBatch& batch, sim::Evaluator& evaluator, Rng& rng) {
  const gan::GeneratedBatch gen = gan::generate_batch(g_, batch.maps, batch.inventory, batch.terrain_of, rng);
  StepResult r;
  r.j_m = simulate_batch(evaluator, gen.designs, batch, &r.failures);
  for (double j : r.j_m) r.loss -= j / static_cast<double>(r.j_m.size());  // -mean J
  g_.backward(policy_gradient_dlogits(gen.probs, gen.designs, r.j_m, batch.terrain_of));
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
