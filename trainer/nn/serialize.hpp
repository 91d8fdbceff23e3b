// Binary serialisation of parameters and training state, little-endian, for checkpoints.
// A reader throws SerializeError on truncation or a shape it did not expect, so a damaged
// checkpoint is refused with a message instead of loading garbage.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "nn/layers.hpp"

namespace robogan::nn {

struct SerializeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v);
  void str(std::string_view s);
  void mat(const Mat& m);
  const std::string& bytes() const { return buf_; }

 private:
  std::string buf_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : buf_(bytes) {}
  std::uint32_t u32();
  std::uint64_t u64();
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64();
  std::string str();
  // Reads a matrix and requires the shape of `into` (what the network was built with).
  void mat_into(Mat& into, std::string_view what);
  bool at_end() const { return pos_ == buf_.size(); }

 private:
  const char* take(std::size_t n);
  std::string_view buf_;
  std::size_t pos_ = 0;
};

// A checkpoint-style container: magic, version, payload length, CRC32, payload. Wrapping and
// unwrapping are separate from the file I/O so the error can name the file.
std::string wrap_container(std::string_view magic4, std::uint32_t version, std::string_view payload);
// Returns the payload; throws SerializeError("bad magic" / "truncated" / "CRC mismatch" / ...).
std::string_view unwrap_container(std::string_view bytes, std::string_view magic4, std::uint32_t max_version,
                                  std::uint32_t* version);

}  // namespace robogan::nn
