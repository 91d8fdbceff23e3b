// A classic CAN 2.0 frame as the codec sees it, independent of SocketCAN (builds anywhere).
// C++17, allocation-free, no exceptions or RTTI.
#pragma once

#include <array>
#include <cstdint>

namespace robogan::can {

// Microseconds: since the Unix epoch in a candump -L log, on CLOCK_MONOTONIC from a live socket
// (socketcan.hpp). The tracker uses only differences, on one clock.
using TimeUs = std::int64_t;

struct Frame {
  std::uint32_t id = 0;     // 11-bit or 29-bit identifier without flag bits; error class bits for error frames
  std::uint8_t len = 0;     // payload bytes: 0..8 (classic), up to 64 for a CAN FD frame read from a log
  bool extended = false;    // 29-bit identifier
  bool remote = false;      // remote transmission request
  bool error = false;       // a SocketCAN error frame (CAN_ERR_FLAG): id holds CAN_ERR_* class bits
  bool fd = false;          // a CAN FD frame: never part of our protocol, only the first 8 bytes are kept
  std::array<std::uint8_t, 8> data{};
};

// SocketCAN error-frame classes and controller flags (linux/can/error.h; the same values are
// checked against the kernel header where it exists).
namespace err {
inline constexpr std::uint32_t kTxTimeout = 0x001;
inline constexpr std::uint32_t kLostArbitration = 0x002;
inline constexpr std::uint32_t kController = 0x004;  // data[1] holds the controller flags below
inline constexpr std::uint32_t kProtocol = 0x008;
inline constexpr std::uint32_t kTransceiver = 0x010;
inline constexpr std::uint32_t kNoAck = 0x020;
inline constexpr std::uint32_t kBusOff = 0x040;
inline constexpr std::uint32_t kBusError = 0x080;
inline constexpr std::uint32_t kRestarted = 0x100;
inline constexpr std::uint8_t kCtrlRxOverflow = 0x01;
inline constexpr std::uint8_t kCtrlTxOverflow = 0x02;
inline constexpr std::uint8_t kCtrlRxWarning = 0x04;
inline constexpr std::uint8_t kCtrlTxWarning = 0x08;
inline constexpr std::uint8_t kCtrlRxPassive = 0x10;
inline constexpr std::uint8_t kCtrlTxPassive = 0x20;
inline constexpr std::uint8_t kCtrlActive = 0x40;  // back to error-active
}  // namespace err

}  // namespace robogan::can
