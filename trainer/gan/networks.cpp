#include "gan/networks.hpp"

#include <stdexcept>
#include <string>

#include "nn/port_softmax.hpp"

namespace robogan::gan {
namespace {

// [features of each sample's terrain ; extra], the MLP's input.
Mat concat_features(const Mat& t, TerrainOf terrain_of, const Mat& extra) {
  Mat x(t.rows() + extra.rows(), extra.cols());
  for (Eigen::Index i = 0; i < extra.cols(); ++i) {
    x.col(i).head(t.rows()) = t.col(terrain_of[static_cast<std::size_t>(i)]);
    x.col(i).tail(extra.rows()) = extra.col(i);
  }
  return x;
}

// The gradient reaching the terrain features: summed over the samples of each terrain.
Mat terrain_grad(const Mat& dx, const std::vector<int>& terrain_of, Eigen::Index terrains, Eigen::Index feature_dim) {
  Mat dt = Mat::Zero(feature_dim, terrains);
  for (Eigen::Index i = 0; i < dx.cols(); ++i) dt.col(terrain_of[static_cast<std::size_t>(i)]) += dx.col(i).head(feature_dim);
  return dt;
}

void append(std::vector<nn::Param*>& to, std::vector<nn::Param*> from) { to.insert(to.end(), from.begin(), from.end()); }

// A terrain column's condition: its features and, below them, its inventory code.
Mat with_inventory(const Mat& features, const Mat& inventory, int inventory_inputs) {
  if (inventory.rows() != inventory_inputs || (inventory_inputs > 0 && inventory.cols() != features.cols()))
    throw std::invalid_argument("network input: inventory of " + std::to_string(inventory.rows()) + " x " +
                                std::to_string(inventory.cols()) + ", the network takes " + std::to_string(inventory_inputs) +
                                " rows per terrain");
  if (inventory_inputs == 0) return features;
  Mat x(features.rows() + inventory.rows(), features.cols());
  x << features, inventory;
  return x;
}

}  // namespace

nn::Vec encoder_input(const Terrain& t, const NetConfig& config) { return encoder_input(rasterize(t), config); }

nn::Vec encoder_input(const HeightMap& map, const NetConfig& config) {
  nn::Vec v(kMapCells);
  for (int i = 0; i < kMapCells; ++i) v(i) = map[static_cast<std::size_t>(i)] * config.input_scale_per_m;
  return v;
}

TerrainEncoder::TerrainEncoder(const std::string& name, const NetConfig& c, Rng& rng) {
  nn::MapShape shape{1, kMapCellsY, kMapCellsX};
  for (int i = 0; i < c.conv_layers; ++i) {
    convs.emplace_back(name + ".conv" + std::to_string(i), shape, c.conv_channels, 3, c.conv_stride, rng);
    shape = convs.back().out_shape();
  }
  relus.resize(convs.size());
  dense = nn::Dense(name + ".dense", shape.size(), c.feature_dim, rng);
}

Mat TerrainEncoder::forward(const Mat& maps) {
  Mat x = maps;
  for (std::size_t i = 0; i < convs.size(); ++i) x = relus[i].forward(convs[i].forward(x));
  return dense.forward(x);
}

void TerrainEncoder::backward(const Mat& dfeatures) {
  Mat d = dense.backward(dfeatures);
  for (std::size_t i = convs.size(); i-- > 0;) d = convs[i].backward(relus[i].backward(d));
}

std::vector<nn::Param*> TerrainEncoder::params() {
  std::vector<nn::Param*> p;
  for (auto& c : convs) append(p, c.params());
  append(p, dense.params());
  return p;
}

Mlp::Mlp(const std::string& name, int in, int width, int layers, int out_features, bool batch_norm, Rng& rng) {
  for (int i = 0; i < layers; ++i) {
    hidden.emplace_back(name + ".hidden" + std::to_string(i), i == 0 ? in : width, width, rng);
    if (batch_norm) norms.emplace_back(name + ".norm" + std::to_string(i), width);
  }
  relus.resize(hidden.size());
  out = nn::Dense(name + ".out", layers > 0 ? width : in, out_features, rng);
}

Mat Mlp::forward(const Mat& x, bool training) {
  Mat h = x;
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    h = hidden[i].forward(h);
    if (!norms.empty()) h = norms[i].forward(h, training);
    h = relus[i].forward(h);
  }
  return out.forward(h);
}

Mat Mlp::backward(const Mat& dy) {
  Mat d = out.backward(dy);
  for (std::size_t i = hidden.size(); i-- > 0;) {
    d = relus[i].backward(d);
    if (!norms.empty()) d = norms[i].backward(d);
    d = hidden[i].backward(d);
  }
  return d;
}

std::vector<nn::Param*> Mlp::params() {
  std::vector<nn::Param*> p;
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    append(p, hidden[i].params());
    if (!norms.empty()) append(p, norms[i].params());
  }
  append(p, out.params());
  return p;
}

Generator::Generator(const NetConfig& c, Rng& rng)
    : config(c),
      encoder("g.encoder", c, rng),
      mlp("g.mlp", 2 * c.feature_dim + c.inventory_inputs, c.hidden, c.hidden_layers, nn::kLogits, /*batch_norm=*/true, rng) {}

Mat Generator::forward(const Mat& maps, const Mat& inventory, TerrainOf terrain_of, const Mat& z, bool training) {
  terrain_of_.assign(terrain_of.begin(), terrain_of.end());
  terrains_ = maps.cols();
  return mlp.forward(concat_features(with_inventory(encoder.forward(maps), inventory, config.inventory_inputs), terrain_of, z),
                     training);
}

void Generator::backward(const Mat& dlogits) {
  encoder.backward(terrain_grad(mlp.backward(dlogits), terrain_of_, terrains_, config.feature_dim));
}

std::vector<nn::Param*> Generator::params() {
  auto p = encoder.params();
  append(p, mlp.params());
  return p;
}

std::vector<nn::BatchNorm*> Generator::norms() {
  std::vector<nn::BatchNorm*> n;
  for (auto& b : mlp.norms) n.push_back(&b);
  return n;
}

Discriminator::Discriminator(const NetConfig& c, Rng& rng)
    : config(c),
      encoder("d.encoder", c, rng),
      mlp("d.mlp", c.feature_dim + c.inventory_inputs + nn::kLogits, c.hidden, c.hidden_layers, 1, /*batch_norm=*/false, rng) {}

Mat Discriminator::forward(const Mat& maps, const Mat& inventory, TerrainOf terrain_of, const Mat& designs) {
  terrain_of_.assign(terrain_of.begin(), terrain_of.end());
  terrains_ = maps.cols();
  return mlp.forward(
      concat_features(with_inventory(encoder.forward(maps), inventory, config.inventory_inputs), terrain_of, designs), false);
}

void Discriminator::backward(const Mat& dlogits) {
  encoder.backward(terrain_grad(mlp.backward(dlogits), terrain_of_, terrains_, config.feature_dim));
}

std::vector<nn::Param*> Discriminator::params() {
  auto p = encoder.params();
  append(p, mlp.params());
  return p;
}

Mat one_hot_batch(std::span<const Design> designs) {
  Mat m(nn::kLogits, static_cast<Eigen::Index>(designs.size()));
  for (std::size_t i = 0; i < designs.size(); ++i) nn::one_hot(designs[i], m.col(static_cast<Eigen::Index>(i)));
  return m;
}

Mat latent_batch(int dim, int n, Rng& rng) {
  Mat z(dim, n);
  for (Eigen::Index j = 0; j < z.cols(); ++j)
    for (Eigen::Index i = 0; i < z.rows(); ++i) z(i, j) = rng.normal();
  return z;
}

}  // namespace robogan::gan
