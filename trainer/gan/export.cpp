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

// The terrain encoder's convolutions (ReLU after each) and its dense layer.
void encoder_weights(const TerrainEncoder& e, std::vector<ConvWeights>& convs, DenseWeights& dense) {
  for (const nn::Conv2d& c : e.convs) {
    ConvWeights cw;
    cw.in_channels = c.in_shape().channels;
    cw.out_channels = c.out_shape().channels;
    cw.kernel = c.kernel();
    cw.stride = c.stride();
    cw.relu = true;
    cw.weight = to_float_row_major(c.w.value);  // [out][in][ky][kx], our column order
    cw.bias = to_float_row_major(c.b.value);
    convs.push_back(std::move(cw));
  }
  dense = dense_weights(e.dense.w.value, e.dense.b.value, false);
}

}  // namespace

GeneratorWeights fold_generator(Generator& g) {
  GeneratorWeights out;
  out.height_map.input_scale_per_m = static_cast<float>(g.config.input_scale_per_m);
  encoder_weights(g.encoder, out.convs, out.encoder_dense);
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

HeadWeights head_weights(const PerformanceHead& head) {
  HeadWeights w;
  encoder_weights(head.net.encoder, w.convs, w.encoder_dense);
  for (const nn::Dense& d : head.net.mlp.hidden) w.layers.push_back(dense_weights(d.w.value, d.b.value, true));
  const double s = head.config.j_scale_m;
  w.layers.push_back(dense_weights(head.net.mlp.out.w.value * s, head.net.mlp.out.b.value * s, false));
  return w;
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
