// SocketCAN transport (Linux only; CMake builds it when linux/can.h exists and defines
// ROBOGAN_HAVE_SOCKETCAN=1). A raw CAN socket bound to one interface: kernel filters for the
// protocol's identifiers, error frames enabled and counted, non-blocking with poll timeouts,
// kernel receive timestamps (SO_TIMESTAMP, on the wall clock, converted to CLOCK_MONOTONIC), kernel receive-queue drops
// (SO_RXQ_OVFL).
// CanLink adds loss detection (interface down, interface removed) and reconnection.
// C++17, allocation-free, no exceptions or RTTI.
#pragma once

#include <cstdint>

#include "robogan/can/frame.hpp"

namespace robogan::can {

enum class CanStatus : std::uint8_t {
  kOk,
  kTimeout,
  kBadName,           // empty or longer than 15 characters
  kNoSuchInterface,
  kNotCanInterface,
  kInterfaceDown,
  kNoKernelSupport,   // socket(AF_CAN) refused: the kernel has no CAN / CAN_RAW
  kTxQueueFull,
  kClosed,
  kSystemError,       // see CanSocket::last_errno()
};
// "no such CAN interface", "interface is down", ...
const char* to_string(CanStatus s);

struct SocketStats {
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t rx_overflow_drops = 0;  // frames the kernel dropped from our receive queue
  std::uint64_t tx_queue_full = 0;      // sends refused with ENOBUFS
  std::uint64_t link_down_events = 0;
  std::uint64_t reconnects = 0;
};

// Checks that iface exists, is a CAN interface and is up (kOk), without opening a CAN socket.
CanStatus probe_interface(const char* iface);

// CLOCK_REALTIME in microseconds: the clock of SO_TIMESTAMP and of logs, for display only. It
// steps (NTP setting a board without a clock battery), so no timeout is measured on it.
TimeUs realtime_now_us();
// CLOCK_MONOTONIC in microseconds: the clock of received frames' times, timeouts and retries.
TimeUs monotonic_now_us();

// A frame older than this at read time is taken as received at the read: its realtime stamp
// and the clock read after it straddle a step of the realtime clock.
inline constexpr TimeUs kMaxReceiveAgeUs = 1000000;
// The kernel's realtime receive stamp as a monotonic time: the frame's age when read (realtime
// now minus the stamp) before the monotonic clock read then. An age below 0 or above
// kMaxReceiveAgeUs is a clock step, not an age.
inline TimeUs monotonic_receive_us(TimeUs stamp_realtime_us, TimeUs realtime_now, TimeUs monotonic_now) {
  const TimeUs age = realtime_now - stamp_realtime_us;
  return age >= 0 && age <= kMaxReceiveAgeUs ? monotonic_now - age : monotonic_now;
}

// A poll's timeout in ms to wait for due_us, at most max_ms: rounded up, so a wait never ends
// before its deadline (rounded down, a deadline 0.9 ms away was waited for by 0 ms polls, a spin).
inline int poll_wait_ms(TimeUs now_us, TimeUs due_us, int max_ms) {
  const TimeUs ms = due_us <= now_us ? 0 : (due_us - now_us + 999) / 1000;
  return ms < max_ms ? static_cast<int>(ms) : max_ms;
}

class CanSocket {
 public:
  struct Options {
    bool receive = true;       // false: a send-only socket (no receive filters match)
    bool error_frames = true;  // deliver all error-frame classes
  };
  CanSocket() = default;
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  // Opens and binds; statistics survive a re-open.
  CanStatus open(const char* iface, Options options);
  void close();
  bool is_open() const { return fd_ >= 0; }
  // Waits up to timeout_ms (0 = do not wait). kOk with the frame and its kernel timestamp on
  // CLOCK_MONOTONIC (monotonic_now_us's clock).
  CanStatus receive(Frame* frame, TimeUs* time_us, int timeout_ms);
  CanStatus send(const Frame& frame);
  int last_errno() const { return errno_; }
  const SocketStats& stats() const { return stats_; }
  SocketStats& stats() { return stats_; }

 private:
  int fd_ = -1;
  int errno_ = 0;
  std::uint32_t last_overflow_ = 0;
  SocketStats stats_;
};

enum class LinkState : std::uint8_t { kUp, kDown, kGone };
enum class LinkEvent : std::uint8_t { kNone, kFrame, kDown, kGone, kReconnected, kError };
const char* to_string(LinkState s);

class CanLink {
 public:
  // The first open must succeed (a clear status otherwise); later losses are handled by poll().
  CanStatus open(const char* iface, CanSocket::Options options);
  // Waits up to timeout_ms. kFrame: *frame and *time_us (CLOCK_MONOTONIC) filled. kNone: nothing happened.
  // kDown / kGone: reported once when the link is lost; then every retry_ms the interface is
  // probed and, once it is back and up, the socket is re-opened (kReconnected).
  LinkEvent poll(Frame* frame, TimeUs* time_us, int timeout_ms);
  CanStatus send(const Frame& frame);
  LinkState state() const { return state_; }
  const char* iface() const { return name_; }
  const SocketStats& stats() const { return socket_.stats(); }
  int last_errno() const { return socket_.last_errno(); }
  void set_retry_ms(int ms) { retry_ms_ = ms; }

 private:
  LinkEvent lose(CanStatus why);
  CanSocket socket_;
  CanSocket::Options options_;
  char name_[16] = {};
  LinkState state_ = LinkState::kGone;
  int retry_ms_ = 100;
  TimeUs next_retry_us_ = 0;
};

}  // namespace robogan::can
