#include "inventory_cmd.hpp"

#include "commands.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "robogan/atomic_file.hpp"
#include "robogan/can/candump_log.hpp"
#include "robogan/can/limits.hpp"
#include "robogan/can/protocol.hpp"
#include "robogan/can/tracker.hpp"
#if ROBOGAN_HAVE_SOCKETCAN
#include "robogan/can/socketcan.hpp"
#endif

namespace robogan::cli {
namespace {

using nlohmann::json;
namespace can = robogan::can;

volatile sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }

char hex_digit(unsigned v) { return "0123456789ABCDEF"[v & 0xF]; }
std::string hex16(unsigned v) {
  return {'0', 'x', hex_digit(v >> 12), hex_digit(v >> 8), hex_digit(v >> 4), hex_digit(v)};
}

std::string reason_text(const can::Tracker& tracker, int id, can::Availability a, can::TimeUs now_us) {
  const can::NodeRecord& r = tracker.node(id);
  std::ostringstream s;
  switch (a) {
    case can::Availability::kAvailable: return "";
    case can::Availability::kUnknown: return "never heard";
    case can::Availability::kNoHeartbeat: s << "no heartbeat yet (emergency only)"; break;
    case can::Availability::kTimedOut:
      s << "timed out: silent " << (now_us - r.last_seen_us) / 1000 << " ms > " << tracker.config().timeout_periods
        << " x " << r.period_ms << " ms";
      break;
    case can::Availability::kFault:
      if (r.emcy_active) s << "fault: emergency " << hex16(r.emcy_code);
      else s << "fault: health reported by the module";
      break;
    case can::Availability::kNotOperational: s << "not operational: " << can::to_string(r.state); break;
    case can::Availability::kDuplicate:
      s << "duplicate node id: alive counter repeated or went back (" << r.counter_anomalies << " times)";
      break;
    case can::Availability::kConflict:
      s << "conflicting types: " << can::to_string(r.type) << " and " << can::to_string(r.other_type)
        << " on one node id";
      break;
  }
  return s.str();
}

LiveInventory snapshot(const can::Tracker& tracker, can::TimeUs now_us, const std::string& source) {
  LiveInventory inv;
  inv.source = source;
  for (int id = can::kMinNode; id <= can::kMaxNode; ++id) {
    const can::NodeRecord& r = tracker.node(id);
    if (!r.known) continue;
    const can::Availability a = tracker.availability(id, now_us);
    InventoryModule m;
    m.node = id;
    m.type = can::to_module(r.type);
    m.state = r.heartbeat_seen ? can::to_string(r.state) : "unknown";
    m.available = a == can::Availability::kAvailable;
    m.reason = reason_text(tracker, id, a, now_us);
    m.age_ms = r.heartbeat_seen ? (now_us - r.last_seen_us) / 1000 : -1;
    inv.modules.push_back(m);
  }
  inv.available = tracker.summary(now_us).available;
  return inv;
}

// Feeds a candump -L log to the tracker; *end_us is its last time stamp.
// A log is read line by line, never whole, but a field computer still refuses one that is
// larger than half a day of a busy bus, or a "line" longer than any candump -L line (CAN FD:
// 64 data bytes, 128 hex digits), before spending memory on it.
constexpr std::size_t kMaxLogLine = 512;

bool replay_into(const std::string& path, can::Tracker* tracker, can::TimeUs* end_us, std::string* error) {
  if (auto too_large = oversize_error(path, can::kMaxLogBytes, "a candump log may be")) {
    *error = *too_large;
    return false;
  }
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::string line;
  line.reserve(kMaxLogLine + 1);
  int number = 0, frames = 0;
  char first_iface[can::kInterfaceNameMax + 1] = {};
  *end_us = 0;
  while (read_line_at_most(in, kMaxLogLine, &line)) {
    ++number;
    if (line.size() > kMaxLogLine) {
      *error = path + ":" + std::to_string(number) + ": line longer than " + std::to_string(kMaxLogLine) + " characters: not a candump -L log";
      return false;
    }
    can::LogRecord rec;
    const can::LogParseStatus st = can::parse_candump_line(line.data(), line.size(), &rec);
    if (st == can::LogParseStatus::kBlank) continue;
    if (st != can::LogParseStatus::kOk) {
      std::string shown;
      for (char c : line.substr(0, 60)) shown += (c >= 0x20 && c < 0x7F) ? c : '?';
      *error = path + ":" + std::to_string(number) + ": not a candump -L line (" + can::to_string(st) + "): " + shown;
      return false;
    }
    // A `candump -L any` log holds several buses, each a robot with node ids of its own.
    if (frames == 0) std::memcpy(first_iface, rec.iface, sizeof first_iface);
    else if (std::strcmp(first_iface, rec.iface) != 0) {
      *error = path + ":" + std::to_string(number) + ": frames of " + rec.iface + " after " + first_iface +
               ": a log of one bus is needed (keep one: grep ' " + first_iface + " ' '" + path + "')";
      return false;
    }
    tracker->on_frame(rec.frame, rec.time_us);
    ++frames;
    if (rec.time_us > *end_us) *end_us = rec.time_us;
  }
  if (in.bad()) {
    *error = path + ": read error: " + std::strerror(errno);
    return false;
  }
  // An empty log is not a bus on which nothing answered: limits of zero would design an empty robot.
  if (frames == 0) {
    *error = path + ": no CAN frames in it: not a candump -L log of a bus";
    return false;
  }
  return true;
}

struct LinkInfo {
  std::string state = "up";  // up, down, gone; "log" for a replay
  unsigned long long rx_overflow_drops = 0, reconnects = 0, link_down_events = 0, reports_sent = 0;
};

// time_us is wall-clock time (the log's own in a replay); ages come from the inventory.
json to_json(const LiveInventory& inv, const can::Tracker& tracker, const LinkInfo& link, can::TimeUs wall_us) {
  json modules = json::array();
  for (const InventoryModule& m : inv.modules) {
    const can::NodeRecord& r = tracker.node(m.node);
    modules.push_back({{"node", m.node}, {"type", module_name(m.type)}, {"state", m.state},
                       {"age_ms", m.age_ms}, {"fault", r.emcy_active ? json(hex16(r.emcy_code)) : json(nullptr)},
                       {"health", can::to_string(r.health)}, {"period_ms", r.period_ms},
                       {"available", m.available}, {"reason", m.reason}});
  }
  const can::TrackerStats& st = tracker.stats();
  const can::BusState& bus = tracker.bus();
  return {{"source", inv.source},
          {"time_us", wall_us},
          {"limits", {{"leg", inv.limits().limit(Module::kLeg)}, {"wheel", inv.limits().limit(Module::kWheel)},
                      {"legwheel", inv.limits().limit(Module::kLegWheel)}}},
          {"limits_text", format_limits(inv.limits(), LimitsStyle::kCounts)},
          {"available", {{"leg", inv.available[1]}, {"wheel", inv.available[2]}, {"legwheel", inv.available[3]}}},
          {"modules", modules},
          {"bus", {{"link", link.state}, {"bus_off", bus.bus_off}, {"error_passive", bus.error_passive},
                   {"error_warning", bus.error_warning}, {"bus_off_events", bus.bus_off_events},
                   {"restarts", bus.restarts}, {"rx_overflow_drops", link.rx_overflow_drops},
                   {"link_down_events", link.link_down_events}, {"reconnects", link.reconnects},
                   {"reports_sent", link.reports_sent}}},
          {"stats", {{"frames", st.frames}, {"heartbeats", st.heartbeats}, {"emergencies", st.emergencies},
                     {"reports", st.reports}, {"error_frames", st.error_frames}, {"not_ours", st.not_ours},
                     {"foreign_heartbeats", st.foreign_heartbeats}, {"bad_length", st.bad_length},
                     {"bad_checksum", st.bad_checksum}, {"bad_field", st.bad_field},
                     {"counter_anomalies", st.counter_anomalies}, {"type_conflicts", st.type_conflicts}}}};
}

std::string to_table(const LiveInventory& inv, const can::Tracker& tracker, const LinkInfo& link) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%4s  %-8s  %-15s  %8s  %-6s  %s\n", "node", "type", "state", "age_ms", "fault",
                "status");
  s << line;
  for (const InventoryModule& m : inv.modules) {
    const can::NodeRecord& r = tracker.node(m.node);
    const std::string fault = r.emcy_active ? hex16(r.emcy_code) : "-";
    const std::string age = m.age_ms < 0 ? "-" : std::to_string(m.age_ms);
    const std::string status = m.available ? "available" : "excluded: " + m.reason;
    std::snprintf(line, sizeof line, "%4d  %-8s  %-15s  %8s  %-6s  %s\n", m.node, module_name(m.type),
                  m.state.c_str(), age.c_str(), fault.c_str(), status.c_str());
    s << line;
  }
  const can::TrackerStats& st = tracker.stats();
  const can::BusState& bus = tracker.bus();
  s << "available: leg " << int{inv.available[1]} << ", wheel " << int{inv.available[2]} << ", legwheel "
    << int{inv.available[3]} << "  (limits " << format_limits(inv.limits(), LimitsStyle::kCounts) << ")\n";
  s << inv.source << ": link " << link.state << (bus.bus_off ? ", BUS-OFF" : "")
    << (bus.error_passive ? ", error-passive" : bus.error_warning ? ", error-warning" : "") << "; frames "
    << st.frames << ", error frames " << st.error_frames << ", rx drops " << link.rx_overflow_drops << ", malformed "
    << st.bad_length + st.bad_checksum + st.bad_field << ", other " << st.not_ours + st.foreign_heartbeats << "\n";
  return s.str();
}

// Display: one inventory as the limits, JSON or a table.
struct Display {
  bool json_out = false, limits_only = false;

  void print(const LiveInventory& inv, const can::Tracker& tracker, const LinkInfo& link, can::TimeUs wall_us,
             bool redraw) const {
    std::string out;
    if (limits_only) out = format_limits(inv.limits(), LimitsStyle::kCounts) + "\n";
    else if (json_out) out = json_text(to_json(inv, tracker, link, wall_us)) + "\n";
    else out = to_table(inv, tracker, link);
    if (redraw) out = "\x1b[H\x1b[J" + out;
    std::fwrite(out.data(), 1, out.size(), stdout);
    std::fflush(stdout);
  }
};

// --watch: on a terminal, redraws in place at most every 250 ms; piped, reprints when the tracker's
// view fingerprint or the link state changes. now_us is the tracker's (monotonic) clock, wall_us
// the time printed.
class WatchView {
 public:
  WatchView(const Display& display, bool tty) : display_(display), tty_(tty) {}

  void update(const can::Tracker& tracker, const LinkInfo& link, can::TimeUs now_us, can::TimeUs wall_us,
              const std::string& source) {
    if (tty_) {
      if (now_us < next_draw_us_) return;
      display_.print(snapshot(tracker, now_us, source), tracker, link, wall_us, true);
      next_draw_us_ = now_us + 250000;
      return;
    }
    // Checked per frame, so without allocating: thousands a second on a big kit.
    const std::uint64_t view = tracker.view_fingerprint(now_us);
    if (printed_ && view == last_view_ && link.state == last_link_state_) return;
    display_.print(snapshot(tracker, now_us, source), tracker, link, wall_us, false);
    last_view_ = view;
    last_link_state_ = link.state;
    printed_ = true;
  }

 private:
  const Display& display_;
  bool tty_;
  can::TimeUs next_draw_us_ = 0;
  std::uint64_t last_view_ = 0;
  std::string last_link_state_;
  bool printed_ = false;
};

#if ROBOGAN_HAVE_SOCKETCAN
// Polling: one frame or link event, waiting at most until the tracker's next deadline or the
// reporter's next report. A lost link ends a one-shot listen; --watch (keep) waits for it.
// Times are CLOCK_MONOTONIC, the clock of the link's frame times.
void poll_bus(can::CanLink& bus, can::Tracker& tracker, const can::InventoryReporter* reporter, bool keep,
              const std::string& iface) {
  const can::TimeUs now_us = can::monotonic_now_us();
  int wait_ms = 50;
  if (const can::TimeUs d = tracker.next_deadline_us(now_us)) wait_ms = can::poll_wait_ms(now_us, d, wait_ms);
  // A report is due only while the link is up (none is sent while down, so its time stays past):
  // counted while down it made every wait 0 ms, a busy loop until the interface came back.
  if (reporter && bus.state() == can::LinkState::kUp) wait_ms = can::poll_wait_ms(now_us, reporter->next_due_us(), wait_ms);
  can::Frame frame;
  can::TimeUs t_us = 0;
  switch (bus.poll(&frame, &t_us, wait_ms)) {
    case can::LinkEvent::kFrame: tracker.on_frame(frame, t_us); break;
    case can::LinkEvent::kDown:
    case can::LinkEvent::kGone:
      if (!keep) throw Failure(iface + ": " + (bus.state() == can::LinkState::kGone ? "interface removed" : "interface went down"));
      break;
    case can::LinkEvent::kError:
      throw Failure(iface + ": receive failed: " + std::strerror(bus.last_errno()));
    case can::LinkEvent::kReconnected: tracker.on_link_reconnected(); break;
    case can::LinkEvent::kNone: break;
  }
}

// Publishing: the inventory report (0x6A0) when due, flagging bus errors new since the last one.
class ReportPublisher {
 public:
  explicit ReportPublisher(int period_ms) : reporter_(period_ms) {}
  const can::InventoryReporter& reporter() const { return reporter_; }

  // True when a report went out.
  bool publish(can::CanLink& bus, const can::Tracker& tracker, can::TimeUs now_us) {
    if (bus.state() != can::LinkState::kUp) return false;
    const std::uint64_t bus_errors = tracker.stats().error_frames + bus.stats().rx_overflow_drops;
    std::uint8_t flags = bus_errors != seen_bus_errors_ ? can::kReportBusErrors : 0;
    if (tracker.bus().bus_off) flags |= can::kReportBusOff;
    can::Frame out;
    if (!reporter_.poll(tracker.summary(now_us), flags, now_us, &out)) return false;
    seen_bus_errors_ = bus_errors;
    return bus.send(out) == can::CanStatus::kOk;
  }

 private:
  can::InventoryReporter reporter_;
  std::uint64_t seen_bus_errors_ = 0;
};
#endif

struct Cmd {
  std::string iface, replay;
  bool watch = false, report = false;
  Display display;
  InventoryOptions options;
  int report_period_ms = 500, duration_ms = 0;

  void run() const {
    if (iface.empty() == replay.empty()) throw UsageError("inventory: give one of --iface IFACE or --replay FILE");
    if (!replay.empty() && (watch || report)) throw UsageError("inventory: --watch and --report need --iface");
    if (!replay.empty()) return run_replay();
    run_live();
  }

  void run_replay() const {
    can::Tracker tracker(options.tracker);
    can::TimeUs end_us = 0;
    std::string error;
    if (!replay_into(replay, &tracker, &end_us, &error)) throw Failure(error);
    LinkInfo link;
    link.state = "log";
    display.print(snapshot(tracker, end_us, replay), tracker, link, end_us, false);  // the log's own clock
  }

  void run_live() const {
#if ROBOGAN_HAVE_SOCKETCAN
    can::CanLink bus;
    const can::CanStatus opened = bus.open(iface.c_str(), {});
    if (opened != can::CanStatus::kOk) {
      std::string msg = iface + ": " + can::to_string(opened);
      if (opened == can::CanStatus::kSystemError) msg += std::string(" (") + std::strerror(bus.last_errno()) + ")";
      throw Failure(msg);
    }
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    can::Tracker tracker(options.tracker);
    ReportPublisher publisher(report_period_ms);
    LinkInfo link;
    WatchView view(display, watch && !display.json_out && !display.limits_only && ::isatty(STDOUT_FILENO));
    // The tracker, the reporter and the duration run on CLOCK_MONOTONIC, which a step of the wall
    // clock (NTP setting a board without a clock battery) leaves alone; the wall clock is printed.
    const can::TimeUs start_us = can::monotonic_now_us();
    const can::TimeUs end_us =
        watch ? (duration_ms > 0 ? start_us + duration_ms * 1000LL : 0) : start_us + options.listen_ms * 1000LL;
    for (;;) {
      poll_bus(bus, tracker, report ? &publisher.reporter() : nullptr, watch, iface);
      const can::TimeUs now_us = can::monotonic_now_us();
      const can::SocketStats& ss = bus.stats();
      link.state = can::to_string(bus.state());
      link.rx_overflow_drops = ss.rx_overflow_drops;
      link.reconnects = ss.reconnects;
      link.link_down_events = ss.link_down_events;
      if (report && publisher.publish(bus, tracker, now_us)) ++link.reports_sent;
      if (watch) view.update(tracker, link, now_us, can::realtime_now_us(), iface);
      if (g_stop || (end_us && now_us >= end_us)) {
        if (!watch) display.print(snapshot(tracker, now_us, iface), tracker, link, can::realtime_now_us(), false);
        return;
      }
    }
#else
    throw Failure(iface + ": this build has no SocketCAN (Linux only); use --replay FILE.log");
#endif
  }
};

}  // namespace

std::vector<InventoryModule> LiveInventory::excluded() const {
  std::vector<InventoryModule> out;
  for (const InventoryModule& m : modules)
    if (!m.available) out.push_back(m);
  return out;
}

bool read_inventory_log(const std::string& path, const InventoryOptions& options, LiveInventory* out,
                        std::string* error) {
  can::Tracker tracker(options.tracker);
  can::TimeUs end_us = 0;
  if (!replay_into(path, &tracker, &end_us, error)) return false;
  *out = snapshot(tracker, end_us, path);
  return true;
}

bool read_live_inventory(const std::string& iface, const InventoryOptions& options, LiveInventory* out,
                         std::string* error) {
#if ROBOGAN_HAVE_SOCKETCAN
  can::CanSocket bus;
  const can::CanStatus opened = bus.open(iface.c_str(), {});
  if (opened != can::CanStatus::kOk) {
    *error = iface + ": " + can::to_string(opened);
    return false;
  }
  can::Tracker tracker(options.tracker);
  const can::TimeUs end_us = can::monotonic_now_us() + options.listen_ms * 1000LL;  // the frames' clock
  for (can::TimeUs now_us = can::monotonic_now_us(); now_us < end_us; now_us = can::monotonic_now_us()) {
    can::Frame frame;
    can::TimeUs t_us = 0;
    const can::CanStatus st = bus.receive(&frame, &t_us, static_cast<int>((end_us - now_us) / 1000) + 1);
    if (st == can::CanStatus::kOk) tracker.on_frame(frame, t_us);
    else if (st != can::CanStatus::kTimeout) {
      *error = iface + ": " + can::to_string(st);
      return false;
    }
  }
  *out = snapshot(tracker, can::monotonic_now_us(), iface);
  return true;
#else
  (void)options;
  (void)out;
  *error = iface + ": this build has no SocketCAN (Linux only)";
  return false;
#endif
}

void register_inventory_command(CLI::App& app) {
  auto cmd = std::make_shared<Cmd>();
  CLI::App* sub = app.add_subcommand("inventory", "modules heard on the CAN bus (or in a candump -L log)");
  sub->add_option("--iface", cmd->iface, "SocketCAN interface to listen on, e.g. can0");
  auto* replay = sub->add_option("--replay", cmd->replay, "candump -L log to replay instead of a live bus");
  auto* watch_flag = sub->add_flag("--watch", cmd->watch, "keep listening: redraw in place on a terminal, reprint on changes when piped");
  auto* json_flag = sub->add_flag("--json", cmd->display.json_out, "JSON (one object per line with --watch)");
  sub->add_flag("--limits", cmd->display.limits_only, "print only the design limits, e.g. leg=4,wheel=2,legwheel=2 (the JSON holds them too)")
      ->excludes(json_flag);
  auto* report_flag = sub->add_flag("--report", cmd->report, "publish the inventory report (0x6A0) periodically and on change");
  sub->add_option("--report-period-ms", cmd->report_period_ms, "with --report: period of the inventory report")
      ->check(CLI::Range(50, 10000))
      ->needs(report_flag);
  sub->add_option("--listen-ms", cmd->options.listen_ms, "without --watch: listen this long, then print")
      ->check(CLI::Range(1, 600000))
      ->excludes(watch_flag)
      ->excludes(replay);
  sub->add_option("--duration-ms", cmd->duration_ms, "with --watch: stop after this long (0 = until interrupted)")
      ->check(CLI::Range(0, 86400000))
      ->needs(watch_flag);
  sub->add_option("--timeout-periods", cmd->options.tracker.timeout_periods,
                  "a module unseen for this many heartbeat periods is unavailable")
      ->check(CLI::Range(1, 100));
  sub->callback([cmd] { cmd->run(); });
}

}  // namespace robogan::cli
