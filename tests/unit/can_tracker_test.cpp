// The inventory tracker: timeouts, faults, NMT states, duplicates, conflicting types, bus state,
// the report publisher and the limits of a design request.
#include <gtest/gtest.h>

#include "robogan/can/limits.hpp"
#include "robogan/can/tracker.hpp"

namespace can = robogan::can;
using can::Availability;

namespace {

constexpr can::TimeUs kMs = 1000;

struct Bus {
  can::Tracker tracker{can::TrackerConfig{3, 20}};
  std::uint8_t counter[128] = {};
  void beat(int node, can::TimeUs t, can::ModuleType type = can::ModuleType::kLeg,
            can::NmtState state = can::NmtState::kOperational, can::Health health = can::Health::kOk,
            std::uint16_t period_ms = 100) {
    can::Heartbeat h{static_cast<std::uint8_t>(node), state, type, health, counter[node]++, period_ms};
    EXPECT_EQ(tracker.on_frame(can::encode(h), t), can::DecodeStatus::kHeartbeat);
  }
  void emcy(int node, std::uint16_t code, can::TimeUs t, can::ModuleType type = can::ModuleType::kLeg) {
    can::Emergency e{static_cast<std::uint8_t>(node), code, static_cast<std::uint8_t>(code ? 1 : 0), type, {}};
    EXPECT_EQ(tracker.on_frame(can::encode(e), t), can::DecodeStatus::kEmergency);
  }
  Availability at(int node, can::TimeUs t) const { return tracker.availability(node, t); }
};

}  // namespace

TEST(CanTracker, UnknownUntilHeard) {
  Bus b;
  EXPECT_EQ(b.at(1, 0), Availability::kUnknown);
  EXPECT_EQ(b.at(0, 0), Availability::kUnknown);
  EXPECT_EQ(b.at(500, 0), Availability::kUnknown);
  EXPECT_FALSE(b.tracker.node(-3).known);
  b.beat(1, 1000 * kMs);
  EXPECT_EQ(b.at(1, 1000 * kMs), Availability::kAvailable);
}

TEST(CanTracker, TimesOutAfterTheConfiguredMultipleOfItsPeriod) {
  Bus b;
  b.beat(4, 0, can::ModuleType::kWheel, can::NmtState::kOperational, can::Health::kOk, 200);
  EXPECT_EQ(b.at(4, 600 * kMs), Availability::kAvailable);      // exactly 3 periods: still there
  EXPECT_EQ(b.at(4, 600 * kMs + 1), Availability::kTimedOut);  // just after
  EXPECT_EQ(b.tracker.next_deadline_us(0), 600 * kMs + 1);
  b.beat(4, 700 * kMs, can::ModuleType::kWheel, can::NmtState::kOperational, can::Health::kOk, 200);
  EXPECT_EQ(b.at(4, 700 * kMs), Availability::kAvailable);  // heard again: back
  can::Tracker patient(can::TrackerConfig{10, 20});
  patient.on_frame(can::encode(can::Heartbeat{4, can::NmtState::kOperational, can::ModuleType::kLeg, can::Health::kOk, 0, 200}), 0);
  EXPECT_EQ(patient.availability(4, 1900 * kMs), Availability::kAvailable);
  EXPECT_EQ(patient.availability(4, 2001 * kMs), Availability::kTimedOut);
}

TEST(CanTracker, FaultsAndStatesMakeModulesUnavailable) {
  Bus b;
  b.beat(1, 0);
  b.emcy(1, 0x5000, 10 * kMs);
  EXPECT_EQ(b.at(1, 10 * kMs), Availability::kFault);
  EXPECT_EQ(b.tracker.node(1).emcy_code, 0x5000);
  b.beat(1, 100 * kMs);
  EXPECT_EQ(b.at(1, 100 * kMs), Availability::kFault);  // a heartbeat does not clear an emergency
  b.emcy(1, 0, 150 * kMs);                                // error reset
  EXPECT_EQ(b.at(1, 150 * kMs), Availability::kAvailable);
  b.beat(1, 200 * kMs, can::ModuleType::kLeg, can::NmtState::kOperational, can::Health::kFault);
  EXPECT_EQ(b.at(1, 200 * kMs), Availability::kFault);  // health byte
  b.beat(1, 300 * kMs, can::ModuleType::kLeg, can::NmtState::kStopped);
  EXPECT_EQ(b.at(1, 300 * kMs), Availability::kNotOperational);
  b.beat(1, 400 * kMs, can::ModuleType::kLeg, can::NmtState::kPreOperational);
  EXPECT_EQ(b.at(1, 400 * kMs), Availability::kNotOperational);
  b.emcy(1, 0x2310, 450 * kMs);
  b.counter[1] = 0;
  b.beat(1, 500 * kMs, can::ModuleType::kLeg, can::NmtState::kBootUp);  // restart clears the emergency
  EXPECT_EQ(b.at(1, 500 * kMs), Availability::kNotOperational);
  b.beat(1, 600 * kMs);
  EXPECT_EQ(b.at(1, 600 * kMs), Availability::kAvailable);
  EXPECT_EQ(b.tracker.stats().counter_anomalies, 0u);
}

TEST(CanTracker, EmergencyBeforeAnyHeartbeat) {
  Bus b;
  b.emcy(9, 0x1000, 0, can::ModuleType::kWheel);
  EXPECT_EQ(b.at(9, 0), Availability::kNoHeartbeat);
  b.beat(9, 10 * kMs, can::ModuleType::kWheel);
  EXPECT_EQ(b.at(9, 10 * kMs), Availability::kFault);
  Bus c;
  c.emcy(9, 0x1000, 0, can::ModuleType::kWheel);
  c.beat(9, 10 * kMs, can::ModuleType::kLeg);  // the emergency said wheel
  EXPECT_EQ(c.at(9, 10 * kMs), Availability::kConflict);
}

TEST(CanTracker, AHeartbeatsTypeIsKeptOverAnEarlierEmergencys) {
  // PROTOCOL.md: only a heartbeat says which module lives on an id, so its type is the one kept;
  // the emergency's is the other type of the conflict, which is held, then ends.
  Bus b;
  b.emcy(9, 0x1000, 0, can::ModuleType::kWheel);
  b.beat(9, 10 * kMs, can::ModuleType::kLeg);
  EXPECT_EQ(b.tracker.node(9).type, can::ModuleType::kLeg);
  EXPECT_EQ(b.tracker.node(9).other_type, can::ModuleType::kWheel);
  b.emcy(9, 0, 20 * kMs, can::ModuleType::kLeg);  // the leg's own error reset
  for (int i = 1; i <= 25; ++i) b.beat(9, 10 * kMs + i * 100 * kMs, can::ModuleType::kLeg);
  EXPECT_EQ(b.at(9, 1900 * kMs), Availability::kConflict);  // 20 x 100 ms after the heartbeat's evidence
  EXPECT_EQ(b.at(9, 2510 * kMs), Availability::kAvailable);
}

TEST(CanTracker, ConflictingEmergenciesBeforeAnyHeartbeatAreHeld) {
  // Two emergencies of two types on one id before any heartbeat: no period is known, so the
  // conflict is held for the protocol's slowest period (10 s), not for 0 periods.
  Bus b;
  b.emcy(7, 0x1000, 0, can::ModuleType::kLeg);
  b.emcy(7, 0x1000, 1 * kMs, can::ModuleType::kWheel);
  b.emcy(7, 0, 2 * kMs, can::ModuleType::kLeg);
  EXPECT_EQ(b.tracker.stats().type_conflicts, 1u);
  for (int i = 0; i < 110; ++i) b.beat(7, 10 * kMs + i * 100 * kMs, can::ModuleType::kLeg);
  EXPECT_EQ(b.at(7, 210 * kMs), Availability::kConflict);
  EXPECT_EQ(b.at(7, 9900 * kMs), Availability::kConflict);
  EXPECT_TRUE(b.tracker.summary(210 * kMs).conflict);
  EXPECT_EQ(b.at(7, 10010 * kMs), Availability::kAvailable);  // held 10 s after the last evidence (1 ms)
}

TEST(CanTracker, DuplicateNodeIdsAreDetectedFromTheAliveCounter) {
  Bus b;
  for (int i = 0; i < 5; ++i) b.beat(2, i * 100 * kMs);
  EXPECT_EQ(b.at(2, 450 * kMs), Availability::kAvailable);
  // A second leg on node 2 with its own counter, interleaved.
  can::Heartbeat twin{2, can::NmtState::kOperational, can::ModuleType::kLeg, can::Health::kOk, 100, 100};
  b.tracker.on_frame(can::encode(twin), 450 * kMs);  // 4 -> 100 could be lost frames
  EXPECT_EQ(b.at(2, 450 * kMs), Availability::kAvailable);
  b.beat(2, 500 * kMs);  // 100 -> 5: back, without a boot-up
  EXPECT_EQ(b.at(2, 500 * kMs), Availability::kDuplicate);
  EXPECT_EQ(b.tracker.stats().counter_anomalies, 1u);
  // A repeated counter is evidence too.
  Bus r;
  r.beat(3, 0);
  r.counter[3] = 0;
  r.beat(3, 50 * kMs);
  EXPECT_EQ(r.at(3, 50 * kMs), Availability::kDuplicate);
  // The suspicion is held for hold_periods (20 x 100 ms) after the last evidence, then it ends.
  for (int i = 1; i <= 25; ++i) r.beat(3, 50 * kMs + i * 100 * kMs);
  EXPECT_EQ(r.at(3, 50 * kMs + 1900 * kMs), Availability::kDuplicate);
  EXPECT_EQ(r.at(3, 50 * kMs + 2500 * kMs), Availability::kAvailable);
  const can::InventorySummary s = b.tracker.summary(500 * kMs);
  EXPECT_TRUE(s.duplicate);
  EXPECT_EQ(s.excluded, 1);
}

TEST(CanTracker, LostFramesAreNotDuplicates) {
  Bus b;
  for (int i = 0; i < 600; ++i) {  // every third heartbeat lost; the counter wraps twice
    if (i % 3 == 2) {
      ++b.counter[5];
      continue;
    }
    b.beat(5, i * 100 * kMs);
    EXPECT_EQ(b.at(5, i * 100 * kMs), Availability::kAvailable) << i;
  }
  EXPECT_EQ(b.tracker.stats().counter_anomalies, 0u);
}

TEST(CanTracker, APeriodChangeIsAReconfigurationNotADuplicate) {
  Bus b;
  const auto beat = [&b](can::TimeUs t, std::uint16_t period_ms) {
    b.beat(7, t, can::ModuleType::kWheel, can::NmtState::kOperational, can::Health::kOk, period_ms);
  };
  for (int i = 0; i < 5; ++i) beat(i * 100 * kMs, 100);
  beat(500 * kMs, 1000);  // reconfigured to 1 s heartbeats, counter still stepping by one
  EXPECT_EQ(b.at(7, 500 * kMs), Availability::kAvailable);
  EXPECT_EQ(b.tracker.stats().counter_anomalies, 0u);
  // Its timeout follows the new period: 3 s, not 300 ms.
  EXPECT_EQ(b.at(7, 3400 * kMs), Availability::kAvailable);
  EXPECT_EQ(b.at(7, 3500 * kMs + 1), Availability::kTimedOut);
}

TEST(CanTracker, TwoModulesOnOneIdAtDifferentPeriodsStayDuplicate) {
  // A 10-ms and a 1-s module share node 5, each with its own counter. Evidence comes about once
  // a second (around each slow frame); the suspicion must outlast that gap, not 20 fast periods.
  can::Tracker tracker{can::TrackerConfig{3, 20}};
  std::uint8_t fast = 0, slow = 100;
  can::TimeUs first_doubt = -1;
  int trusted_after = 0;
  for (can::TimeUs t = 0; t <= 30000 * kMs; t += 10 * kMs) {
    tracker.on_frame(can::encode(can::Heartbeat{5, can::NmtState::kOperational, can::ModuleType::kWheel, can::Health::kOk, fast++, 10}), t);
    if (t % (1000 * kMs) == 0 && t > 0)
      tracker.on_frame(can::encode(can::Heartbeat{5, can::NmtState::kOperational, can::ModuleType::kWheel, can::Health::kOk, slow++, 1000}), t + 5 * kMs);
    const Availability a = tracker.availability(5, t + 9 * kMs);
    if (a == Availability::kDuplicate && first_doubt < 0) first_doubt = t;
    if (first_doubt >= 0 && a != Availability::kDuplicate) ++trusted_after;
  }
  ASSERT_GE(first_doubt, 0);
  EXPECT_LE(first_doubt, 1100 * kMs);
  EXPECT_EQ(trusted_after, 0);
}

TEST(CanTracker, ViewFingerprintChangesWithWhatADisplayShowsOnly) {
  Bus b;
  for (int n = 1; n <= 3; ++n) b.beat(n, 0);
  const std::uint64_t steady = b.tracker.view_fingerprint(0);
  for (int n = 1; n <= 3; ++n) b.beat(n, 100 * kMs);  // plain heartbeats: the same view
  EXPECT_EQ(b.tracker.view_fingerprint(100 * kMs), steady);
  EXPECT_NE(b.tracker.view_fingerprint(401 * kMs), steady);  // all timed out
  b.emcy(2, 0x5000, 110 * kMs);
  const std::uint64_t fault = b.tracker.view_fingerprint(110 * kMs);
  EXPECT_NE(fault, steady);
  b.emcy(2, 0, 120 * kMs);
  EXPECT_EQ(b.tracker.view_fingerprint(120 * kMs), steady);  // cleared: as before
  b.beat(3, 130 * kMs, can::ModuleType::kLeg, can::NmtState::kStopped);
  EXPECT_NE(b.tracker.view_fingerprint(130 * kMs), steady);
  // Everything else the JSON line of a module shows, apart from its age and counters.
  b.beat(3, 140 * kMs);
  const std::uint64_t back = b.tracker.view_fingerprint(140 * kMs);
  EXPECT_EQ(back, steady);
  b.beat(1, 150 * kMs, can::ModuleType::kLeg, can::NmtState::kOperational, can::Health::kWarning);
  EXPECT_NE(b.tracker.view_fingerprint(150 * kMs), steady);  // health (still available)
  b.beat(1, 160 * kMs);
  EXPECT_EQ(b.tracker.view_fingerprint(160 * kMs), steady);
  b.beat(1, 170 * kMs, can::ModuleType::kLeg, can::NmtState::kOperational, can::Health::kOk, 50);
  EXPECT_NE(b.tracker.view_fingerprint(170 * kMs), steady);  // period
  b.beat(1, 180 * kMs);
  EXPECT_EQ(b.tracker.view_fingerprint(180 * kMs), steady);
  b.emcy(2, 0x5000, 190 * kMs);
  const std::uint64_t fault_5000 = b.tracker.view_fingerprint(190 * kMs);
  b.emcy(2, 0x2310, 195 * kMs);
  EXPECT_NE(b.tracker.view_fingerprint(195 * kMs), fault_5000);  // another code, still a fault
  b.emcy(2, 0, 199 * kMs);
  EXPECT_EQ(b.tracker.view_fingerprint(199 * kMs), steady);
  can::Frame warning;
  warning.error = true;
  warning.len = 8;
  warning.id = can::err::kController;
  warning.data[1] = can::err::kCtrlRxWarning;
  b.tracker.on_frame(warning, 200 * kMs);
  EXPECT_TRUE(b.tracker.bus().error_warning);
  EXPECT_NE(b.tracker.view_fingerprint(200 * kMs), steady);  // error-warning
  Bus conflicts[2];
  for (int k = 0; k < 2; ++k) {
    conflicts[k].beat(1, 0, can::ModuleType::kLeg);
    conflicts[k].beat(1, 10 * kMs, k ? can::ModuleType::kWheel : can::ModuleType::kLegWheel);
  }
  EXPECT_NE(conflicts[0].tracker.view_fingerprint(10 * kMs), conflicts[1].tracker.view_fingerprint(10 * kMs));
  Bus other;
  other.beat(1, 0, can::ModuleType::kWheel);
  Bus legs;
  legs.beat(1, 0, can::ModuleType::kLeg);
  EXPECT_NE(other.tracker.view_fingerprint(0), legs.tracker.view_fingerprint(0));
}

TEST(CanTracker, ConflictingTypesAreNeverTrusted) {
  Bus b;
  b.beat(6, 0, can::ModuleType::kLeg);
  b.beat(6, 50 * kMs, can::ModuleType::kWheel);
  EXPECT_EQ(b.at(6, 50 * kMs), Availability::kConflict);
  EXPECT_EQ(b.tracker.node(6).type, can::ModuleType::kLeg);
  EXPECT_EQ(b.tracker.node(6).other_type, can::ModuleType::kWheel);
  EXPECT_EQ(b.tracker.stats().type_conflicts, 1u);
  const can::InventorySummary s = b.tracker.summary(50 * kMs);
  EXPECT_TRUE(s.conflict);
  EXPECT_EQ(s.available[1], 0);
  EXPECT_EQ(s.available[2], 0);
  // An emergency with another type is a conflict too.
  Bus e;
  e.beat(7, 0, can::ModuleType::kLeg);
  e.emcy(7, 0x5000, 10 * kMs, can::ModuleType::kLegWheel);
  EXPECT_EQ(e.at(7, 10 * kMs), Availability::kConflict);
}

TEST(CanTracker, AModuleReplacedAfterATimeoutIsANewModule) {
  Bus b;
  b.beat(8, 0, can::ModuleType::kLeg);
  b.emcy(8, 0x5000, 10 * kMs);
  b.counter[8] = 0;
  b.beat(8, 1000 * kMs, can::ModuleType::kWheel, can::NmtState::kBootUp);
  b.beat(8, 1100 * kMs, can::ModuleType::kWheel);
  EXPECT_EQ(b.at(8, 1100 * kMs), Availability::kAvailable);
  EXPECT_EQ(b.tracker.node(8).type, can::ModuleType::kWheel);
  EXPECT_EQ(b.tracker.stats().type_conflicts, 0u);
}

TEST(CanTracker, AReplacementThatSpeaksFirstInAnEmergencyIsANewModule) {
  // PROTOCOL.md: silent past its timeout and back with another type is a replacement, whichever
  // frame it sends first. The new module's emergency is its own.
  Bus b;
  for (int i = 0; i < 3; ++i)
    b.beat(5, i * 1000 * kMs, can::ModuleType::kLeg, can::NmtState::kOperational, can::Health::kOk, 1000);
  b.emcy(5, 0x5000, 10000 * kMs, can::ModuleType::kWheel);
  EXPECT_EQ(b.at(5, 10000 * kMs), Availability::kNoHeartbeat);
  EXPECT_EQ(b.tracker.node(5).type, can::ModuleType::kWheel);
  b.counter[5] = 0;
  b.beat(5, 10001 * kMs, can::ModuleType::kWheel, can::NmtState::kBootUp, can::Health::kOk, 1000);
  EXPECT_EQ(b.at(5, 10001 * kMs), Availability::kNotOperational);
  b.beat(5, 11001 * kMs, can::ModuleType::kWheel, can::NmtState::kOperational, can::Health::kOk, 1000);
  EXPECT_EQ(b.at(5, 11001 * kMs), Availability::kAvailable);  // its boot-up cleared its emergency
  b.emcy(5, 0x5000, 11500 * kMs, can::ModuleType::kWheel);
  EXPECT_EQ(b.at(5, 11500 * kMs), Availability::kFault);
  b.emcy(5, 0, 12000 * kMs, can::ModuleType::kWheel);
  b.beat(5, 12001 * kMs, can::ModuleType::kWheel, can::NmtState::kOperational, can::Health::kOk, 1000);
  EXPECT_EQ(b.at(5, 12001 * kMs), Availability::kAvailable);
  EXPECT_EQ(b.tracker.stats().type_conflicts, 0u);
  EXPECT_EQ(b.tracker.node(5).first_seen_us, 10000 * kMs);
  // Not silent past its timeout (3 s): another type in an emergency is still a conflict.
  Bus c;
  c.beat(5, 0, can::ModuleType::kLeg, can::NmtState::kOperational, can::Health::kOk, 1000);
  c.emcy(5, 0x5000, 2900 * kMs, can::ModuleType::kWheel);
  EXPECT_EQ(c.tracker.stats().type_conflicts, 1u);
  EXPECT_EQ(c.at(5, 2900 * kMs), Availability::kConflict);
}

TEST(CanTracker, SummaryAndLimits) {
  Bus b;
  for (int n = 1; n <= 4; ++n) b.beat(n, 0, can::ModuleType::kLeg);
  for (int n = 5; n <= 6; ++n) b.beat(n, 0, can::ModuleType::kWheel);
  for (int n = 7; n <= 14; ++n) b.beat(n, 0, can::ModuleType::kLegWheel);  // more than six ports
  b.emcy(2, 0x5000, 10 * kMs);
  const can::InventorySummary s = b.tracker.summary(20 * kMs);
  EXPECT_EQ(s.known, 14);
  EXPECT_EQ(s.excluded, 1);
  EXPECT_EQ(s.available, (can::TypeCounts{0, 3, 2, 8}));
  const robogan::ModuleLimits limits = can::to_module_limits(s.available);
  EXPECT_EQ(limits.limit(robogan::Module::kLeg), 3);
  EXPECT_EQ(limits.limit(robogan::Module::kWheel), 2);
  EXPECT_EQ(limits.limit(robogan::Module::kLegWheel), 6);
  EXPECT_EQ(limits.limit(robogan::Module::kNone), robogan::ModuleLimits::kUnlimited);
  EXPECT_TRUE(robogan::satisfies(*robogan::parse_design("lllwwn"), limits));
  EXPECT_FALSE(robogan::satisfies(*robogan::parse_design("llllnn"), limits));
  EXPECT_EQ(can::to_module_limits(b.tracker.summary(10000 * kMs).available).limit(robogan::Module::kLeg), 0);
}

TEST(CanTracker, BusStateFromErrorFrames) {
  Bus b;
  can::Frame e;
  e.error = true;
  e.len = 8;
  e.id = can::err::kController;
  e.data[1] = can::err::kCtrlRxPassive;
  b.tracker.on_frame(e, 0);
  EXPECT_TRUE(b.tracker.bus().error_passive);
  e.id = can::err::kBusOff;
  b.tracker.on_frame(e, 1);
  b.tracker.on_frame(e, 2);
  EXPECT_TRUE(b.tracker.bus().bus_off);
  EXPECT_EQ(b.tracker.bus().bus_off_events, 1u);
  e.id = can::err::kRestarted;
  b.tracker.on_frame(e, 3);
  EXPECT_FALSE(b.tracker.bus().bus_off);
  EXPECT_FALSE(b.tracker.bus().error_passive);
  EXPECT_EQ(b.tracker.stats().error_frames, 4u);
}

TEST(CanTracker, ALinkBackUpClearsTheBusState) {
  // An interface taken down and up restarts its controller without a CAN_ERR_RESTARTED frame.
  Bus b;
  can::Frame e;
  e.error = true;
  e.len = 8;
  e.id = can::err::kBusOff | can::err::kController;
  e.data[1] = can::err::kCtrlTxPassive | can::err::kCtrlTxWarning;
  b.tracker.on_frame(e, 0);
  ASSERT_TRUE(b.tracker.bus().bus_off && b.tracker.bus().error_passive && b.tracker.bus().error_warning);
  b.tracker.on_link_reconnected();
  EXPECT_FALSE(b.tracker.bus().bus_off);
  EXPECT_FALSE(b.tracker.bus().error_passive);
  EXPECT_FALSE(b.tracker.bus().error_warning);
  EXPECT_EQ(b.tracker.bus().bus_off_events, 1u);  // the history stays
  EXPECT_EQ(b.tracker.bus().restarts, 0u);
  EXPECT_EQ(b.tracker.stats().error_frames, 1u);
}

TEST(CanTracker, ReporterPublishesPeriodicallyAndOnChange) {
  can::InventoryReporter rep(500);
  can::InventorySummary s;
  s.available = {0, 4, 2, 2};
  can::Frame f;
  ASSERT_TRUE(rep.poll(s, 0, 0, &f));  // first report at once
  can::Decoded d = can::decode(f);
  ASSERT_EQ(d.status, can::DecodeStatus::kInventoryReport);
  EXPECT_EQ(d.report.sequence, 0);
  EXPECT_EQ(d.report.generation, 0);
  EXPECT_EQ(d.report.available, s.available);
  EXPECT_FALSE(rep.poll(s, 0, 499 * kMs, &f));
  ASSERT_TRUE(rep.poll(s, 0, 500 * kMs, &f));  // periodic
  d = can::decode(f);
  EXPECT_EQ(d.report.sequence, 1);
  EXPECT_EQ(d.report.generation, 0);
  s.available[1] = 3;
  ASSERT_TRUE(rep.poll(s, 0, 510 * kMs, &f));  // on change, before the period
  d = can::decode(f);
  EXPECT_EQ(d.report.sequence, 2);
  EXPECT_EQ(d.report.generation, 1);
  EXPECT_EQ(d.report.available[1], 3);
  ASSERT_TRUE(rep.poll(s, can::kReportBusOff, 520 * kMs, &f));  // flags are part of the content
  EXPECT_EQ(can::decode(f).report.flags, can::kReportBusOff);
  EXPECT_EQ(can::decode(f).report.generation, 2);
}
