// RoboGAN's networks (paper §IV-A/B).
//
//   terrain encoder: height map (1 x 20 x 50, heights x input_scale_per_m)
//                    -> conv 3x3x32 stride s, ReLU -> conv 3x3x32 stride s, ReLU -> flatten -> dense to P
//   generator:       [t, c, z], z ~ N(0, I_P) -> 3 x (dense 64, batch norm, ReLU) -> dense 24 -> per-port softmax
//   discriminator:   [t, c, one-hot design]   -> 3 x (dense 64, ReLU)             -> dense 1 (logit)
//
// c is the module inventory (inventory.hpp, 3 numbers) in an inventory-conditioned network, and
// absent in the paper's, which sees only the terrain.
//
// Strides: with stride 2 the two convolutions take the 50 x 20 map to 25 x 10 and 13 x 5, so the
// flattened trunk has 32 x 13 x 5 = 2080 features and the dense to P = 64 has 133k weights;
// with stride 1 it would be 32,000 x 64 = 2M weights (8 MiB as floats), over the 1 MiB budget
// of the model file. Blocks are 0.1-1 m wide (0.5-5 cells), so a 0.4 m receptive step still
// sees every block.
//
// The discriminator has no batch norm, so the BGAN importance weights of a sample do not depend
// on which other samples share its batch. A batch mixes several terrains: with one terrain per
// batch, the generator's batch norm would subtract the terrain feature t (the same for every
// sample) from the first hidden layer and the generator could not condition on the terrain.
#pragma once

#include <span>
#include <vector>

#include "nn/layers.hpp"
#include "robogan/design.hpp"
#include "robogan/terrain.hpp"

namespace robogan::gan {

using nn::Mat;

struct NetConfig {
  int feature_dim = 64;       // P: terrain feature size, and the latent size
  int conv_channels = 32;
  int conv_layers = 2;
  int conv_stride = 2;
  int hidden = 64;
  int hidden_layers = 3;
  double input_scale_per_m = 6.25;  // 1 / 0.16 m, terrain version 1's tallest block; kept so models compare
  int inventory_inputs = 0;         // 0: the paper's networks; kInventoryInputs: conditioned on c
};

// The height map of a terrain as the network's input column (kMapCells x 1).
nn::Vec encoder_input(const Terrain& t, const NetConfig& config);
nn::Vec encoder_input(const HeightMap& map, const NetConfig& config);

class TerrainEncoder {
 public:
  TerrainEncoder() = default;
  TerrainEncoder(const std::string& name, const NetConfig& config, Rng& rng);
  Mat forward(const Mat& maps);     // kMapCells x T -> P x T
  void backward(const Mat& dfeatures);
  std::vector<nn::Param*> params();

  std::vector<nn::Conv2d> convs;
  std::vector<nn::Relu> relus;
  nn::Dense dense;
};

// Hidden stack of dense layers, optionally batch-normalised, each followed by ReLU, then a
// linear output layer.
class Mlp {
 public:
  Mlp() = default;
  Mlp(const std::string& name, int in, int hidden, int layers, int out, bool batch_norm, Rng& rng);
  Mat forward(const Mat& x, bool training);
  Mat backward(const Mat& dy);
  std::vector<nn::Param*> params();

  std::vector<nn::Dense> hidden;
  std::vector<nn::BatchNorm> norms;  // empty without batch norm
  std::vector<nn::Relu> relus;
  nn::Dense out;
};

// Which terrain (a column of the maps) each sample of a batch belongs to.
using TerrainOf = std::span<const int>;

class Generator {
 public:
  Generator() = default;
  Generator(const NetConfig& config, Rng& rng);
  // maps: kMapCells x T; inventory: inventory_inputs x T (c of each terrain column; 0 rows for
  // the paper's network); z: P x N -> logits 24 x N.
  Mat forward(const Mat& maps, const Mat& inventory, TerrainOf terrain_of, const Mat& z, bool training);
  // The paper's network (no inventory input).
  Mat forward(const Mat& maps, TerrainOf terrain_of, const Mat& z, bool training) {
    return forward(maps, Mat(0, maps.cols()), terrain_of, z, training);
  }
  void backward(const Mat& dlogits);  // after a forward
  std::vector<nn::Param*> params();
  std::vector<nn::BatchNorm*> norms();

  NetConfig config;
  TerrainEncoder encoder;
  Mlp mlp;

 private:
  std::vector<int> terrain_of_;
  Eigen::Index terrains_ = 0;
};

class Discriminator {
 public:
  Discriminator() = default;
  Discriminator(const NetConfig& config, Rng& rng);
  // designs: one-hot 24 x N -> logits 1 x N; maps and inventory as the generator's.
  Mat forward(const Mat& maps, const Mat& inventory, TerrainOf terrain_of, const Mat& designs);
  Mat forward(const Mat& maps, TerrainOf terrain_of, const Mat& designs) {
    return forward(maps, Mat(0, maps.cols()), terrain_of, designs);
  }
  void backward(const Mat& dlogits);
  std::vector<nn::Param*> params();

  NetConfig config;
  TerrainEncoder encoder;
  Mlp mlp;

 private:
  std::vector<int> terrain_of_;
  Eigen::Index terrains_ = 0;
};

// One-hot columns of designs (24 x N).
Mat one_hot_batch(std::span<const Design> designs);
// Standard normal latent batch (P x n).
Mat latent_batch(int dim, int n, Rng& rng);

}  // namespace robogan::gan
