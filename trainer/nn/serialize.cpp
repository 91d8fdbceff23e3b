#include "nn/serialize.hpp"

#include <cstring>

#include "robogan/model_format.hpp"

namespace robogan::nn {

void ByteWriter::u32(std::uint32_t v) {
  char b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<char>(v >> (8 * i));
  buf_.append(b, 4);
}
void ByteWriter::u64(std::uint64_t v) {
  u32(static_cast<std::uint32_t>(v));
  u32(static_cast<std::uint32_t>(v >> 32));
}
void ByteWriter::f64(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}
void ByteWriter::str(std::string_view s) {
  u64(s.size());
  buf_.append(s);
}
void ByteWriter::mat(const Mat& m) {
  u64(static_cast<std::uint64_t>(m.rows()));
  u64(static_cast<std::uint64_t>(m.cols()));
  for (Eigen::Index i = 0; i < m.size(); ++i) f64(m.data()[i]);
}

const char* ByteReader::take(std::size_t n) {
  if (n > buf_.size() - pos_) throw SerializeError("truncated");
  const char* p = buf_.data() + pos_;
  pos_ += n;
  return p;
}
std::uint32_t ByteReader::u32() { return read_le32(reinterpret_cast<const std::uint8_t*>(take(4))); }
std::uint64_t ByteReader::u64() {
  const std::uint64_t lo = u32();
  return lo | static_cast<std::uint64_t>(u32()) << 32;
}
double ByteReader::f64() {
  const std::uint64_t bits = u64();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
std::string ByteReader::str() {
  const std::uint64_t n = u64();
  if (n > buf_.size() - pos_) throw SerializeError("truncated");
  return std::string(take(static_cast<std::size_t>(n)), static_cast<std::size_t>(n));
}
void ByteReader::mat_into(Mat& into, std::string_view what) {
  const std::uint64_t rows = u64(), cols = u64();
  if (rows != static_cast<std::uint64_t>(into.rows()) || cols != static_cast<std::uint64_t>(into.cols()))
    throw SerializeError(std::string(what) + " has shape " + std::to_string(rows) + "x" + std::to_string(cols) +
                         ", expected " + std::to_string(into.rows()) + "x" + std::to_string(into.cols()));
  for (Eigen::Index i = 0; i < into.size(); ++i) into.data()[i] = f64();
}

std::string wrap_container(std::string_view magic4, std::uint32_t version, std::string_view payload) {
  ByteWriter w;
  std::string out(magic4.substr(0, 4));
  w.u32(version);
  w.u64(payload.size());
  w.u32(crc32(reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size()));
  out += w.bytes();
  out += payload;
  return out;
}

std::string_view unwrap_container(std::string_view bytes, std::string_view magic4, std::uint32_t max_version,
                                  std::uint32_t* version) {
  constexpr std::size_t kHeader = 4 + 4 + 8 + 4;
  if (bytes.size() < kHeader) throw SerializeError("truncated (" + std::to_string(bytes.size()) + " bytes)");
  if (bytes.substr(0, 4) != magic4.substr(0, 4)) throw SerializeError("not a robogan file of this kind (bad magic)");
  ByteReader r(bytes.substr(4, kHeader - 4));
  const std::uint32_t v = r.u32();
  const std::uint64_t n = r.u64();
  const std::uint32_t crc = r.u32();
  if (v == 0 || v > max_version) throw SerializeError("format version " + std::to_string(v) + " is not supported");
  if (n != bytes.size() - kHeader)
    throw SerializeError("truncated: header says " + std::to_string(n) + " payload bytes, file has " +
                         std::to_string(bytes.size() - kHeader));
  const std::string_view payload = bytes.substr(kHeader);
  if (crc32(reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size()) != crc)
    throw SerializeError("corrupted (CRC mismatch)");
  if (version) *version = v;
  return payload;
}

}  // namespace robogan::nn
