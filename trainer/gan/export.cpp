#include "gan/export.hpp"

#include "sim/j_identity.hpp"

namespace robogan::gan {
namespace {

std::vector<float> to_float_row_major(const Mat& m) {
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(static_cast<float>(m(r, c)));
  return out;
}

DenseWeights dense_weights(const Mat& w, const Mat& b, bool relu) {
  DenseWeights d;
  d.in_features = static_cast<int>(w.cols());
  d.out_features = static_cast<int>(w.rows());
  d.relu = relu;
  d.weight = to_float_row_major(w);
  d.bias = to_float_row_major(b);
  return d;
}

}  // namespace

GeneratorWeights fold_generator(Generator& g) {
  GeneratorWeights out;
  out.height_map.input_scale_per_m = static_cast<float>(g.config.input_scale_per_m);
  for (const nn::Conv2d& c : g.encoder.convs) {
    ConvWeights cw;
    cw.in_channels = c.in_shape().channels;
    cw.out_channels = c.out_shape().channels;
    cw.kernel = c.kernel();
    cw.stride = c.stride();
    cw.relu = true;
    cw.weight = to_float_row_major(c.w.value);  // [out][in][ky][kx], our column order
    cw.bias = to_float_row_major(c.b.value);
    out.convs.push_back(std::move(cw));
  }
  out.encoder_dense = dense_weights(g.encoder.dense.w.value, g.encoder.dense.b.value, false);
  out.feature_dim = g.config.feature_dim;
  out.latent_dim = g.config.feature_dim;
  out.inventory_dim = g.config.inventory_inputs;
  for (std::size_t i = 0; i < g.mlp.hidden.size(); ++i) {
    const nn::Dense& d = g.mlp.hidden[i];
    const nn::BatchNorm& bn = g.mlp.norms[i];
    const nn::Vec s = bn.gamma.value.col(0).array() / (bn.running_var.array() + bn.eps).sqrt();
    const Mat w = s.asDiagonal() * d.w.value;
    const Mat b = (s.array() * (d.b.value.col(0) - bn.running_mean).array() + bn.beta.value.col(0).array()).matrix();
    out.mlp.push_back(dense_weights(w, b, true));
  }
  out.mlp.push_back(dense_weights(g.mlp.out.w.value, g.mlp.out.b.value, false));
  return out;
}

GeneratorWeights export_weights(Trainer& trainer) {
  GeneratorWeights w = fold_generator(trainer.generator());
  const TrainConfig& c = trainer.config();
  w.training.seed = c.seed;
  w.training.preset = c.preset;
  w.training.config_json = config_to_json(c);
  w.training.iterations = trainer.iteration();
  w.training.evaluations = trainer.total_evaluations();
  w.training.cache_hits = trainer.total_cache_hits();
  w.training.wall_s = trainer.wall_s();
  w.training.final_mean_j_m = trainer.last_generated_mean_j();
  w.training.crowding = c.evolution.crowding;
  w.training.j_identity = sim::j_identity(c.sim_config());
  return w;
}

}  // namespace robogan::gan
