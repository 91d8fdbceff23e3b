// The CAN codec: round trips, the exact bytes of the protocol (PROTOCOL.md), and rejection of
// every malformed variant.
#include <gtest/gtest.h>

#include "robogan/can/protocol.hpp"

namespace can = robogan::can;

namespace {

std::string hex(const can::Frame& f) {
  std::string s;
  for (int i = 0; i < f.len; ++i) {
    char b[3];
    std::snprintf(b, sizeof b, "%02X", f.data[i]);
    s += b;
  }
  return s;
}

can::Heartbeat hb(std::uint8_t node, std::uint8_t counter = 1) {
  return {node, can::NmtState::kOperational, can::ModuleType::kWheel, can::Health::kOk, counter, 100};
}

}  // namespace

TEST(CanProtocol, HeartbeatBytesMatchTheDocumentedLayout) {
  // The same bytes the vcan test types with cansend (computed there independently in Python).
  const can::Frame f = can::encode(hb(20, 1));
  EXPECT_EQ(f.id, 0x714u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(hex(f), "0502000164000105");
  EXPECT_EQ(hex(can::encode(hb(20, 8))), "0502000864000104");
}

TEST(CanProtocol, EmergencyBytesMatchTheDocumentedLayout) {
  const can::Frame f = can::encode(can::Emergency{20, 0x5000, 0x01, can::ModuleType::kWheel, {}});
  EXPECT_EQ(f.id, 0x094u);
  EXPECT_EQ(hex(f), "0050010200000012");
}

TEST(CanProtocol, RoundTrips) {
  for (int node : {1, 64, 127}) {
    for (auto state : {can::NmtState::kBootUp, can::NmtState::kStopped, can::NmtState::kOperational,
                       can::NmtState::kPreOperational}) {
      can::Heartbeat h{static_cast<std::uint8_t>(node), state, can::ModuleType::kLegWheel, can::Health::kWarning, 200, 10000};
      const can::Decoded d = can::decode(can::encode(h));
      ASSERT_EQ(d.status, can::DecodeStatus::kHeartbeat);
      EXPECT_EQ(d.heartbeat.node, node);
      EXPECT_EQ(d.heartbeat.state, state);
      EXPECT_EQ(d.heartbeat.type, can::ModuleType::kLegWheel);
      EXPECT_EQ(d.heartbeat.health, can::Health::kWarning);
      EXPECT_EQ(d.heartbeat.counter, 200);
      EXPECT_EQ(d.heartbeat.period_ms, 10000);
    }
  }
  const can::Decoded e = can::decode(can::encode(can::Emergency{9, 0x2310, 0x03, can::ModuleType::kLeg, {1, 2, 3}}));
  ASSERT_EQ(e.status, can::DecodeStatus::kEmergency);
  EXPECT_EQ(e.emergency.node, 9);
  EXPECT_EQ(e.emergency.code, 0x2310);
  EXPECT_EQ(e.emergency.error_register, 0x03);
  EXPECT_EQ(e.emergency.vendor[2], 3);
  can::InventoryReport r;
  r.sequence = 250;
  r.generation = 7;
  r.available = {0, 4, 1, 2};
  r.excluded = 3;
  r.flags = can::kReportDuplicate | can::kReportBusOff;
  const can::Decoded rd = can::decode(can::encode(r));
  ASSERT_EQ(rd.status, can::DecodeStatus::kInventoryReport);
  EXPECT_EQ(rd.report.sequence, 250);
  EXPECT_EQ(rd.report.generation, 7);
  EXPECT_EQ(rd.report.available, r.available);
  EXPECT_EQ(rd.report.excluded, 3);
  EXPECT_EQ(rd.report.flags, r.flags);
}

TEST(CanProtocol, RejectsWhatIsNotOurs) {
  can::Frame f = can::encode(hb(5));
  f.extended = true;
  EXPECT_EQ(can::decode(f).status, can::DecodeStatus::kNotOurs);
  f = can::encode(hb(5));
  f.remote = true;
  EXPECT_EQ(can::decode(f).status, can::DecodeStatus::kNotOurs);
  f = can::encode(hb(5));
  f.fd = true;
  EXPECT_EQ(can::decode(f).status, can::DecodeStatus::kNotOurs);
  for (std::uint32_t id : {0x000u, 0x080u /* SYNC */, 0x100u, 0x180u, 0x700u /* node 0 */, 0x780u, 0x7FFu}) {
    f = can::encode(hb(5));
    f.id = id;
    EXPECT_EQ(can::decode(f).status, can::DecodeStatus::kNotOurs) << std::hex << id;
  }
  f.error = true;
  EXPECT_EQ(can::decode(f).status, can::DecodeStatus::kErrorFrame);
}

TEST(CanProtocol, RejectsMalformedFrames) {
  can::Frame plain;  // a standard CANopen 1-byte heartbeat
  plain.id = 0x705;
  plain.len = 1;
  plain.data[0] = 5;
  EXPECT_EQ(can::decode(plain).status, can::DecodeStatus::kForeignHeartbeat);
  for (int len : {0, 2, 7}) {
    can::Frame f = can::encode(hb(5));
    f.len = static_cast<std::uint8_t>(len);
    EXPECT_EQ(can::decode(f).status, can::DecodeStatus::kBadLength);
  }
  for (int byte = 0; byte < 8; ++byte) {
    can::Frame f = can::encode(hb(5));
    f.data[byte] ^= 0x10;
    EXPECT_EQ(can::decode(f).status, can::DecodeStatus::kBadChecksum) << byte;
  }
  can::Frame moved = can::encode(hb(5));
  moved.id = 0x706;  // the CRC covers the identifier: a frame cannot be re-addressed
  EXPECT_EQ(can::decode(moved).status, can::DecodeStatus::kBadChecksum);
  // Valid CRC, invalid fields.
  auto with = [](can::Heartbeat h, int byte, std::uint8_t value) {
    can::Frame f = can::encode(h);
    f.data[byte] = value;
    f.data[7] = can::frame_crc8(f.id, f.data.data());
    return can::decode(f).status;
  };
  EXPECT_EQ(with(hb(5), 0, 3), can::DecodeStatus::kBadField);    // NMT state
  EXPECT_EQ(with(hb(5), 1, 0), can::DecodeStatus::kBadField);    // module type none
  EXPECT_EQ(with(hb(5), 1, 4), can::DecodeStatus::kBadField);
  EXPECT_EQ(with(hb(5), 2, 3), can::DecodeStatus::kBadField);    // health
  EXPECT_EQ(with(hb(5), 4, 5), can::DecodeStatus::kBadField);    // period 5 ms
  EXPECT_EQ(with(hb(5), 5, 0x28), can::DecodeStatus::kBadField); // period 10340 ms
  EXPECT_EQ(with(hb(5), 6, 2), can::DecodeStatus::kBadField);    // protocol version
  can::Frame em = can::encode(can::Emergency{5, 0x5000, 0x00, can::ModuleType::kLeg, {}});  // code without bit 0
  EXPECT_EQ(can::decode(em).status, can::DecodeStatus::kBadField);
  em = can::encode(can::Emergency{5, 0, 0x01, can::ModuleType::kLeg, {}});  // reset with bit 0
  EXPECT_EQ(can::decode(em).status, can::DecodeStatus::kBadField);
}

TEST(CanProtocol, ModuleTypeNames) {
  can::ModuleType t;
  ASSERT_TRUE(can::parse_module_type("legwheel", 8, &t));
  EXPECT_EQ(t, can::ModuleType::kLegWheel);
  EXPECT_STREQ(can::to_string(t), "legwheel");
  EXPECT_FALSE(can::parse_module_type("leg", 2, &t));
  EXPECT_FALSE(can::parse_module_type("none", 4, &t));
}
