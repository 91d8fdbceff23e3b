#include <poll.h>
#include <unistd.h>

#include <iostream>
#include <stdexcept>

#include "drivers.hpp"
#include "robogan/can/socketcan.hpp"
#include "robogan/cli_errors.hpp"

namespace robogan::kit {

namespace {

// Sends on the link; a lost link is logged once until it is back.
class LinkSink : public FrameSink {
 public:
  explicit LinkSink(can::CanLink& link) : link_(link) {}
  bool send(const can::Frame& frame, TimeUs) override {
    const can::CanStatus s = link_.send(frame);
    if (s == can::CanStatus::kOk || s == can::CanStatus::kTxQueueFull) return s == can::CanStatus::kOk;
    lost(std::string(can::to_string(s)));
    return false;
  }
  void lost(const std::string& why) {
    if (!lost_) log_event(can::monotonic_now_us(), std::string(link_.iface()) + ": " + why + "; retrying");
    lost_ = true;
  }
  void up() {
    log_event(can::monotonic_now_us(), std::string(link_.iface()) + ": link up");
    lost_ = false;
  }

 private:
  can::CanLink& link_;
  bool lost_ = false;
};

// Runs the complete stdin lines in *pending; false after quit.
bool run_stdin_lines(Kit& kit, std::string* pending) {
  for (std::size_t nl; (nl = pending->find('\n')) != std::string::npos;) {
    const std::string line = pending->substr(0, nl);
    pending->erase(0, nl + 1);
    try {
      const std::optional<Command> c = parse_command(line);
      if (!c) continue;
      if (c->verb == Verb::kSleep) {
        ::poll(nullptr, 0, static_cast<int>(c->value));
        continue;
      }
      if (c->verb != Verb::kQuit && !kit.has_node(c->node))
        throw std::invalid_argument(std::string(to_string(c->verb)) + ": node " + std::to_string(c->node) + " is not in the kit");
      if (!kit.apply(*c, can::monotonic_now_us())) return false;
    } catch (const std::invalid_argument& e) {
      std::cerr << "robogan-kit: stdin: " << e.what() << "\n";
    }
  }
  return true;
}

}  // namespace

void run_live(const Setup& setup) {
  can::CanLink link;
  const can::CanStatus opened = link.open(setup.iface.c_str(), {false, false});
  if (opened != can::CanStatus::kOk) throw cli::Failure(setup.iface + ": " + can::to_string(opened));
  link.set_retry_ms(setup.period_ms);
  // Schedule on CLOCK_MONOTONIC: on the wall clock a step back of an hour (NTP setting a board
  // without a clock battery) stopped every heartbeat for that hour.
  set_event_clocks(&can::monotonic_now_us, &can::realtime_now_us);
  const TimeUs start_us = can::monotonic_now_us();
  LinkSink sink(link);
  Kit kit(setup, start_us, sink);
  catch_stop_signals();
  log_event(start_us, start_text(setup));

  const TimeUs end_us = setup.duration_ms ? start_us + setup.duration_ms * 1000LL : 0;
  Script script(setup.script, start_us);
  bool read_stdin = setup.script_path.empty();
  std::string pending;
  while (!stop_requested()) {
    TimeUs now_us = can::monotonic_now_us();
    if (!script.run_due(kit, now_us)) return;
    const TimeUs next_us = kit.tick(now_us);
    if (end_us && now_us >= end_us) return;
    // Drives link-loss detection and reconnection (a send-only socket still sees ENETDOWN).
    can::Frame ignored;
    TimeUs t_us;
    const can::LinkEvent ev = link.poll(&ignored, &t_us, 0);
    if (ev == can::LinkEvent::kReconnected) sink.up();
    else if (ev == can::LinkEvent::kDown || ev == can::LinkEvent::kGone)
      sink.lost(ev == can::LinkEvent::kGone ? "link gone" : "link down");
    now_us = can::monotonic_now_us();
    TimeUs wake_us = script.wake(next_us);
    if (end_us && end_us < wake_us) wake_us = end_us;
    if (link.state() != can::LinkState::kUp && now_us + 20000 < wake_us) wake_us = now_us + 20000;
    const int wait_ms = wake_us > now_us ? static_cast<int>((wake_us - now_us + 999) / 1000) : 0;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, read_stdin ? 1 : 0, wait_ms) > 0 && (p.revents & (POLLIN | POLLHUP))) {
      char buf[512];
      const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
      if (n <= 0) {
        read_stdin = false;  // EOF: keep running, stop reading
        continue;
      }
      pending.append(buf, static_cast<std::size_t>(n));
      if (!run_stdin_lines(kit, &pending)) return;
    }
  }
}

}  // namespace robogan::kit
