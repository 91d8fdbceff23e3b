#include "robogan/can/socketcan.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if_arp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <cstring>

#include "robogan/can/protocol.hpp"

namespace robogan::can {

static_assert(err::kTxTimeout == CAN_ERR_TX_TIMEOUT && err::kLostArbitration == CAN_ERR_LOSTARB &&
              err::kController == CAN_ERR_CRTL && err::kProtocol == CAN_ERR_PROT &&
              err::kTransceiver == CAN_ERR_TRX && err::kNoAck == CAN_ERR_ACK && err::kBusOff == CAN_ERR_BUSOFF &&
              err::kBusError == CAN_ERR_BUSERROR && err::kRestarted == CAN_ERR_RESTARTED);
static_assert(err::kCtrlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW && err::kCtrlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              err::kCtrlRxWarning == CAN_ERR_CRTL_RX_WARNING && err::kCtrlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              err::kCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE && err::kCtrlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              err::kCtrlActive == CAN_ERR_CRTL_ACTIVE);

namespace {

bool copy_name(const char* iface, ifreq* ifr) {
  const std::size_t n = std::strlen(iface);
  if (n == 0 || n >= IFNAMSIZ) return false;
  std::memset(ifr, 0, sizeof *ifr);
  std::memcpy(ifr->ifr_name, iface, n);
  return true;
}

// Name -> exists, CAN, up; through an AF_UNIX socket so it works on kernels without CAN too.
CanStatus probe(const char* iface, int* ifindex) {
  ifreq ifr;
  if (!copy_name(iface, &ifr)) return CanStatus::kBadName;
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return CanStatus::kSystemError;
  CanStatus status = CanStatus::kOk;
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    status = errno == ENODEV ? CanStatus::kNoSuchInterface : CanStatus::kSystemError;
  } else {
    *ifindex = ifr.ifr_ifindex;
    if (::ioctl(fd, SIOCGIFHWADDR, &ifr) < 0 || ifr.ifr_hwaddr.sa_family != ARPHRD_CAN) {
      status = CanStatus::kNotCanInterface;
    } else if (::ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
      status = CanStatus::kSystemError;
    } else if (!(ifr.ifr_flags & IFF_UP)) {
      status = CanStatus::kInterfaceDown;
    }
  }
  ::close(fd);
  return status;
}

CanStatus status_of_errno(int e) {
  switch (e) {
    case ENETDOWN: return CanStatus::kInterfaceDown;
    case ENODEV:
    case ENXIO: return CanStatus::kNoSuchInterface;
    case ENOBUFS:
    case EAGAIN: return CanStatus::kTxQueueFull;
    default: return CanStatus::kSystemError;
  }
}

}  // namespace

const char* to_string(CanStatus s) {
  switch (s) {
    case CanStatus::kOk: return "ok";
    case CanStatus::kTimeout: return "timed out";
    case CanStatus::kBadName: return "not a valid interface name (1-15 characters)";
    case CanStatus::kNoSuchInterface: return "no such CAN interface";
    case CanStatus::kNotCanInterface: return "not a CAN interface";
    case CanStatus::kInterfaceDown: return "interface is down";
    case CanStatus::kNoKernelSupport: return "this kernel has no SocketCAN (CAN_RAW) support";
    case CanStatus::kTxQueueFull: return "transmit queue full";
    case CanStatus::kClosed: return "socket closed";
    case CanStatus::kSystemError: return "system error";
  }
  return "?";
}

const char* to_string(LinkState s) {
  switch (s) {
    case LinkState::kUp: return "up";
    case LinkState::kDown: return "down";
    case LinkState::kGone: return "gone";
  }
  return "?";
}

CanStatus probe_interface(const char* iface) {
  int ifindex = 0;
  return probe(iface, &ifindex);
}

namespace {
TimeUs clock_us(clockid_t clock) {
  timespec ts;
  ::clock_gettime(clock, &ts);
  return static_cast<TimeUs>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
}  // namespace

TimeUs realtime_now_us() { return clock_us(CLOCK_REALTIME); }
TimeUs monotonic_now_us() { return clock_us(CLOCK_MONOTONIC); }

CanSocket::~CanSocket() { close(); }

void CanSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

CanStatus CanSocket::open(const char* iface, Options options) {
  close();
  int ifindex = 0;
  const CanStatus probed = probe(iface, &ifindex);
  if (probed != CanStatus::kOk) {
    errno_ = errno;
    return probed;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    errno_ = errno;
    return errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT ? CanStatus::kNoKernelSupport : CanStatus::kSystemError;
  }
  // Standard data frames only (the EFF and RTR bits are part of each mask).
  constexpr canid_t kFlags = CAN_EFF_FLAG | CAN_RTR_FLAG;
  const can_filter filters[] = {
      {kHeartbeatBase, 0x780 | kFlags},       // 0x700-0x77F
      {kEmergencyBase, 0x780 | kFlags},       // 0x080-0x0FF
      {kInventoryReportId, CAN_SFF_MASK | kFlags},
  };
  const can_err_mask_t err_mask = options.error_frames ? CAN_ERR_MASK : 0;
  const int on = 1;
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  const bool ok =
      (options.receive ? ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, sizeof filters)
                       : ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0)) == 0 &&
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) == 0 &&
      ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) == 0 &&
      ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) == 0 &&
      ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  if (!ok) {
    errno_ = errno;
    ::close(fd);
    return status_of_errno(errno_) == CanStatus::kTxQueueFull ? CanStatus::kSystemError : status_of_errno(errno_);
  }
  fd_ = fd;
  last_overflow_ = 0;
  return CanStatus::kOk;
}

CanStatus CanSocket::receive(Frame* frame, TimeUs* time_us, int timeout_ms) {
  if (fd_ < 0) return CanStatus::kClosed;
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready == 0 || (ready < 0 && errno == EINTR)) return CanStatus::kTimeout;
  if (ready < 0) {
    errno_ = errno;
    return CanStatus::kSystemError;
  }
  can_frame cf;
  iovec iov{&cf, sizeof cf};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    errno_ = errno;
    if (errno == EAGAIN || errno == EINTR) return CanStatus::kTimeout;
    const CanStatus s = status_of_errno(errno);
    if (s == CanStatus::kInterfaceDown) ++stats_.link_down_events;
    return s == CanStatus::kTxQueueFull ? CanStatus::kSystemError : s;
  }
  if (static_cast<std::size_t>(n) != sizeof cf) return CanStatus::kTimeout;  // not a classic frame: ignore
  TimeUs t = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMP) {
      timeval tv;
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      t = static_cast<TimeUs>(tv.tv_sec) * 1000000 + tv.tv_usec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t dropped;
      std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
      stats_.rx_overflow_drops += static_cast<std::uint32_t>(dropped - last_overflow_);
      last_overflow_ = dropped;
    }
  }
  // SO_TIMESTAMP is CLOCK_REALTIME only; the kernel has no monotonic receive stamp.
  const TimeUs mono_now = monotonic_now_us();
  *time_us = t ? monotonic_receive_us(t, realtime_now_us(), mono_now) : mono_now;
  Frame f;
  f.error = (cf.can_id & CAN_ERR_FLAG) != 0;
  f.extended = !f.error && (cf.can_id & CAN_EFF_FLAG) != 0;
  f.remote = !f.error && (cf.can_id & CAN_RTR_FLAG) != 0;
  f.id = f.error ? (cf.can_id & CAN_ERR_MASK) : f.extended ? (cf.can_id & CAN_EFF_MASK) : (cf.can_id & CAN_SFF_MASK);
  f.len = cf.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : cf.len;
  std::memcpy(f.data.data(), cf.data, sizeof cf.data);
  *frame = f;
  ++stats_.rx_frames;
  if (f.error) ++stats_.error_frames;
  return CanStatus::kOk;
}

CanStatus CanSocket::send(const Frame& f) {
  if (fd_ < 0) return CanStatus::kClosed;
  can_frame cf{};
  cf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0) | (f.remote ? CAN_RTR_FLAG : 0) | (f.error ? CAN_ERR_FLAG : 0);
  cf.len = f.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : f.len;
  std::memcpy(cf.data, f.data.data(), sizeof cf.data);
  if (::write(fd_, &cf, sizeof cf) == static_cast<ssize_t>(sizeof cf)) {
    ++stats_.tx_frames;
    return CanStatus::kOk;
  }
  errno_ = errno;
  const CanStatus s = status_of_errno(errno);
  if (s == CanStatus::kTxQueueFull) ++stats_.tx_queue_full;
  return s;
}

CanStatus CanLink::open(const char* iface, CanSocket::Options options) {
  ifreq ifr;
  if (!copy_name(iface, &ifr)) return CanStatus::kBadName;
  std::memcpy(name_, ifr.ifr_name, sizeof name_ - 1);
  options_ = options;
  const CanStatus s = socket_.open(name_, options_);
  state_ = s == CanStatus::kOk ? LinkState::kUp : LinkState::kGone;
  return s;
}

LinkEvent CanLink::lose(CanStatus why) {
  socket_.close();
  state_ = why == CanStatus::kNoSuchInterface ? LinkState::kGone : LinkState::kDown;
  next_retry_us_ = monotonic_now_us() + static_cast<TimeUs>(retry_ms_) * 1000;
  return state_ == LinkState::kGone ? LinkEvent::kGone : LinkEvent::kDown;
}

LinkEvent CanLink::poll(Frame* frame, TimeUs* time_us, int timeout_ms) {
  if (state_ == LinkState::kUp) {
    switch (socket_.receive(frame, time_us, timeout_ms)) {
      case CanStatus::kOk: return LinkEvent::kFrame;
      case CanStatus::kTimeout: return LinkEvent::kNone;
      case CanStatus::kInterfaceDown: return lose(CanStatus::kInterfaceDown);
      case CanStatus::kNoSuchInterface: return lose(CanStatus::kNoSuchInterface);
      default: return LinkEvent::kError;
    }
  }
  const TimeUs now = monotonic_now_us();
  if (now < next_retry_us_) {
    const TimeUs wait_ms = (next_retry_us_ - now + 999) / 1000;
    ::poll(nullptr, 0, static_cast<int>(wait_ms < timeout_ms ? wait_ms : timeout_ms));
    return LinkEvent::kNone;
  }
  next_retry_us_ = now + static_cast<TimeUs>(retry_ms_) * 1000;
  const CanStatus probed = probe_interface(name_);
  if (probed == CanStatus::kNoSuchInterface && state_ == LinkState::kDown) {
    state_ = LinkState::kGone;
    return LinkEvent::kGone;
  }
  if (probed != CanStatus::kOk) return LinkEvent::kNone;
  if (socket_.open(name_, options_) != CanStatus::kOk) return LinkEvent::kNone;
  state_ = LinkState::kUp;
  ++socket_.stats().reconnects;
  return LinkEvent::kReconnected;
}

CanStatus CanLink::send(const Frame& frame) {
  if (state_ != LinkState::kUp) return state_ == LinkState::kGone ? CanStatus::kNoSuchInterface : CanStatus::kInterfaceDown;
  const CanStatus s = socket_.send(frame);
  if (s == CanStatus::kInterfaceDown || s == CanStatus::kNoSuchInterface) {
    if (s == CanStatus::kInterfaceDown) ++socket_.stats().link_down_events;
    lose(s);
  }
  return s;
}

}  // namespace robogan::can
