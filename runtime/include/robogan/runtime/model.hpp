// A loaded robogan model: the checked view of a .rgm file held in the caller's buffer (flash,
// mmap or a start-up read). Loading copies nothing and allocates nothing: the layer views point
// at the FlatBuffer's weight vectors, so the buffer must outlive the Model.
//
// load() checks, each failure its own Status (status.hpp): base alignment (16), header length,
// magic, container version, CRC32, file_identifier, the FlatBuffers Verifier with tight limits,
// the schema version (newer refused), and every tensor shape against the architecture.
// C++17, built without exceptions and RTTI.
#pragma once

#include <cstddef>
#include <cstdint>

#include "robogan/runtime/status.hpp"

namespace robogan::model {
struct Model;
}

namespace robogan::runtime {

inline constexpr int kMaxConvLayers = 8;
inline constexpr int kMaxMlpLayers = 8;
// Widest layer (channels, features, latent values) the loader accepts: bounds the arena.
inline constexpr int kMaxLayerWidth = 4096;
inline constexpr int kMaxKernel = 9;
inline constexpr int kMaxStride = 8;
inline constexpr std::size_t kMaxModelBytes = std::size_t{64} << 20;
// Largest arena (for one latent sample) a model may need: bounds what a hostile file can ask for.
inline constexpr std::size_t kMaxArenaBytes = std::size_t{64} << 20;
// Verifier limits: the default architecture has 16 tables at depth 3.
inline constexpr unsigned kVerifierMaxDepth = 8;
inline constexpr unsigned kVerifierMaxTables = 64;

// k x k "same" convolution over a [in_channels][in_h][in_w] map, weight [out][in][k][k].
struct ConvLayer {
  int in_channels = 0, out_channels = 0, kernel = 0, stride = 0;
  bool relu = false;
  int in_h = 0, in_w = 0, out_h = 0, out_w = 0;
  const float* weight = nullptr;
  const float* bias = nullptr;
};

// y = W x + b (then ReLU), weight [out][in].
struct DenseLayer {
  int in_features = 0, out_features = 0;
  bool relu = false;
  const float* weight = nullptr;
  const float* bias = nullptr;
};

class Model {
 public:
  // `file` is a whole .rgm file (header + FlatBuffer), 16-byte aligned, kept alive by the caller.
  Status load(const std::uint8_t* file, std::size_t size);
  bool loaded() const { return loaded_; }
  // After a failed load: which field or layer, e.g. "mlp[2]: weight has 4095 values, expected 4096".
  const char* detail() const { return detail_; }

  std::uint32_t schema_version() const { return schema_version_; }
  std::uint32_t crc32() const { return crc32_; }
  std::size_t file_bytes() const { return file_bytes_; }
  // The verified FlatBuffer, for metadata (training record) the runtime itself does not use.
  const robogan::model::Model* flatbuffer() const { return root_; }

  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }
  float input_scale_per_m() const { return input_scale_per_m_; }
  int conv_count() const { return conv_count_; }
  const ConvLayer& conv(int i) const { return convs_[i]; }
  const DenseLayer& encoder() const { return encoder_; }
  int feature_dim() const { return feature_dim_; }
  int latent_dim() const { return latent_dim_; }
  // 0 for the paper's generator; kInventoryInputs for one conditioned on the module limits.
  int inventory_dim() const { return inventory_dim_; }
  int mlp_count() const { return mlp_count_; }
  const DenseLayer& mlp(int i) const { return mlp_[i]; }
  std::size_t parameter_count() const;

  // The performance head (schema version 3; absent in older models): predicted J, m, of a design.
  bool has_head() const { return has_head_; }
  int head_conv_count() const { return head_conv_count_; }
  const ConvLayer& head_conv(int i) const { return head_convs_[i]; }
  const DenseLayer& head_encoder() const { return head_encoder_; }
  const DenseLayer& head_hidden() const { return head_hidden_; }  // over [feature, one-hot design], ReLU
  const DenseLayer& head_output() const { return head_output_; }  // one output, J in metres
  // Ranking score: predicted J + this x sum_p log of the generator's mean P(port p's module).
  float head_prior_weight_m() const { return head_prior_weight_m_; }

  // Arena bytes a Sampler needs for up to max_samples latent samples per query (TFLM style:
  // the caller asks, then hands over one aligned buffer of that size).
  std::size_t arena_bytes(int max_samples) const;

 private:
  Status fail(Status s, const char* format, ...) __attribute__((format(printf, 3, 4)));
  Status check_root();
  Status check_head();

  bool loaded_ = false;
  char detail_[160] = {};
  const robogan::model::Model* root_ = nullptr;
  std::uint32_t schema_version_ = 0;
  std::uint32_t crc32_ = 0;
  std::size_t file_bytes_ = 0;
  int cells_x_ = 0, cells_y_ = 0;
  float input_scale_per_m_ = 0;
  int conv_count_ = 0;
  ConvLayer convs_[kMaxConvLayers];
  DenseLayer encoder_;
  int feature_dim_ = 0, latent_dim_ = 0, inventory_dim_ = 0;
  int mlp_count_ = 0;
  DenseLayer mlp_[kMaxMlpLayers];
  bool has_head_ = false;
  int head_conv_count_ = 0;
  ConvLayer head_convs_[kMaxConvLayers];
  DenseLayer head_encoder_, head_hidden_, head_output_;
  float head_prior_weight_m_ = 0.0f;
};

}  // namespace robogan::runtime
