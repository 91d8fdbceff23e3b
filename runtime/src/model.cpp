#include "robogan/runtime/model.hpp"

#include <flatbuffers/flatbuffers.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "robogan/runtime/arena_plan.hpp"
#include "robogan/design.hpp"
#include "robogan/model_format.hpp"
#include "robogan/module_limits.hpp"
#include "robogan/robogan_model_generated.h"
#include "robogan/terrain.hpp"

// Weight vectors are read in place as float arrays: FlatBuffers stores little-endian.
static_assert(FLATBUFFERS_LITTLEENDIAN, "the runtime reads weights in place and needs a little-endian target");

namespace robogan::runtime {

namespace fm = robogan::model;

namespace {

constexpr const char* kTypeNames[kModuleTypeCount] = {"none", "leg", "wheel", "legwheel"};

bool aligned16(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % kModelAlignment == 0; }

bool near(float value, double expected) { return std::fabs(static_cast<double>(value) - expected) <= 1e-6; }

bool all_finite(const float* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

bool width_ok(int v) { return v >= 1 && v <= kMaxLayerWidth; }

}  // namespace

Status Model::fail(Status s, const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::vsnprintf(detail_, sizeof detail_, format, args);
  va_end(args);
  loaded_ = false;
  return s;
}

Status Model::load(const std::uint8_t* file, std::size_t size) {
  *this = Model();
  if (file == nullptr) return fail(Status::kNullBuffer, "no buffer");
  // FlatBuffers' Verifier checks alignment relative to the buffer start only: check the base.
  if (!aligned16(file)) return fail(Status::kMisalignedBuffer, "buffer address mod 16 = %u",
                                    static_cast<unsigned>(reinterpret_cast<std::uintptr_t>(file) % kModelAlignment));
  if (size < kModelHeaderBytes) return fail(Status::kTruncated, "%zu bytes, shorter than the 16-byte header", size);
  if (!has_model_magic(file)) return fail(Status::kBadMagic, "its first bytes are not RGAN");
  const ModelHeader header = read_model_header(file);
  if (header.format_version != kModelFormatVersion)
    return fail(Status::kUnsupportedFormatVersion, "container format %u, this runtime reads %u", header.format_version,
                kModelFormatVersion);
  const std::size_t have = size - kModelHeaderBytes;
  if (have < header.payload_bytes)
    return fail(Status::kTruncated, "payload has %zu of %u bytes", have, header.payload_bytes);
  if (have > header.payload_bytes)
    return fail(Status::kLengthMismatch, "%zu bytes after the header, the header says %u", have, header.payload_bytes);
  if (size > kMaxModelBytes) return fail(Status::kModelTooLarge, "%zu bytes, at most %zu", size, kMaxModelBytes);
  const std::uint8_t* payload = file + kModelHeaderBytes;
  const std::uint32_t crc = robogan::crc32(payload, have);
  if (crc != header.crc32) return fail(Status::kCrcMismatch, "header says %08x, payload has %08x", header.crc32, crc);
  if (have < 8 || !fm::ModelBufferHasIdentifier(payload))
    return fail(Status::kWrongFileIdentifier, "its identifier is not %s", kModelFileIdentifier);
  flatbuffers::Verifier verifier(payload, have, kVerifierMaxDepth, kVerifierMaxTables);
  if (!fm::VerifyModelBuffer(verifier)) return fail(Status::kVerifierFailed, "structural check failed");
  root_ = fm::GetModel(payload);
  crc32_ = crc;
  file_bytes_ = size;
  const Status s = check_root();
  if (s != Status::kOk) {
    root_ = nullptr;
    return s;
  }
  loaded_ = true;
  return Status::kOk;
}

namespace {
// Validates one dense table into a view; `what` names it in the detail line.
template <typename Fail>
Status read_dense(const fm::Dense* d, const char* what, Status shape_error, DenseLayer* out, Fail&& fail) {
  if (d == nullptr) return fail(Status::kMissingField, "%s missing", what);
  if (!width_ok(d->in_features()) || !width_ok(d->out_features()))
    return fail(Status::kLayerTooLarge, "%s: %d -> %d features, each must be 1..%d", what, d->in_features(),
                d->out_features(), kMaxLayerWidth);
  const auto* w = d->weight();
  const auto* b = d->bias();
  if (w == nullptr || b == nullptr) return fail(Status::kMissingField, "%s: weight or bias missing", what);
  const std::size_t want_w = static_cast<std::size_t>(d->in_features()) * static_cast<std::size_t>(d->out_features());
  if (w->size() != want_w)
    return fail(shape_error, "%s: weight has %u values, expected %zu", what, w->size(), want_w);
  if (b->size() != static_cast<std::uint32_t>(d->out_features()))
    return fail(shape_error, "%s: bias has %u values, expected %d", what, b->size(), d->out_features());
  if (!aligned16(w->data()) || !aligned16(b->data())) return fail(Status::kMisalignedTensor, "%s", what);
  if (!all_finite(w->data(), w->size()) || !all_finite(b->data(), b->size()))
    return fail(Status::kNonFiniteWeight, "%s", what);
  *out = DenseLayer{d->in_features(), d->out_features(), d->relu(), w->data(), b->data()};
  return Status::kOk;
}

// Validates a terrain encoder: a chain of convolutions from the one-channel height map, then its
// dense layer over the flattened output; `prefix` names the part of the model in detail lines.
template <typename Fail>
Status read_trunk(const flatbuffers::Vector<flatbuffers::Offset<fm::Conv2d>>* convs, const fm::Dense* dense,
                  const char* prefix, int cells_y, int cells_x, ConvLayer* layers, int* count, DenseLayer* encoder,
                  Fail&& fail) {
  if (convs == nullptr || convs->size() == 0) return fail(Status::kMissingField, "%sconvs missing", prefix);
  if (convs->size() > kMaxConvLayers)
    return fail(Status::kTooManyLayers, "%s%u conv layers, at most %d", prefix, convs->size(), kMaxConvLayers);
  int channels = 1, h = cells_y, w = cells_x;
  for (flatbuffers::uoffset_t i = 0; i < convs->size(); ++i) {
    const fm::Conv2d* c = convs->Get(i);
    if (c == nullptr) return fail(Status::kMissingField, "%sconvs[%u] missing", prefix, i);
    if (!width_ok(c->in_channels()) || !width_ok(c->out_channels()))
      return fail(Status::kLayerTooLarge, "%sconvs[%u]: %d -> %d channels, each must be 1..%d", prefix, i, c->in_channels(),
                  c->out_channels(), kMaxLayerWidth);
    if (c->in_channels() != channels)
      return fail(Status::kBadConvShape, "%sconvs[%u]: %d input channels, the previous layer gives %d", prefix, i,
                  c->in_channels(), channels);
    if (c->kernel() < 1 || c->kernel() > kMaxKernel || c->kernel() % 2 == 0)
      return fail(Status::kBadConvShape, "%sconvs[%u]: kernel %d, must be odd 1..%d", prefix, i, c->kernel(), kMaxKernel);
    if (c->stride() < 1 || c->stride() > kMaxStride)
      return fail(Status::kBadConvShape, "%sconvs[%u]: stride %d, must be 1..%d", prefix, i, c->stride(), kMaxStride);
    const auto* wt = c->weight();
    const auto* b = c->bias();
    if (wt == nullptr || b == nullptr) return fail(Status::kMissingField, "%sconvs[%u]: weight or bias missing", prefix, i);
    const std::size_t want = static_cast<std::size_t>(c->out_channels()) * static_cast<std::size_t>(c->in_channels()) *
                             static_cast<std::size_t>(c->kernel() * c->kernel());
    if (wt->size() != want) return fail(Status::kBadConvShape, "%sconvs[%u]: weight has %u values, expected %zu", prefix, i, wt->size(), want);
    if (b->size() != static_cast<std::uint32_t>(c->out_channels()))
      return fail(Status::kBadConvShape, "%sconvs[%u]: bias has %u values, expected %d", prefix, i, b->size(), c->out_channels());
    if (!aligned16(wt->data()) || !aligned16(b->data())) return fail(Status::kMisalignedTensor, "%sconvs[%u]", prefix, i);
    if (!all_finite(wt->data(), wt->size()) || !all_finite(b->data(), b->size()))
      return fail(Status::kNonFiniteWeight, "%sconvs[%u]", prefix, i);
    ConvLayer& layer = layers[i];
    layer = ConvLayer{c->in_channels(), c->out_channels(), c->kernel(), c->stride(), c->relu(), h, w,
                      (h - 1) / c->stride() + 1, (w - 1) / c->stride() + 1, wt->data(), b->data()};
    // "same" padding k/2 gives ceil(in / stride) outputs for odd k.
    channels = layer.out_channels;
    h = layer.out_h;
    w = layer.out_w;
    if (static_cast<long long>(channels) * h * w > kMaxLayerWidth * 64LL)
      return fail(Status::kLayerTooLarge, "%sconvs[%u]: output %d x %d x %d", prefix, i, channels, h, w);
  }
  *count = static_cast<int>(convs->size());

  char what[48];
  std::snprintf(what, sizeof what, "%sencoder_dense", prefix);
  const Status s = read_dense(dense, what, Status::kBadEncoderShape, encoder, fail);
  if (s != Status::kOk) return s;
  const int flat = channels * h * w;
  if (encoder->in_features != flat)
    return fail(Status::kBadEncoderShape, "%s: %d inputs, the conv trunk gives %d x %d x %d = %d", what,
                encoder->in_features, channels, h, w, flat);
  return Status::kOk;
}
}  // namespace

Status Model::check_root() {
  const fm::Model& m = *root_;
  auto f = [this](Status s, const char* format, auto... args) { return fail(s, format, args...); };

  schema_version_ = m.schema_version();
  if (schema_version_ == 0) return fail(Status::kMissingField, "schema_version missing");
  if (schema_version_ > kModelSchemaVersion)
    return fail(Status::kNewerSchemaVersion, "schema version %u, this runtime reads up to %u", schema_version_,
                kModelSchemaVersion);

  // Models made before the field existed were trained on version 1.
  const std::uint32_t terrain_version = m.terrain_version() == 0 ? 1u : m.terrain_version();
  if (terrain_version != static_cast<std::uint32_t>(kTerrainVersion))
    return fail(Status::kTerrainVersionMismatch, "trained on terrain version %u, this build's terrains are version %d",
                terrain_version, kTerrainVersion);

  const auto* types = m.module_types();
  if (types == nullptr) return fail(Status::kMissingField, "module_types missing");
  if (types->size() != kModuleTypeCount)
    return fail(Status::kBadModuleTypes, "%u module types, expected %d", types->size(), kModuleTypeCount);
  for (int t = 0; t < kModuleTypeCount; ++t) {
    const auto* name = types->Get(static_cast<flatbuffers::uoffset_t>(t));
    if (name == nullptr || std::strcmp(name->c_str(), kTypeNames[t]) != 0 || name->size() != std::strlen(kTypeNames[t]))
      return fail(Status::kBadModuleTypes, "module_types[%d] is not \"%s\"", t, kTypeNames[t]);
  }
  if (m.port_count() != kPortCount) return fail(Status::kBadPortCount, "port_count %d", m.port_count());

  const auto* hm = m.height_map();
  if (hm == nullptr) return fail(Status::kMissingField, "height_map missing");
  using G = HeightMapGeometry;
  if (hm->cells_x() != G::kCellsX || hm->cells_y() != G::kCellsY || !near(hm->cell_m(), G::kCell_m) ||
      !near(hm->x_min_m(), G::kXMin_m) || !near(hm->y_min_m(), G::kYMin_m))
    return fail(Status::kHeightMapMismatch, "model: %d x %d cells of %g m from (%g, %g) m", hm->cells_x(), hm->cells_y(),
                static_cast<double>(hm->cell_m()), static_cast<double>(hm->x_min_m()),
                static_cast<double>(hm->y_min_m()));
  if (!std::isfinite(hm->input_scale_per_m()) || hm->input_scale_per_m() == 0.0f)
    return fail(Status::kHeightMapMismatch, "input_scale_per_m %g", static_cast<double>(hm->input_scale_per_m()));
  cells_x_ = hm->cells_x();
  cells_y_ = hm->cells_y();
  input_scale_per_m_ = hm->input_scale_per_m();

  Status s = read_trunk(m.convs(), m.encoder_dense(), "", cells_y_, cells_x_, convs_, &conv_count_, &encoder_, f);
  if (s != Status::kOk) return s;
  feature_dim_ = m.feature_dim();
  latent_dim_ = m.latent_dim();
  if (encoder_.out_features != feature_dim_)
    return fail(Status::kBadEncoderShape, "encoder_dense: %d outputs, feature_dim is %d", encoder_.out_features, feature_dim_);
  if (!width_ok(latent_dim_)) return fail(Status::kLayerTooLarge, "latent_dim %d, must be 1..%d", latent_dim_, kMaxLayerWidth);
  inventory_dim_ = m.inventory_dim();
  if (inventory_dim_ != 0 && (inventory_dim_ != kInventoryInputs || schema_version_ < 2))
    return fail(Status::kBadInventoryDim, "inventory_dim %d (schema version %u), expected 0 or %d from version 2",
                inventory_dim_, schema_version_, kInventoryInputs);

  const auto* mlp = m.mlp();
  if (mlp == nullptr || mlp->size() == 0) return fail(Status::kMissingField, "mlp missing");
  if (mlp->size() > kMaxMlpLayers) return fail(Status::kTooManyLayers, "%u mlp layers, at most %d", mlp->size(), kMaxMlpLayers);
  int width = feature_dim_ + inventory_dim_ + latent_dim_;
  for (flatbuffers::uoffset_t i = 0; i < mlp->size(); ++i) {
    char what[16];
    std::snprintf(what, sizeof what, "mlp[%u]", i);
    s = read_dense(mlp->Get(i), what, Status::kBadMlpShape, &mlp_[i], f);
    if (s != Status::kOk) return s;
    if (mlp_[i].in_features != width)
      return fail(Status::kBadMlpShape, "mlp[%u]: %d inputs, %s gives %d", i, mlp_[i].in_features,
                  i == 0 ? "[feature, inventory, latent]" : "the previous layer", width);
    width = mlp_[i].out_features;
  }
  mlp_count_ = static_cast<int>(mlp->size());
  const DenseLayer& last = mlp_[mlp_count_ - 1];
  if (last.out_features != kPortCount * kModuleTypeCount || last.relu)
    return fail(Status::kBadOutputLayer, "mlp[%d]: %d outputs%s, expected %d logits without ReLU", mlp_count_ - 1,
                last.out_features, last.relu ? " with ReLU" : "", kPortCount * kModuleTypeCount);
  s = check_head();
  if (s != Status::kOk) return s;
  const std::size_t arena = plan_arena(*this, 1).total_bytes;
  if (arena > kMaxArenaBytes)
    return fail(Status::kLayerTooLarge, "needs %zu arena bytes for one sample, at most %zu", arena, kMaxArenaBytes);
  return Status::kOk;
}

// The performance head (schema version 3): its own trunk, then exactly a hidden layer with ReLU
// over [feature, one-hot design] and one output without: the sampler's design enumeration sums
// the hidden layer's port columns and needs nothing else.
Status Model::check_head() {
  const fm::PerformanceHead* head = root_->performance_head();
  if (head == nullptr) return Status::kOk;
  auto f = [this](Status s, const char* format, auto... args) { return fail(s, format, args...); };
  if (schema_version_ < 3)
    return fail(Status::kBadHeadShape, "performance_head in a schema version %u model, expected from version 3", schema_version_);
  Status s = read_trunk(head->convs(), head->encoder_dense(), "performance_head.", cells_y_, cells_x_, head_convs_,
                        &head_conv_count_, &head_encoder_, f);
  if (s != Status::kOk) return s;
  const auto* layers = head->layers();
  if (layers == nullptr || layers->size() != 2)
    return fail(Status::kBadHeadShape, "performance_head.layers: %u layers, expected a hidden layer and an output",
                layers == nullptr ? 0u : layers->size());
  s = read_dense(layers->Get(0), "performance_head.layers[0]", Status::kBadHeadShape, &head_hidden_, f);
  if (s != Status::kOk) return s;
  s = read_dense(layers->Get(1), "performance_head.layers[1]", Status::kBadHeadShape, &head_output_, f);
  if (s != Status::kOk) return s;
  const int features = head_encoder_.out_features;
  if (head_hidden_.in_features != features + kPortCount * kModuleTypeCount || !head_hidden_.relu)
    return fail(Status::kBadHeadShape, "performance_head.layers[0]: %d inputs%s, expected %d + %d with ReLU",
                head_hidden_.in_features, head_hidden_.relu ? "" : " without ReLU", features, kPortCount * kModuleTypeCount);
  if (head_output_.in_features != head_hidden_.out_features || head_output_.out_features != 1 || head_output_.relu)
    return fail(Status::kBadHeadShape, "performance_head.layers[1]: %d -> %d%s, expected %d -> 1 without ReLU",
                head_output_.in_features, head_output_.out_features, head_output_.relu ? " with ReLU" : "",
                head_hidden_.out_features);
  head_prior_weight_m_ = head->prior_weight_m();
  if (!std::isfinite(head_prior_weight_m_) || head_prior_weight_m_ < 0.0f)
    return fail(Status::kBadHeadShape, "performance_head.prior_weight_m %g, expected a finite value >= 0",
                static_cast<double>(head_prior_weight_m_));
  has_head_ = true;
  return Status::kOk;
}

std::size_t Model::parameter_count() const {
  auto dense = [](const DenseLayer& d) { return static_cast<std::size_t>(d.out_features) * static_cast<std::size_t>(d.in_features + 1); };
  auto trunk = [&](const ConvLayer* convs, int count, const DenseLayer& encoder) {
    std::size_t n = dense(encoder);
    for (int i = 0; i < count; ++i)
      n += static_cast<std::size_t>(convs[i].out_channels) * static_cast<std::size_t>(convs[i].in_channels * convs[i].kernel * convs[i].kernel + 1);
    return n;
  };
  std::size_t n = trunk(convs_, conv_count_, encoder_);
  for (int i = 0; i < mlp_count_; ++i) n += dense(mlp_[i]);
  if (has_head_) n += trunk(head_convs_, head_conv_count_, head_encoder_) + dense(head_hidden_) + dense(head_output_);
  return n;
}

std::size_t Model::arena_bytes(int max_samples) const {
  if (!loaded_ || max_samples < 1) return 0;
  return plan_arena(*this, max_samples).total_bytes;
}

}  // namespace robogan::runtime
