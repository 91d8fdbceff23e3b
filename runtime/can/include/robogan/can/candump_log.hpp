// candump -L log lines, as can-utils writes them:  (1700000000.123456) can0 123#DEADBEEF
// 3 hex digits = standard id, 8 = extended (with CAN_ERR_FLAG 0x20000000: an error frame),
// ID#R remote request, ID##F... CAN FD. C++17, allocation-free, no exceptions or RTTI.
#pragma once

#include <cstddef>
#include <cstdint>

#include "robogan/can/frame.hpp"

namespace robogan::can {

inline constexpr std::size_t kInterfaceNameMax = 15;  // IFNAMSIZ - 1
// The largest log a field computer reads (`robogan inventory --replay`, `design --inventory-log`):
// half a day of a busy bus. robogan-kit --log writes no larger one.
inline constexpr std::uint64_t kMaxLogBytes = std::uint64_t{256} << 20;

struct LogRecord {
  TimeUs time_us = 0;
  char iface[kInterfaceNameMax + 1] = {};
  Frame frame;
};

enum class LogParseStatus : std::uint8_t {
  kOk,
  kBlank,          // empty or whitespace-only line: skip it
  kBadTimestamp,   // not "(seconds.fraction)"
  kBadInterface,   // missing or longer than 15 characters
  kBadIdentifier,  // not 3 or 8 hex digits, or beyond 29 bits
  kBadData,        // odd or non-hex digits, more than 8 bytes (64 for FD), or text after the frame
};
const char* to_string(LogParseStatus s);

LogParseStatus parse_candump_line(const char* line, std::size_t len, LogRecord* out);

// Writes a record as a candump -L line (no newline) into buf; returns its length, or 0 when cap is too small.
std::size_t format_candump_line(const LogRecord& record, char* buf, std::size_t cap);

}  // namespace robogan::can
