// The performance head (README, Emergency answers): a network that predicts J (m) of a design on
// a terrain, trained by regression on the simulator's own evaluations (head_samples.hpp), and
// shipped in the model file. Under module limits the runtime scores every feasible design with
// it and answers the best predicted ones: the generator alone never learned what is good without
// wheels, because its data creation never asked.
//
//   terrain encoder: height map -> conv 3x3 x C, stride 2, ReLU -> conv 3x3 x C, stride 2, ReLU -> dense to P
//   head:            [t, one-hot design] -> dense H, ReLU -> dense 1 (J / j_scale_m)
//
// One hidden layer keeps a query cheap: its first layer is W_t t (once per terrain) plus the six
// columns of the design's ports, so scoring all 4096 designs is a sum, a ReLU and a dot product
// each. It is the discriminator's shape (networks.hpp) with a regression target.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gan/head_samples.hpp"
#include "gan/networks.hpp"

namespace robogan::gan {

struct HeadConfig {
  NetConfig net{.feature_dim = 32, .conv_channels = 16, .conv_layers = 2, .conv_stride = 2, .hidden = 256, .hidden_layers = 1};
  double j_scale_m = 10.0;            // the network's output is J / j_scale_m
  int steps = 3000;                   // Adam steps
  int terrains_per_batch = 32;        // each step: all samples of this many terrains
  double lr = 1e-3;
  double validation_fraction = 0.1;   // of the terrains, held out for the fit figures
  std::uint64_t seed = 1;
};

// A data set grouped by terrain.
struct HeadData {
  std::string j_identity;
  std::vector<std::uint64_t> terrain_seeds;
  std::vector<std::vector<Design>> designs;  // per terrain
  std::vector<std::vector<double>> j_m;      // per terrain, as designs
  std::size_t samples() const;
};

// Samples grouped by terrain seed, terrains in order of first appearance.
HeadData head_data_from(const std::vector<HeadSample>& samples, std::string j_identity);
// Every chunk file of `dir` (head-data's output); std::runtime_error naming the file when one is
// malformed, of another J than the first, or when there are none.
HeadData load_head_data(const std::string& dir);

class PerformanceHead {
 public:
  PerformanceHead() = default;
  explicit PerformanceHead(const HeadConfig& config);  // initial weights from config.seed
  // Predicted J, m, of designs (one-hot 24 x N) on terrain columns of maps.
  Mat predict_m(const Mat& maps, TerrainOf terrain_of, const Mat& designs);

  HeadConfig config;
  Discriminator net;  // the same terrain-conditioned design scorer, here a regressor
};

struct HeadFit {
  double train_rmse_m = 0;
  double validation_rmse_m = 0;
  // Mean over held-out terrains of Spearman's rho between predicted and simulated J.
  double validation_spearman = 0;
  int train_terrains = 0, validation_terrains = 0;
};

// Adam on the squared error of J / j_scale_m; deterministic from config.seed. progress(step, steps).
HeadFit train_head(PerformanceHead& head, const HeadData& data, const std::function<void(int, int)>& progress = {});
// The fit figures of `head` on the held-out terrains of `data` (the split train_head made).
HeadFit evaluate_head(PerformanceHead& head, const HeadData& data);

// The head as its file: "RGH1" container with the config, the J identity and the parameters.
std::string head_file_bytes(PerformanceHead& head, const std::string& j_identity);
// std::runtime_error naming `source` on a damaged or foreign file.
PerformanceHead parse_head_file(const std::string& bytes, const std::string& source, std::string* j_identity);

}  // namespace robogan::gan
