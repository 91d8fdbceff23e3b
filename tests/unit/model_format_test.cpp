#include "robogan/model_format.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "robogan/robogan_model_generated.h"

namespace robogan {
namespace {

TEST(ModelFormat, Crc32MatchesTheIeeeCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
  // Continuing a CRC over a split buffer gives the same value as one call.
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text);
  EXPECT_EQ(crc32(bytes + 4, 5, crc32(bytes, 4)), 0xCBF43926u);
}

TEST(ModelFormat, HeaderRoundTrips) {
  const std::uint8_t payload[5] = {1, 2, 3, 4, 5};
  std::uint8_t header[kModelHeaderBytes];
  write_model_header(header, payload, 5);
  EXPECT_TRUE(has_model_magic(header));
  const ModelHeader h = read_model_header(header);
  EXPECT_EQ(h.format_version, kModelFormatVersion);
  EXPECT_EQ(h.payload_bytes, 5u);
  EXPECT_EQ(h.crc32, crc32(payload, 5));
  header[0] = 'X';
  EXPECT_FALSE(has_model_magic(header));
}

TEST(ModelFormat, SchemaIdentifierIsTheDocumentedOne) {
  EXPECT_STREQ(model::ModelIdentifier(), kModelFileIdentifier);
}

}  // namespace
}  // namespace robogan
