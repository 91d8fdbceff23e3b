#include "robogan/model_writer.hpp"

#include <flatbuffers/flatbuffers.h>

#include "robogan/robogan_model_generated.h"

namespace robogan {

namespace fm = robogan::model;

std::string model_payload(const GeneratorWeights& g) {
  flatbuffers::FlatBufferBuilder fbb(1 << 16);
  // The Create...Direct helpers call ForceVectorAlignment for the force_align: 16 weight
  // vectors; a plain CreateVector would leave them 8 bytes off (measured with FlatBuffers 2.0.8).
  auto conv_list = [&fbb](const std::vector<ConvWeights>& in) {
    std::vector<flatbuffers::Offset<fm::Conv2d>> out;
    for (const ConvWeights& c : in)
      out.push_back(fm::CreateConv2dDirect(fbb, c.in_channels, c.out_channels, c.kernel, c.stride, c.relu, &c.weight, &c.bias));
    return out;
  };
  const auto convs = conv_list(g.convs);
  auto dense = [&fbb](const DenseWeights& d) {
    return fm::CreateDenseDirect(fbb, d.in_features, d.out_features, d.relu, &d.weight, &d.bias);
  };
  const auto encoder = dense(g.encoder_dense);
  std::vector<flatbuffers::Offset<fm::Dense>> mlp;
  for (const DenseWeights& d : g.mlp) mlp.push_back(dense(d));
  flatbuffers::Offset<fm::PerformanceHead> head = 0;
  if (g.head) {
    const auto head_convs = conv_list(g.head->convs);
    const auto head_encoder = dense(g.head->encoder_dense);
    std::vector<flatbuffers::Offset<fm::Dense>> layers;
    for (const DenseWeights& d : g.head->layers) layers.push_back(dense(d));
    head = fm::CreatePerformanceHeadDirect(fbb, &head_convs, head_encoder, &layers, g.head->prior_weight_m);
  }
  std::vector<flatbuffers::Offset<flatbuffers::String>> types;
  for (const std::string& t : g.module_types) types.push_back(fbb.CreateString(t));
  const HeightMapInputSpec& h = g.height_map;
  const auto spec = fm::CreateHeightMapSpec(fbb, h.cells_x, h.cells_y, h.cell_m, h.x_min_m, h.y_min_m, h.input_scale_per_m);
  const TrainingRecord& t = g.training;
  const auto training = fm::CreateTrainingInfoDirect(fbb, t.seed, t.preset.c_str(), t.config_json.c_str(), t.iterations,
                                                     t.evaluations, t.cache_hits, t.wall_s, t.final_mean_j_m, t.crowding,
                                                     t.j_identity.c_str());
  const auto root = fm::CreateModelDirect(fbb, g.schema_version, &types, g.port_count, spec, &convs, encoder,
                                          g.feature_dim, g.latent_dim, &mlp, training, g.terrain_version,
                                          g.inventory_dim, head);
  fm::FinishModelBuffer(fbb, root);
  return std::string(reinterpret_cast<const char*>(fbb.GetBufferPointer()), fbb.GetSize());
}

std::string seal_model_payload(const std::string& payload) {
  std::string file(kModelHeaderBytes, '\0');
  write_model_header(reinterpret_cast<std::uint8_t*>(file.data()), reinterpret_cast<const std::uint8_t*>(payload.data()),
                     static_cast<std::uint32_t>(payload.size()));
  file += payload;
  return file;
}

std::string model_file_bytes(const GeneratorWeights& g) { return seal_model_payload(model_payload(g)); }

}  // namespace robogan
