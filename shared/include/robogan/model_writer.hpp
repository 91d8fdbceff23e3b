// Writes robogan model files (.rgm): the trainer's exporter fills GeneratorWeights after
// folding batch normalisation, and the runtime's tests build their models with it too.
//
// The writer copies what it is given and does not judge the architecture, so that tests can
// write deliberately wrong models; the runtime's loader (runtime/include/robogan/runtime/model.hpp)
// is the check: an exporter should load its own bytes with it before shipping them.
// C++20, allocates freely (off the field computer's hot path).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "robogan/design.hpp"
#include "robogan/model_format.hpp"
#include "robogan/terrain.hpp"

namespace robogan {

// k x k convolution, zero "same" padding k/2, then ReLU when relu. weight [out][in][k][k].
struct ConvWeights {
  int in_channels = 0;
  int out_channels = 0;
  int kernel = 3;
  int stride = 1;
  bool relu = true;
  std::vector<float> weight;
  std::vector<float> bias;
};

// y = W x + b, then ReLU when relu. weight [out][in], batch norm already folded in.
struct DenseWeights {
  int in_features = 0;
  int out_features = 0;
  bool relu = true;
  std::vector<float> weight;
  std::vector<float> bias;
};

// The performance head: its terrain encoder (convs, then encoder_dense: feature h) and layers over
// [h, one-hot design] (ReLU on all but the last, whose one output is J in metres).
struct HeadWeights {
  std::vector<ConvWeights> convs;
  DenseWeights encoder_dense;
  std::vector<DenseWeights> layers;
  float prior_weight_m = 0.0f;  // ranking: predicted J + this x log of the generator's per-port marginal
};

// Defaults: HeightMapGeometry of terrain.hpp.
struct HeightMapInputSpec {
  int cells_x = HeightMapGeometry::kCellsX;
  int cells_y = HeightMapGeometry::kCellsY;
  float cell_m = static_cast<float>(HeightMapGeometry::kCell_m);
  float x_min_m = static_cast<float>(HeightMapGeometry::kXMin_m);
  float y_min_m = static_cast<float>(HeightMapGeometry::kYMin_m);
  float input_scale_per_m = 1.0f;  // the network sees height_m * input_scale_per_m
};

// TrainingInfo of the schema: what `robogan model info` shows.
struct TrainingRecord {
  std::uint64_t seed = 0;
  std::string preset;
  std::string config_json;
  int iterations = 0;
  std::int64_t evaluations = 0;
  std::int64_t cache_hits = 0;
  double wall_s = 0;
  double final_mean_j_m = 0;
  bool crowding = false;
  std::string j_identity;
};

// The frozen generator: height map -> convs -> flatten [c][y][x] -> encoder_dense (feature t,
// feature_dim values) -> mlp over [t, c, z] (c: inventory_dim values of inventory_code, none in
// the paper's generator; z of latent_dim values) -> port_count x 4 logits laid out [port][type]
// in Module order.
struct GeneratorWeights {
  std::uint32_t schema_version = kModelSchemaVersion;
  std::vector<std::string> module_types{"none", "leg", "wheel", "legwheel"};
  int port_count = kPortCount;
  HeightMapInputSpec height_map;
  std::vector<ConvWeights> convs;
  DenseWeights encoder_dense;
  int feature_dim = 0;
  int latent_dim = 0;
  int inventory_dim = 0;
  std::vector<DenseWeights> mlp;  // hidden layers (relu) then the output layer (relu = false)
  TrainingRecord training;
  std::uint32_t terrain_version = kTerrainVersion;
  std::optional<HeadWeights> head;  // absent: no performance head
};

// The FlatBuffer alone (file_identifier "RGM1"), weight vectors 16-byte aligned.
std::string model_payload(const GeneratorWeights& g);
// A complete .rgm file: the 16-byte container header (magic, version, length, CRC32) + payload.
std::string model_file_bytes(const GeneratorWeights& g);
// Wraps a payload in the container header (tests use it to re-seal an edited payload).
std::string seal_model_payload(const std::string& payload);

}  // namespace robogan
