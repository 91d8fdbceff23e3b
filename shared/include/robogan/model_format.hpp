// The container around a robogan model file (.rgm): a 16-byte little-endian header, then the
// FlatBuffer of shared/schema/robogan_model.fbs. The header exists because the FlatBuffers
// Verifier is structural only (a flipped bit inside weights still verifies): the
// CRC32 over the payload catches corruption and a half-flashed file, the length a truncation.
//
//   offset 0  magic "RGAN"
//          4  container format version (uint32)
//          8  payload length in bytes (uint32)
//         12  CRC32 (IEEE 802.3, as zlib) of the payload (uint32)
//         16  FlatBuffer payload, file_identifier "RGM1" at payload bytes 4..7
//
// The payload starts 16 bytes into the file, so a 16-byte-aligned file buffer keeps the
// 16-byte alignment of the weight vectors. Header-only and allocation-free: the runtime uses it.
// C++17.
#pragma once

#include <cstddef>
#include <cstdint>

namespace robogan {

inline constexpr char kModelMagic[4] = {'R', 'G', 'A', 'N'};
inline constexpr std::uint32_t kModelFormatVersion = 1;
// Version of the schema's meaning, stored in Model.schema_version. A runtime loads models with
// a version up to its own and refuses newer ones. Version 2: the inventory-conditioned
// generator (Model.inventory_dim). Version 3: the performance head (Model.performance_head).
// Version 1 and 2 models load and answer as before.
inline constexpr std::uint32_t kModelSchemaVersion = 3;
inline constexpr std::size_t kModelHeaderBytes = 16;
inline constexpr std::size_t kModelAlignment = 16;
inline constexpr char kModelFileIdentifier[] = "RGM1";

namespace detail {
struct Crc32Table {
  std::uint32_t entry[256];
  constexpr Crc32Table() : entry() {
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      entry[i] = c;
    }
  }
};
inline constexpr Crc32Table kCrc32Table{};
}  // namespace detail

// CRC32 as zlib's crc32(0, data, size); `crc` continues a previous call.
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0) {
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = detail::kCrc32Table.entry[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

inline std::uint32_t read_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

inline void write_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

struct ModelHeader {
  std::uint32_t format_version = kModelFormatVersion;
  std::uint32_t payload_bytes = 0;
  std::uint32_t crc32 = 0;
};

// The 16 bytes every robogan file starts with, into out[0..16): its magic, format version,
// payload size and the payload's CRC-32 (models here; the trainer's policy files and
// policy-training checkpoints with their own magic and version).
inline void write_file_header(std::uint8_t* out, const char (&magic)[4], std::uint32_t version, const std::uint8_t* payload,
                              std::uint32_t payload_bytes) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<std::uint8_t>(magic[i]);
  write_le32(out + 4, version);
  write_le32(out + 8, payload_bytes);
  write_le32(out + 12, crc32(payload, payload_bytes));
}
inline constexpr std::size_t kFileHeaderBytes = 16;

// A model file's header for `payload`.
inline void write_model_header(std::uint8_t* out, const std::uint8_t* payload, std::uint32_t payload_bytes) {
  write_file_header(out, kModelMagic, kModelFormatVersion, payload, payload_bytes);
}

// Reads the header fields; does not check them (the runtime's loader does, with a status each).
inline ModelHeader read_model_header(const std::uint8_t* in) {
  return ModelHeader{read_le32(in + 4), read_le32(in + 8), read_le32(in + 12)};
}

inline bool has_model_magic(const std::uint8_t* in) {
  for (int i = 0; i < 4; ++i)
    if (in[i] != static_cast<std::uint8_t>(kModelMagic[i])) return false;
  return true;
}

}  // namespace robogan
