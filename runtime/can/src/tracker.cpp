#include "robogan/can/tracker.hpp"

#include <algorithm>

namespace robogan::can {
namespace {

const NodeRecord kEmptyRecord{};
bool in_range(int node) { return node >= kMinNode && node <= kMaxNode; }

}  // namespace

const char* to_string(Availability a) {
  switch (a) {
    case Availability::kAvailable: return "available";
    case Availability::kUnknown: return "unknown";
    case Availability::kNoHeartbeat: return "no heartbeat";
    case Availability::kTimedOut: return "timed out";
    case Availability::kFault: return "fault";
    case Availability::kNotOperational: return "not operational";
    case Availability::kDuplicate: return "duplicate node id";
    case Availability::kConflict: return "conflicting types";
  }
  return "?";
}

TimeUs Tracker::timeout_us(const NodeRecord& r) const {
  return static_cast<TimeUs>(config_.timeout_periods) * r.period_ms * 1000;
}

TimeUs Tracker::hold_us(const NodeRecord& r) const {
  // Evidence from emergencies alone carries no period: held for the slowest period a module may
  // announce rather than for none (0 ms, so the suspicion never showed).
  if (r.suspicion_period_ms == 0) return static_cast<TimeUs>(kMaxPeriodMs) * 1000;
  return static_cast<TimeUs>(config_.hold_periods) * r.suspicion_period_ms * 1000;
}

bool Tracker::gone(const NodeRecord& r, TimeUs t) const { return r.heartbeat_seen && t - r.last_seen_us > timeout_us(r); }

void Tracker::replace(NodeRecord& r) {
  // A different module now holds the id; forget the old one (the caller records the new one as
  // first heard), but not a suspicion still held.
  const NodeRecord old = r;
  r = NodeRecord{};
  r.suspicion = old.suspicion;
  r.suspicion_period_ms = old.suspicion_period_ms;
  r.last_suspicion_us = old.last_suspicion_us;
}

DecodeStatus Tracker::on_frame(const Frame& frame, TimeUs time_us) {
  ++stats_.frames;
  const Decoded d = decode(frame);
  switch (d.status) {
    case DecodeStatus::kHeartbeat: on_heartbeat(d.heartbeat, time_us); break;
    case DecodeStatus::kEmergency: on_emergency(d.emergency, time_us); break;
    case DecodeStatus::kInventoryReport: ++stats_.reports; break;
    case DecodeStatus::kErrorFrame: on_error_frame(frame); break;
    case DecodeStatus::kNotOurs: ++stats_.not_ours; break;
    case DecodeStatus::kForeignHeartbeat: ++stats_.foreign_heartbeats; break;
    case DecodeStatus::kBadLength: ++stats_.bad_length; break;
    case DecodeStatus::kBadChecksum: ++stats_.bad_checksum; break;
    case DecodeStatus::kBadField: ++stats_.bad_field; break;
  }
  return d.status;
}

void Tracker::suspect(NodeRecord& r, Availability kind, TimeUs t, std::uint16_t period_ms) {
  const bool held = r.suspicion != Availability::kAvailable && t - r.last_suspicion_us < hold_us(r);
  // A conflict outranks a duplicate while it is held.
  if (!(held && r.suspicion == Availability::kConflict)) r.suspicion = kind;
  // Held for the slowest period heard on the id: two modules at 10 ms and 1 s give evidence about
  // once a second, so 20 of the fast periods would trust them most of the time.
  r.suspicion_period_ms = std::max({held ? r.suspicion_period_ms : std::uint16_t{0}, r.period_ms, period_ms});
  r.last_suspicion_us = t;
}

void Tracker::on_heartbeat(const Heartbeat& hb, TimeUs t) {
  ++stats_.heartbeats;
  NodeRecord& r = nodes_[hb.node];
  const bool back = gone(r, t);
  if (!r.known || !r.heartbeat_seen || back) {
    if (r.known && r.type != hb.type) {
      if (!r.heartbeat_seen) {
        // An emergency announced another type before the first heartbeat. The heartbeat's type is
        // the one kept (PROTOCOL.md): only a heartbeat says which module lives on the id, and a
        // lone emergency's type kept instead would never give way to it.
        ++stats_.type_conflicts;
        r.other_type = r.type;
        suspect(r, Availability::kConflict, t, hb.period_ms);
      } else {
        replace(r);  // silent long enough to be gone
      }
    }
    if (!r.known) r.first_seen_us = t;
    r.known = true;
    r.heartbeat_seen = true;
    r.type = hb.type;
  } else if (hb.type != r.type) {
    ++stats_.type_conflicts;
    r.other_type = hb.type;
    suspect(r, Availability::kConflict, t, hb.period_ms);
    return;  // neither announcement is trusted; the record keeps the first module's state
  } else if (hb.state != NmtState::kBootUp) {
    // A new period alone is a reconfiguration (CANopen 1017h needs no reboot): the timeout follows it.
    const std::uint8_t step = static_cast<std::uint8_t>(hb.counter - r.last_counter);
    if (step == 0 || step > 128) {
      ++stats_.counter_anomalies;
      ++r.counter_anomalies;
      suspect(r, Availability::kDuplicate, t, hb.period_ms);
    }
  }
  if (hb.state == NmtState::kBootUp) r.emcy_active = false;  // a restart clears an emergency
  r.state = hb.state;
  r.health = hb.health;
  r.period_ms = hb.period_ms;
  r.last_counter = hb.counter;
  if (t > r.last_seen_us) r.last_seen_us = t;
  ++r.heartbeats;
}

void Tracker::on_emergency(const Emergency& em, TimeUs t) {
  ++stats_.emergencies;
  NodeRecord& r = nodes_[em.node];
  // Another type from a module silent past its timeout is its replacement speaking first (a
  // module may report a fault before its boot-up), as on the heartbeat path: not a conflict.
  if (r.known && em.type != r.type && gone(r, t)) replace(r);
  if (!r.known) {
    r.known = true;
    r.type = em.type;
    r.first_seen_us = t;
  } else if (em.type != r.type) {
    ++stats_.type_conflicts;
    r.other_type = em.type;
    suspect(r, Availability::kConflict, t, r.period_ms);
    return;
  }
  ++r.emergencies;
  r.emcy_active = em.code != 0;
  if (em.code != 0) {
    r.emcy_code = em.code;
    r.emcy_register = em.error_register;
  }
}

void Tracker::on_error_frame(const Frame& f) {
  ++stats_.error_frames;
  if (f.id & err::kBusOff) {
    if (!bus_.bus_off) ++bus_.bus_off_events;
    bus_.bus_off = true;
  }
  if (f.id & err::kController) {
    const std::uint8_t c = f.data[1];
    if (c & (err::kCtrlRxOverflow | err::kCtrlTxOverflow)) ++bus_.controller_overflows;
    if (c & (err::kCtrlRxPassive | err::kCtrlTxPassive)) bus_.error_passive = true;
    if (c & (err::kCtrlRxWarning | err::kCtrlTxWarning)) bus_.error_warning = true;
    if (c & err::kCtrlActive) bus_.error_passive = bus_.error_warning = false;
  }
  if (f.id & err::kRestarted) {
    bus_.bus_off = bus_.error_passive = bus_.error_warning = false;
    ++bus_.restarts;
  }
}

void Tracker::on_link_reconnected() {
  // An interface brought down and up again restarts its controller error-active, and no
  // CAN_ERR_RESTARTED frame says so; the event counters stay.
  bus_.bus_off = bus_.error_passive = bus_.error_warning = false;
}

const NodeRecord& Tracker::node(int id) const { return in_range(id) ? nodes_[id] : kEmptyRecord; }

Availability Tracker::availability(int id, TimeUs now_us) const {
  if (!in_range(id) || !nodes_[id].known) return Availability::kUnknown;
  const NodeRecord& r = nodes_[id];
  if (!r.heartbeat_seen) return Availability::kNoHeartbeat;
  if (r.suspicion != Availability::kAvailable && now_us - r.last_suspicion_us < hold_us(r)) return r.suspicion;
  if (now_us - r.last_seen_us > timeout_us(r)) return Availability::kTimedOut;
  if (r.emcy_active || r.health == Health::kFault) return Availability::kFault;
  if (r.state != NmtState::kOperational) return Availability::kNotOperational;
  return Availability::kAvailable;
}

InventorySummary Tracker::summary(TimeUs now_us) const {
  InventorySummary s;
  for (int id = kMinNode; id <= kMaxNode; ++id) {
    const NodeRecord& r = nodes_[id];
    if (!r.known) continue;
    ++s.known;
    const Availability a = availability(id, now_us);
    if (a == Availability::kAvailable) {
      ++s.available[static_cast<int>(r.type)];
    } else {
      ++s.excluded;
      s.duplicate = s.duplicate || a == Availability::kDuplicate;
      s.conflict = s.conflict || a == Availability::kConflict;
    }
  }
  return s;
}

std::uint64_t Tracker::view_fingerprint(TimeUs now_us) const {
  // FNV-1a's step on a 64-bit word rather than per byte (one multiply a node, not eight), with a
  // xor-shift so that high bits reach the low ones. Each step is a bijection of h, so a change
  // of a single word always changes the result.
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&h](std::uint64_t v) {
    h = (h ^ v) * 1099511628211ull;
    h ^= h >> 29;
  };
  for (int id = kMinNode; id <= kMaxNode; ++id) {
    const NodeRecord& r = nodes_[id];
    if (!r.known) continue;
    const Availability a = availability(id, now_us);
    // One word a node. The code is shown only while active, the other type only in a conflict's reason.
    const auto at = [](auto v, int shift) { return static_cast<std::uint64_t>(v) << shift; };
    mix(at(id, 0) | at(a, 8) | at(r.heartbeat_seen ? static_cast<int>(r.state) : 0xFF, 12) | at(r.type, 20) |
        at(a == Availability::kConflict ? static_cast<int>(r.other_type) : 0, 22) | at(r.health, 24) |
        at(r.emcy_active, 26) | at(r.period_ms, 27) | at(r.emcy_active ? r.emcy_code : 0, 43));
  }
  mix(static_cast<std::uint64_t>(bus_.bus_off) | static_cast<std::uint64_t>(bus_.error_passive) << 1 |
      static_cast<std::uint64_t>(bus_.error_warning) << 2);
  return h;
}

TimeUs Tracker::next_deadline_us(TimeUs now_us) const {
  TimeUs next = 0;
  auto consider = [&](TimeUs t) {
    if (t > now_us && (next == 0 || t < next)) next = t;
  };
  for (int id = kMinNode; id <= kMaxNode; ++id) {
    const NodeRecord& r = nodes_[id];
    if (!r.heartbeat_seen) continue;
    consider(r.last_seen_us + timeout_us(r) + 1);
    if (r.suspicion != Availability::kAvailable) consider(r.last_suspicion_us + hold_us(r));
  }
  return next;
}

bool InventoryReporter::poll(const InventorySummary& s, std::uint8_t extra_flags, TimeUs now_us, Frame* frame) {
  const std::uint8_t flags = static_cast<std::uint8_t>(
      ((s.duplicate ? kReportDuplicate : 0) | (s.conflict ? kReportConflict : 0) | extra_flags) & kReportFlagMask);
  const bool changed = !started_ || s != last_ || flags != last_flags_;
  if (!changed && now_us < next_due_us_) return false;
  if (started_ && changed) ++generation_;
  started_ = true;
  last_ = s;
  last_flags_ = flags;
  InventoryReport r;
  r.sequence = sequence_++;
  r.generation = generation_;
  for (int t = 1; t < kTypeCount; ++t) r.available[t] = s.available[t] > kMaxNode ? kMaxNode : s.available[t];
  r.excluded = s.excluded > kMaxNode ? kMaxNode : s.excluded;
  r.flags = flags;
  *frame = encode(r);
  next_due_us_ = now_us + period_us_;
  return true;
}

}  // namespace robogan::can
