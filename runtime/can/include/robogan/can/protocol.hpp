// The robogan module protocol on CAN (runtime/can/PROTOCOL.md, runtime/can/robogan.dbc):
//   heartbeat  0x700 + node  8 bytes  NMT state, module type, health, alive counter, period, version, CRC-8
//   emergency  0x080 + node  8 bytes  CANopen EMCY: error code, error register, module type, vendor data, CRC-8
//   report     0x6A0         8 bytes  the field computer's inventory: sequence, generation, counts, flags, CRC-8
// Classic CAN 2.0, standard 11-bit identifiers, data frames of exactly 8 bytes. Every field is
// validated; a frame that fails any check is classified, never half-applied.
// C++17, allocation-free, no exceptions or RTTI.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "robogan/can/frame.hpp"

namespace robogan::can {

inline constexpr std::uint32_t kEmergencyBase = 0x080;
inline constexpr std::uint32_t kHeartbeatBase = 0x700;
inline constexpr std::uint32_t kInventoryReportId = 0x6A0;
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr int kMinNode = 1;
inline constexpr int kMaxNode = 127;
inline constexpr std::uint16_t kMinPeriodMs = 10;
inline constexpr std::uint16_t kMaxPeriodMs = 10000;
inline constexpr std::uint8_t kFrameLen = 8;

// CANopen NMT states as carried in the heartbeat (CiA 301).
enum class NmtState : std::uint8_t { kBootUp = 0, kStopped = 4, kOperational = 5, kPreOperational = 127 };
// Wire codes equal robogan::Module (design.hpp) for the three module types; 0 (none) is invalid.
enum class ModuleType : std::uint8_t { kLeg = 1, kWheel = 2, kLegWheel = 3 };
inline constexpr int kTypeCount = 4;  // index 0 unused, as Module::kNone
enum class Health : std::uint8_t { kOk = 0, kWarning = 1, kFault = 2 };

struct Heartbeat {
  std::uint8_t node = 0;
  NmtState state = NmtState::kBootUp;
  ModuleType type = ModuleType::kLeg;
  Health health = Health::kOk;
  std::uint8_t counter = 0;     // alive counter, +1 per heartbeat, 0 at boot-up
  std::uint16_t period_ms = 0;  // the module's heartbeat period
};

struct Emergency {
  std::uint8_t node = 0;
  std::uint16_t code = 0;            // CANopen error code; 0x0000 = error reset (fault cleared)
  std::uint8_t error_register = 0;   // CANopen 1001h; bit 0 (generic) set exactly when code != 0
  ModuleType type = ModuleType::kLeg;
  std::array<std::uint8_t, 3> vendor{};
};

// Report flag bits.
inline constexpr std::uint8_t kReportDuplicate = 0x01;   // a node id is used by more than one module
inline constexpr std::uint8_t kReportConflict = 0x02;    // a node id announced two module types
inline constexpr std::uint8_t kReportBusErrors = 0x04;   // error frames or receive overflows seen
inline constexpr std::uint8_t kReportBusOff = 0x08;      // the controller is bus-off
inline constexpr std::uint8_t kReportFlagMask = 0x0F;

struct InventoryReport {
  std::uint8_t sequence = 0;     // +1 per report frame
  std::uint8_t generation = 0;   // +1 each time the available counts or flags change
  std::array<std::uint8_t, kTypeCount> available{};  // indexed by ModuleType; [0] unused (0)
  std::uint8_t excluded = 0;     // modules heard but unavailable
  std::uint8_t flags = 0;
};

enum class DecodeStatus : std::uint8_t {
  kHeartbeat,
  kEmergency,
  kInventoryReport,
  kErrorFrame,
  kNotOurs,           // another identifier, extended, remote or CAN FD frame
  kForeignHeartbeat,  // a plain 1-byte CANopen heartbeat: a node that does not speak this protocol
  kBadLength,         // one of our identifiers with a length other than 8
  kBadChecksum,
  kBadField,          // version, state, type, health, period or error register out of range
};

struct Decoded {
  DecodeStatus status = DecodeStatus::kNotOurs;
  Heartbeat heartbeat;      // valid when status == kHeartbeat
  Emergency emergency;      // valid when status == kEmergency
  InventoryReport report;   // valid when status == kInventoryReport
};

Decoded decode(const Frame& frame);
Frame encode(const Heartbeat& hb);
Frame encode(const Emergency& em);
Frame encode(const InventoryReport& report);

// CRC-8 SAE J1850 (poly 0x1D, init 0xFF, final xor 0xFF) over the identifier's two bytes
// (low, high) and the first seven payload bytes, carried in byte 7.
std::uint8_t frame_crc8(std::uint32_t id, const std::uint8_t* data7);

const char* to_string(NmtState s);
const char* to_string(ModuleType t);
const char* to_string(Health h);
const char* to_string(DecodeStatus s);
// "leg", "wheel", "legwheel" -> type; false for anything else.
bool parse_module_type(const char* text, std::size_t len, ModuleType* out);

}  // namespace robogan::can
