// The module inventory: one fixed slot per CANopen node id (1..127), fed with decoded frames.
// A module is available only while it is heard (a heartbeat within timeout_periods of its
// period), operational, not in fault, and its node id is not under suspicion: an alive counter
// that repeats or runs backwards without a boot-up (two modules on one id) or a second module
// type on one id makes the node untrusted until hold_periods pass without new evidence.
// C++17, allocation-free (sizeof(Tracker) is all its memory), no exceptions or RTTI.
#pragma once

#include <array>
#include <cstdint>

#include "robogan/can/frame.hpp"
#include "robogan/can/protocol.hpp"

namespace robogan::can {

struct TrackerConfig {
  int timeout_periods = 3;  // unseen for more than this many of its periods -> unavailable
  int hold_periods = 20;    // a duplicate/conflict suspicion lasts this many of the slowest period heard on the id after its last evidence
                            // (one kMaxPeriodMs when none was heard: evidence from emergencies only)
};

enum class Availability : std::uint8_t {
  kAvailable,
  kUnknown,          // never heard
  kNoHeartbeat,      // only an emergency was heard so far
  kTimedOut,
  kFault,            // active emergency or health = fault
  kNotOperational,   // stopped, pre-operational or booting
  kDuplicate,        // more than one module answers on this node id
  kConflict,         // this node id announced two module types
};
const char* to_string(Availability a);

struct NodeRecord {
  bool known = false;
  bool heartbeat_seen = false;
  ModuleType type = ModuleType::kLeg;
  ModuleType other_type = ModuleType::kLeg;  // the conflicting type, when suspicion == kConflict
  NmtState state = NmtState::kBootUp;
  Health health = Health::kOk;
  bool emcy_active = false;
  Availability suspicion = Availability::kAvailable;  // kDuplicate, kConflict or kAvailable (none)
  std::uint8_t last_counter = 0;
  std::uint16_t period_ms = 0;
  std::uint16_t suspicion_period_ms = 0;  // the slowest period heard while suspected: the hold's unit (0: none heard)
  std::uint16_t emcy_code = 0;
  std::uint8_t emcy_register = 0;
  TimeUs first_seen_us = 0;
  TimeUs last_seen_us = 0;        // last heartbeat
  TimeUs last_suspicion_us = 0;   // last duplicate/conflict evidence
  std::uint32_t heartbeats = 0;
  std::uint32_t emergencies = 0;
  std::uint32_t counter_anomalies = 0;
};

struct BusState {
  bool bus_off = false;
  bool error_passive = false;
  bool error_warning = false;
  std::uint64_t bus_off_events = 0;
  std::uint64_t restarts = 0;
  std::uint64_t controller_overflows = 0;
};

struct TrackerStats {
  std::uint64_t frames = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t emergencies = 0;
  std::uint64_t reports = 0;         // inventory reports from another field computer
  std::uint64_t error_frames = 0;
  std::uint64_t not_ours = 0;
  std::uint64_t foreign_heartbeats = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t bad_checksum = 0;
  std::uint64_t bad_field = 0;
  std::uint64_t counter_anomalies = 0;
  std::uint64_t type_conflicts = 0;
};

// Available modules per type, indexed by ModuleType (index 0 unused).
using TypeCounts = std::array<std::uint8_t, kTypeCount>;

struct InventorySummary {
  TypeCounts available{};
  std::uint8_t known = 0;
  std::uint8_t excluded = 0;  // known but unavailable
  bool duplicate = false;
  bool conflict = false;
  friend bool operator==(const InventorySummary& a, const InventorySummary& b) {
    return a.available == b.available && a.known == b.known && a.excluded == b.excluded &&
           a.duplicate == b.duplicate && a.conflict == b.conflict;
  }
  friend bool operator!=(const InventorySummary& a, const InventorySummary& b) { return !(a == b); }
};

class Tracker {
 public:
  explicit Tracker(TrackerConfig config = {}) : config_(config) {}

  // Feeds one frame received at time_us (kernel or log timestamp). Never fails.
  DecodeStatus on_frame(const Frame& frame, TimeUs time_us);

  Availability availability(int node, TimeUs now_us) const;
  // A record for node ids outside 1..127 is the empty one.
  const NodeRecord& node(int id) const;
  InventorySummary summary(TimeUs now_us) const;
  // A hash (FNV-1a's step on 64-bit words) of what a display of the inventory shows: per node
  // heard its availability, NMT state (none before a heartbeat), type, the other type of a
  // conflict, health, period and active emergency code, and the bus-off, error-passive and
  // error-warning flags. Not ages or counters: equal while plain heartbeats keep coming, so a
  // watcher compares it per frame and rebuilds its view only on a change.
  std::uint64_t view_fingerprint(TimeUs now_us) const;
  // The link was lost and is back (CanLink's kReconnected): the controller restarted with the
  // interface, so bus-off and error states are cleared as a CAN_ERR_RESTARTED frame clears them.
  void on_link_reconnected();
  // Time at which a node's availability next changes without new frames (a timeout or the end of
  // a suspicion), or 0 when none is pending; lets a caller sleep exactly until then.
  TimeUs next_deadline_us(TimeUs now_us) const;

  const TrackerStats& stats() const { return stats_; }
  const BusState& bus() const { return bus_; }
  const TrackerConfig& config() const { return config_; }

 private:
  void on_heartbeat(const Heartbeat& hb, TimeUs t);
  void on_emergency(const Emergency& em, TimeUs t);
  void on_error_frame(const Frame& f);
  void suspect(NodeRecord& r, Availability kind, TimeUs t, std::uint16_t period_ms);
  TimeUs timeout_us(const NodeRecord& r) const;
  TimeUs hold_us(const NodeRecord& r) const;
  bool gone(const NodeRecord& r, TimeUs t) const;  // silent past its timeout: another module may take the id
  void replace(NodeRecord& r);

  TrackerConfig config_;
  std::array<NodeRecord, kMaxNode + 1> nodes_{};
  TrackerStats stats_;
  BusState bus_;
};

// Publishes the inventory report: every period_ms, and at once when the summary changes.
class InventoryReporter {
 public:
  explicit InventoryReporter(int period_ms = 500) : period_us_(static_cast<TimeUs>(period_ms) * 1000) {}
  // Returns true and fills *frame when a report is due at now_us.
  bool poll(const InventorySummary& summary, std::uint8_t extra_flags, TimeUs now_us, Frame* frame);
  TimeUs next_due_us() const { return next_due_us_; }
  std::uint8_t sequence() const { return sequence_; }
  std::uint8_t generation() const { return generation_; }

 private:
  TimeUs period_us_;
  TimeUs next_due_us_ = 0;
  bool started_ = false;
  InventorySummary last_{};
  std::uint8_t last_flags_ = 0;
  std::uint8_t sequence_ = 0;
  std::uint8_t generation_ = 0;
};

}  // namespace robogan::can
