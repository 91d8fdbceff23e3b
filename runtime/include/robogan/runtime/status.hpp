// Status codes of the field runtime: its core is built without exceptions, so every call that
// can fail returns one of these, and to_string() gives the line a person reads.
// C++17, no allocation.
#pragma once

#include <cstdint>

namespace robogan::runtime {

enum class Status : std::uint8_t {
  kOk = 0,
  // Model loading, in the order the loader checks.
  kNullBuffer,
  kMisalignedBuffer,        // buffer base not 16-byte aligned
  kTruncated,               // fewer bytes than the header (or the header's length) promises
  kBadMagic,                // not "RGAN"
  kUnsupportedFormatVersion,
  kLengthMismatch,          // more bytes than the header's payload length
  kModelTooLarge,
  kCrcMismatch,
  kWrongFileIdentifier,     // payload is not an "RGM1" FlatBuffer
  kVerifierFailed,          // FlatBuffers structural check (offsets, depth, table count)
  kNewerSchemaVersion,      // written for a newer runtime: refused
  kMissingField,
  kBadModuleTypes,          // not ["none", "leg", "wheel", "legwheel"]
  kBadPortCount,
  kHeightMapMismatch,       // spec differs from shared/terrain.hpp's HeightMapGeometry
  kBadConvShape,
  kBadEncoderShape,
  kBadMlpShape,
  kBadOutputLayer,          // last layer not port_count * module types logits without ReLU
  kTooManyLayers,
  kLayerTooLarge,
  kMisalignedTensor,        // a weight vector not 16-byte aligned
  kNonFiniteWeight,
  // Files.
  kFileOpenFailed,
  kFileReadFailed,
  kFileTooLarge,
  // Sampling.
  kModelNotLoaded,
  kArenaTooSmall,
  kArenaMisaligned,
  kBadSampleCount,
  kHeightMapSizeMismatch,
  kNonFiniteHeight,
  kTerrainNotEncoded,
  kBadLimits,
  kBadCount,
  // Model loading, checked after the structure (added later: codes keep their numbers).
  kTerrainVersionMismatch,  // trained on another terrain distribution than this build draws
  kBadInventoryDim,         // an inventory input other than none or the 3 module counts
  kBadHeadShape,            // a performance head other than trunk, hidden layer (ReLU), one output
  // Sampling (added later).
  kNoPerformanceHead,       // ranking by predicted J asked of a model without a head
  kBadHedge,                // hedged answers outside 0..kMaxHedge
};

// Identifier-like name, e.g. "crc_mismatch" (for --json and tests).
const char* status_name(Status s);
// One human line, e.g. "CRC32 mismatch: the file is corrupt or was only partly written".
const char* to_string(Status s);

}  // namespace robogan::runtime
