#include "robogan/runtime/status.hpp"

namespace robogan::runtime {

namespace {
struct StatusText {
  const char* name;
  const char* message;
};

StatusText text(Status s) {
  switch (s) {
    case Status::kOk: return {"ok", "ok"};
    case Status::kNullBuffer: return {"null_buffer", "no model bytes given"};
    case Status::kMisalignedBuffer: return {"misaligned_buffer", "model buffer is not 16-byte aligned"};
    case Status::kTruncated: return {"truncated", "model file is truncated"};
    case Status::kBadMagic: return {"bad_magic", "not a robogan model file"};
    case Status::kUnsupportedFormatVersion: return {"unsupported_format_version", "model container format version is not supported by this runtime"};
    case Status::kLengthMismatch: return {"length_mismatch", "model file is longer than its header says"};
    case Status::kModelTooLarge: return {"model_too_large", "model is larger than this runtime accepts"};
    case Status::kCrcMismatch: return {"crc_mismatch", "CRC32 mismatch: the model file is corrupt or was only partly written"};
    case Status::kWrongFileIdentifier: return {"wrong_file_identifier", "payload is not a robogan model FlatBuffer"};
    case Status::kVerifierFailed: return {"verifier_failed", "model FlatBuffer failed structural verification"};
    case Status::kNewerSchemaVersion: return {"newer_schema_version", "model was written for a newer schema version than this runtime reads"};
    case Status::kMissingField: return {"missing_field", "model lacks a required field"};
    case Status::kBadModuleTypes: return {"bad_module_types", "model module types are not none, leg, wheel, legwheel"};
    case Status::kBadPortCount: return {"bad_port_count", "model port count is not 6"};
    case Status::kHeightMapMismatch: return {"height_map_mismatch", "model height map spec differs from the 50 x 20 map of 0.2 m cells over x [-1, 9] m, y [-2, 2] m"};
    case Status::kBadConvShape: return {"bad_conv_shape", "model convolution layer has inconsistent shapes"};
    case Status::kBadEncoderShape: return {"bad_encoder_shape", "model encoder dense layer has inconsistent shapes"};
    case Status::kBadMlpShape: return {"bad_mlp_shape", "model generator layer has inconsistent shapes"};
    case Status::kBadOutputLayer: return {"bad_output_layer", "model output layer is not 6 x 4 logits without ReLU"};
    case Status::kTooManyLayers: return {"too_many_layers", "model has more layers than this runtime supports"};
    case Status::kLayerTooLarge: return {"layer_too_large", "model layer is wider than this runtime supports"};
    case Status::kMisalignedTensor: return {"misaligned_tensor", "model weight vector is not 16-byte aligned"};
    case Status::kNonFiniteWeight: return {"non_finite_weight", "model has a NaN or infinite weight"};
    case Status::kFileOpenFailed: return {"file_open_failed", "cannot open model file"};
    case Status::kFileReadFailed: return {"file_read_failed", "cannot read model file"};
    case Status::kFileTooLarge: return {"file_too_large", "model file is larger than the buffer for it"};
    case Status::kModelNotLoaded: return {"model_not_loaded", "no model loaded"};
    case Status::kArenaTooSmall: return {"arena_too_small", "arena is smaller than the model needs"};
    case Status::kArenaMisaligned: return {"arena_misaligned", "arena is not 16-byte aligned"};
    case Status::kBadSampleCount: return {"bad_sample_count", "latent sample count is out of range"};
    case Status::kHeightMapSizeMismatch: return {"height_map_size_mismatch", "height map has the wrong number of cells"};
    case Status::kNonFiniteHeight: return {"non_finite_height", "height map has a NaN or infinite height"};
    case Status::kTerrainNotEncoded: return {"terrain_not_encoded", "no terrain encoded before sampling"};
    case Status::kBadLimits: return {"bad_limits", "module limits must be counts from 0 to 6"};
    case Status::kBadCount: return {"bad_count", "design count must not be negative"};
    case Status::kTerrainVersionMismatch: return {"terrain_version_mismatch", "model was trained on another terrain version than this build's"};
    case Status::kBadInventoryDim: return {"bad_inventory_dim", "model's inventory input is neither absent nor the 3 module counts"};
    case Status::kBadHeadShape: return {"bad_head_shape", "model's performance head is not an encoder, a hidden layer and one output"};
    case Status::kNoPerformanceHead: return {"no_performance_head", "ranking by predicted J needs a model with a performance head"};
    case Status::kBadHedge: return {"bad_hedge", "hedged answers must be 0 to 3 (one per module type)"};
  }
  return {"unknown", "unknown status"};
}
}  // namespace

const char* status_name(Status s) { return text(s).name; }
const char* to_string(Status s) { return text(s).message; }

}  // namespace robogan::runtime
