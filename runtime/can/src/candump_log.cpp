#include "robogan/can/candump_log.hpp"

#include <cstdio>
#include <cstring>

namespace robogan::can {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
// Interface names are printable (Linux allows no '/', ':' or whitespace; we also refuse control
// bytes and NUL, which would cut the name short when the record is written back).
bool is_name_char(char c) { return c > ' ' && c != '\x7f' && c != '/' && c != ':'; }

constexpr std::uint32_t kErrFlag = 0x20000000;

}  // namespace

const char* to_string(LogParseStatus s) {
  switch (s) {
    case LogParseStatus::kOk: return "ok";
    case LogParseStatus::kBlank: return "blank line";
    case LogParseStatus::kBadTimestamp: return "expected a timestamp \"(seconds.microseconds)\"";
    case LogParseStatus::kBadInterface: return "expected an interface name of 1-15 characters";
    case LogParseStatus::kBadIdentifier: return "expected a CAN identifier of 3 or 8 hex digits";
    case LogParseStatus::kBadData: return "expected hex data bytes after '#'";
  }
  return "?";
}

LogParseStatus parse_candump_line(const char* s, std::size_t len, LogRecord* out) {
  std::size_t i = 0;
  while (i < len && is_space(s[i])) ++i;
  if (i == len) return LogParseStatus::kBlank;
  LogRecord rec;
  // (seconds.fraction)
  if (s[i] != '(') return LogParseStatus::kBadTimestamp;
  ++i;
  std::int64_t seconds = 0;
  int digits = 0;
  while (i < len && s[i] >= '0' && s[i] <= '9') {
    if (++digits > 12) return LogParseStatus::kBadTimestamp;
    seconds = seconds * 10 + (s[i++] - '0');
  }
  if (digits == 0 || i >= len || s[i] != '.') return LogParseStatus::kBadTimestamp;
  ++i;
  std::int64_t micros = 0;
  int frac = 0;
  while (i < len && s[i] >= '0' && s[i] <= '9') {
    if (frac < 6) micros = micros * 10 + (s[i] - '0');
    ++frac;
    ++i;
  }
  if (frac == 0 || frac > 9 || i >= len || s[i] != ')') return LogParseStatus::kBadTimestamp;
  for (int k = frac; k < 6; ++k) micros *= 10;
  ++i;
  rec.time_us = seconds * 1000000 + micros;
  // interface
  if (i >= len || !is_space(s[i])) return LogParseStatus::kBadInterface;
  while (i < len && is_space(s[i])) ++i;
  std::size_t name_len = 0;
  while (i < len && !is_space(s[i])) {
    if (name_len == kInterfaceNameMax || !is_name_char(s[i])) return LogParseStatus::kBadInterface;
    rec.iface[name_len++] = s[i++];
  }
  if (name_len == 0) return LogParseStatus::kBadInterface;
  while (i < len && is_space(s[i])) ++i;
  // identifier
  std::uint32_t id = 0;
  int id_digits = 0;
  while (i < len && hex_value(s[i]) >= 0) {
    if (++id_digits > 8) return LogParseStatus::kBadIdentifier;
    id = (id << 4) | static_cast<std::uint32_t>(hex_value(s[i++]));
  }
  if ((id_digits != 3 && id_digits != 8) || i >= len || s[i] != '#') return LogParseStatus::kBadIdentifier;
  ++i;
  Frame& f = rec.frame;
  if (id_digits == 3) {
    if (id > 0x7FF) return LogParseStatus::kBadIdentifier;
  } else if (id & kErrFlag) {
    f.error = true;
    id &= ~kErrFlag;
    if (id > 0x1FFFFFFF) return LogParseStatus::kBadIdentifier;
  } else {
    if (id > 0x1FFFFFFF) return LogParseStatus::kBadIdentifier;
    f.extended = true;
  }
  f.id = id;
  std::size_t max_bytes = 8;
  if (i < len && s[i] == '#') {  // CAN FD: one flags digit, then up to 64 bytes
    ++i;
    if (i >= len || hex_value(s[i]) < 0) return LogParseStatus::kBadData;
    ++i;
    f.fd = true;
    max_bytes = 64;
  } else if (i < len && s[i] == 'R') {
    ++i;
    f.remote = true;
    if (i < len && s[i] >= '0' && s[i] <= '8') f.len = static_cast<std::uint8_t>(s[i++] - '0');
    max_bytes = 0;
  }
  std::size_t n = 0;
  while (i < len && !is_space(s[i])) {
    if (s[i] == '.') {
      ++i;
      continue;
    }
    if (i + 1 >= len || hex_value(s[i]) < 0 || hex_value(s[i + 1]) < 0 || n == max_bytes) return LogParseStatus::kBadData;
    const auto byte = static_cast<std::uint8_t>((hex_value(s[i]) << 4) | hex_value(s[i + 1]));
    if (n < f.data.size()) f.data[n] = byte;
    ++n;
    i += 2;
  }
  if (!f.remote) f.len = static_cast<std::uint8_t>(n);
  while (i < len && is_space(s[i])) ++i;
  // An optional direction flag, T (sent) or R (received), as newer candump and python-can write.
  if (i < len && (s[i] == 'T' || s[i] == 'R') && (i + 1 == len || is_space(s[i + 1]))) {
    ++i;
    while (i < len && is_space(s[i])) ++i;
  }
  if (i != len) return LogParseStatus::kBadData;
  *out = rec;
  return LogParseStatus::kOk;
}

std::size_t format_candump_line(const LogRecord& r, char* buf, std::size_t cap) {
  const Frame& f = r.frame;
  const long long sec = static_cast<long long>(r.time_us / 1000000);
  const long long usec = static_cast<long long>(r.time_us % 1000000);
  int n;
  if (f.error)
    n = std::snprintf(buf, cap, "(%lld.%06lld) %s %08X#", sec, usec, r.iface, static_cast<unsigned>(f.id | kErrFlag));
  else if (f.extended)
    n = std::snprintf(buf, cap, "(%lld.%06lld) %s %08X#", sec, usec, r.iface, static_cast<unsigned>(f.id));
  else
    n = std::snprintf(buf, cap, "(%lld.%06lld) %s %03X#", sec, usec, r.iface, static_cast<unsigned>(f.id));
  if (n < 0 || static_cast<std::size_t>(n) >= cap) return 0;
  std::size_t pos = static_cast<std::size_t>(n);
  auto put = [&](const char* text) {
    const std::size_t k = std::strlen(text);
    if (pos + k >= cap) return false;
    std::memcpy(buf + pos, text, k + 1);
    pos += k;
    return true;
  };
  if (f.remote) {
    char t[4] = {'R', static_cast<char>('0' + (f.len > 8 ? 8 : f.len)), 0, 0};
    return put(f.len ? t : "R") ? pos : 0;
  }
  if (f.fd && !put("#0")) return 0;
  const std::size_t bytes = f.len < f.data.size() ? f.len : f.data.size();
  for (std::size_t k = 0; k < bytes; ++k) {
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02X", f.data[k]);
    if (!put(hex)) return 0;
  }
  return pos;
}

}  // namespace robogan::can
