// libFuzzer target: arbitrary bytes as a sequence of frames fed to the tracker (decoder, timeouts,
// summaries, deadlines), and as a candump -L line parsed, formatted and parsed again.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "robogan/can/candump_log.hpp"
#include "robogan/can/protocol.hpp"
#include "robogan/can/tracker.hpp"

namespace can = robogan::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  can::Tracker tracker(can::TrackerConfig{1 + (size ? data[0] % 8 : 0), 1 + (size > 1 ? data[1] % 30 : 0)});
  can::TimeUs t = 0;
  for (std::size_t i = 0; i + 13 <= size; i += 13) {  // [flags][id 2 bytes][len][dt][8 data]
    const std::uint8_t* c = data + i;
    can::Frame f;
    f.extended = c[0] & 1;
    f.remote = c[0] & 2;
    f.error = c[0] & 4;
    f.fd = c[0] & 8;
    f.id = static_cast<std::uint32_t>(c[1] | (c[2] << 8)) & (c[0] & 16 ? 0x7FFu : 0xFFFFu);
    if (c[0] & 32) f.id = can::kHeartbeatBase + (f.id & 0x7F);
    f.len = c[3];
    t += static_cast<can::TimeUs>(c[4]) * 1000 - (c[0] & 64 ? 100000 : 0);  // time may step back
    std::memcpy(f.data.data(), c + 5, 8);
    if (c[0] & 128) f.data[7] = can::frame_crc8(f.id, f.data.data());  // reach past the CRC check
    tracker.on_frame(f, t);
    const can::InventorySummary s = tracker.summary(t);
    if (s.known > can::kMaxNode || s.excluded > s.known) __builtin_trap();
    (void)tracker.next_deadline_us(t);
  }
  for (int n = -1; n <= 129; ++n) (void)tracker.availability(n, t);

  can::LogRecord rec;
  if (can::parse_candump_line(reinterpret_cast<const char*>(data), size, &rec) == can::LogParseStatus::kOk) {
    char buf[256];
    const std::size_t n = can::format_candump_line(rec, buf, sizeof buf);
    can::LogRecord again;
    if (n && !rec.frame.fd && !rec.frame.remote) {
      if (can::parse_candump_line(buf, n, &again) != can::LogParseStatus::kOk) __builtin_trap();
      if (again.frame.id != rec.frame.id || again.frame.len != rec.frame.len || again.time_us != rec.time_us ||
          std::memcmp(again.frame.data.data(), rec.frame.data.data(), rec.frame.len < 8 ? rec.frame.len : 8) != 0)
        __builtin_trap();
    }
  }
  return 0;
}
