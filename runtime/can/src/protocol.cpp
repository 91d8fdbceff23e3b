#include "robogan/can/protocol.hpp"

#include <cstring>

namespace robogan::can {
namespace {

bool valid_state(std::uint8_t v) { return v == 0 || v == 4 || v == 5 || v == 127; }
bool valid_type(std::uint8_t v) { return v >= 1 && v <= 3; }
bool in_node_range(std::uint32_t node) { return node >= kMinNode && node <= kMaxNode; }

Frame frame_with_crc(std::uint32_t id, const std::uint8_t* payload7) {
  Frame f;
  f.id = id;
  f.len = kFrameLen;
  std::memcpy(f.data.data(), payload7, 7);
  f.data[7] = frame_crc8(id, payload7);
  return f;
}

}  // namespace

std::uint8_t frame_crc8(std::uint32_t id, const std::uint8_t* data7) {
  std::uint8_t crc = 0xFF;
  auto feed = [&crc](std::uint8_t byte) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit)
      crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x1D : crc << 1);
  };
  feed(static_cast<std::uint8_t>(id & 0xFF));
  feed(static_cast<std::uint8_t>((id >> 8) & 0xFF));
  for (int i = 0; i < 7; ++i) feed(data7[i]);
  return static_cast<std::uint8_t>(crc ^ 0xFF);
}

Decoded decode(const Frame& f) {
  Decoded out;
  if (f.error) {
    out.status = DecodeStatus::kErrorFrame;
    return out;
  }
  if (f.extended || f.remote || f.fd) return out;  // kNotOurs
  const std::uint32_t id = f.id;
  const bool heartbeat_id = id >= kHeartbeatBase && in_node_range(id - kHeartbeatBase);
  const bool emergency_id = id >= kEmergencyBase && in_node_range(id - kEmergencyBase);
  if (!heartbeat_id && !emergency_id && id != kInventoryReportId) return out;
  if (f.len != kFrameLen) {
    out.status = heartbeat_id && f.len == 1 ? DecodeStatus::kForeignHeartbeat : DecodeStatus::kBadLength;
    return out;
  }
  const std::uint8_t* d = f.data.data();
  if (frame_crc8(id, d) != d[7]) {
    out.status = DecodeStatus::kBadChecksum;
    return out;
  }
  out.status = DecodeStatus::kBadField;
  if (heartbeat_id) {
    const std::uint16_t period_ms = static_cast<std::uint16_t>(d[4] | (d[5] << 8));
    if (!valid_state(d[0]) || !valid_type(d[1]) || d[2] > 2 || d[6] != kProtocolVersion ||
        period_ms < kMinPeriodMs || period_ms > kMaxPeriodMs)
      return out;
    out.status = DecodeStatus::kHeartbeat;
    out.heartbeat = Heartbeat{static_cast<std::uint8_t>(id - kHeartbeatBase), static_cast<NmtState>(d[0]),
                              static_cast<ModuleType>(d[1]), static_cast<Health>(d[2]), d[3], period_ms};
  } else if (emergency_id) {
    const std::uint16_t code = static_cast<std::uint16_t>(d[0] | (d[1] << 8));
    const bool generic = (d[2] & 0x01) != 0;
    if (!valid_type(d[3]) || generic != (code != 0) || (code == 0 && d[2] != 0)) return out;
    out.status = DecodeStatus::kEmergency;
    out.emergency = Emergency{static_cast<std::uint8_t>(id - kEmergencyBase), code, d[2],
                              static_cast<ModuleType>(d[3]), {d[4], d[5], d[6]}};
  } else {
    if (d[2] > kMaxNode || d[3] > kMaxNode || d[4] > kMaxNode || d[5] > kMaxNode || (d[6] & ~kReportFlagMask) != 0)
      return out;
    out.status = DecodeStatus::kInventoryReport;
    out.report.sequence = d[0];
    out.report.generation = d[1];
    out.report.available = {0, d[2], d[3], d[4]};
    out.report.excluded = d[5];
    out.report.flags = d[6];
  }
  return out;
}

Frame encode(const Heartbeat& hb) {
  const std::uint8_t p[7] = {static_cast<std::uint8_t>(hb.state), static_cast<std::uint8_t>(hb.type),
                             static_cast<std::uint8_t>(hb.health), hb.counter,
                             static_cast<std::uint8_t>(hb.period_ms & 0xFF), static_cast<std::uint8_t>(hb.period_ms >> 8),
                             kProtocolVersion};
  return frame_with_crc(kHeartbeatBase + hb.node, p);
}

Frame encode(const Emergency& em) {
  const std::uint8_t p[7] = {static_cast<std::uint8_t>(em.code & 0xFF), static_cast<std::uint8_t>(em.code >> 8),
                             em.error_register, static_cast<std::uint8_t>(em.type),
                             em.vendor[0], em.vendor[1], em.vendor[2]};
  return frame_with_crc(kEmergencyBase + em.node, p);
}

Frame encode(const InventoryReport& r) {
  const std::uint8_t p[7] = {r.sequence, r.generation, r.available[1], r.available[2], r.available[3],
                             r.excluded, r.flags};
  return frame_with_crc(kInventoryReportId, p);
}

const char* to_string(NmtState s) {
  switch (s) {
    case NmtState::kBootUp: return "boot-up";
    case NmtState::kStopped: return "stopped";
    case NmtState::kOperational: return "operational";
    case NmtState::kPreOperational: return "pre-operational";
  }
  return "?";
}

const char* to_string(ModuleType t) {
  switch (t) {
    case ModuleType::kLeg: return "leg";
    case ModuleType::kWheel: return "wheel";
    case ModuleType::kLegWheel: return "legwheel";
  }
  return "?";
}

const char* to_string(Health h) {
  switch (h) {
    case Health::kOk: return "ok";
    case Health::kWarning: return "warning";
    case Health::kFault: return "fault";
  }
  return "?";
}

const char* to_string(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kHeartbeat: return "heartbeat";
    case DecodeStatus::kEmergency: return "emergency";
    case DecodeStatus::kInventoryReport: return "inventory report";
    case DecodeStatus::kErrorFrame: return "error frame";
    case DecodeStatus::kNotOurs: return "not ours";
    case DecodeStatus::kForeignHeartbeat: return "foreign heartbeat";
    case DecodeStatus::kBadLength: return "bad length";
    case DecodeStatus::kBadChecksum: return "bad checksum";
    case DecodeStatus::kBadField: return "bad field";
  }
  return "?";
}

bool parse_module_type(const char* text, std::size_t len, ModuleType* out) {
  auto is = [&](const char* name) { return std::strlen(name) == len && std::memcmp(text, name, len) == 0; };
  if (is("leg")) *out = ModuleType::kLeg;
  else if (is("wheel")) *out = ModuleType::kWheel;
  else if (is("legwheel")) *out = ModuleType::kLegWheel;
  else return false;
  return true;
}

}  // namespace robogan::can
