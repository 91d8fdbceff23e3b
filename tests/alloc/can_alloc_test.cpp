// A flood of 120,000 frames (valid heartbeats and emergencies of eight modules mixed with unknown
// identifiers, wrong lengths and random frames) must leave the tracker's state exactly right,
// make no heap allocation at all (global operator new and malloc are counted), and keep its
// memory at sizeof(Tracker). Heartbeats come every 10 ms per node, as in a real 10 ms period. Its own executable: it replaces the global allocation functions.
#include <malloc.h>

#include <cstdio>
#include <cstdlib>
#include <new>

#include "robogan/can/protocol.hpp"
#include "robogan/can/tracker.hpp"
#include "robogan/random.hpp"

namespace {
long g_news = 0;
}

void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_news;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace can = robogan::can;

int main() {
  int failures = 0;
  auto expect = [&](bool ok, const char* what) {
    if (!ok) {
      std::printf("FAIL %s\n", what);
      ++failures;
    }
  };
  static can::Tracker tracker(can::TrackerConfig{3, 20});  // static: its memory is fixed before counting
  robogan::Rng rng(20240611);
  const can::ModuleType types[9] = {can::ModuleType::kLeg, can::ModuleType::kLeg, can::ModuleType::kLeg,
                                    can::ModuleType::kLeg, can::ModuleType::kLeg, can::ModuleType::kWheel,
                                    can::ModuleType::kWheel, can::ModuleType::kLegWheel, can::ModuleType::kLegWheel};
  std::uint8_t counters[9] = {};
  long valid_heartbeats = 0, valid_emergencies = 0, unknown = 0, wrong_length = 0, random = 0;
  const struct mallinfo2 before = mallinfo2();
  const long news_before = g_news;
  can::TimeUs t = 1700000000000000;
  constexpr long kFrames = 120000;
  for (long i = 0; i < kFrames; ++i) {
    t += 10;  // 100,000 frames per second of bus time
    const std::uint32_t kind = i % 125 == 0 ? 0 : 1 + rng.below(3);
    can::Frame f;
    if (kind == 0) {  // nodes 1..8 in turn: each one's heartbeat every 10 ms, its period
      const int node = 1 + static_cast<int>((i / 125) % 8);
      can::Heartbeat hb{static_cast<std::uint8_t>(node), can::NmtState::kOperational, types[node], can::Health::kOk,
                        counters[node]++, 10};
      f = can::encode(hb);
      ++valid_heartbeats;
    } else if (kind == 1) {  // an identifier outside the protocol
      f.id = 0x200 + rng.below(0x400);  // 0x200..0x5FF
      f.len = static_cast<std::uint8_t>(rng.below(9));
      ++unknown;
    } else if (kind == 2) {  // one of our identifiers with a wrong length
      f = can::encode(can::Heartbeat{static_cast<std::uint8_t>(1 + rng.below(8)), can::NmtState::kOperational,
                                     can::ModuleType::kLeg, can::Health::kOk, 0, 100});
      f.len = static_cast<std::uint8_t>(2 + rng.below(6));  // 2..7
      ++wrong_length;
    } else {  // kind 3: random identifier, length and bytes
      f.id = rng.below(0x800);
      f.len = static_cast<std::uint8_t>(rng.below(9));
      for (auto& b : f.data) b = static_cast<std::uint8_t>(rng.below(256));
      ++random;
    }
    tracker.on_frame(f, t);
    if (i == kFrames / 2) {  // node 3 faults and recovers; node 5 faults
      tracker.on_frame(can::encode(can::Emergency{3, 0x5000, 1, types[3], {}}), t);
      tracker.on_frame(can::encode(can::Emergency{3, 0, 0, types[3], {}}), t);
      tracker.on_frame(can::encode(can::Emergency{5, 0x3210, 1, types[5], {}}), t);
      valid_emergencies += 3;
    }
  }
  const can::InventorySummary s = tracker.summary(t);
  const long news = g_news - news_before;
  const struct mallinfo2 after = mallinfo2();
  const can::TrackerStats& st = tracker.stats();
  std::printf("frames %llu: heartbeats %llu, emergencies %llu, not ours %llu, bad length %llu, bad checksum %llu, "
              "bad field %llu, foreign %llu; operator new calls %ld, malloc'd bytes %+ld; sizeof(Tracker) %zu bytes\n",
              static_cast<unsigned long long>(st.frames), static_cast<unsigned long long>(st.heartbeats),
              static_cast<unsigned long long>(st.emergencies), static_cast<unsigned long long>(st.not_ours),
              static_cast<unsigned long long>(st.bad_length), static_cast<unsigned long long>(st.bad_checksum),
              static_cast<unsigned long long>(st.bad_field), static_cast<unsigned long long>(st.foreign_heartbeats),
              news, static_cast<long>(after.uordblks) - static_cast<long>(before.uordblks), sizeof(can::Tracker));
  expect(news == 0, "no operator new during the flood");
  expect(after.uordblks == before.uordblks, "no malloc'd bytes during the flood");
  expect(st.frames == static_cast<std::uint64_t>(kFrames + 3), "every frame counted");
  // Random frames decode as valid with probability ~1e-9 (identifier, length, CRC-8, fields): none here.
  expect(st.heartbeats == static_cast<std::uint64_t>(valid_heartbeats), "exactly the valid heartbeats accepted");
  expect(st.emergencies == static_cast<std::uint64_t>(valid_emergencies), "exactly the valid emergencies accepted");
  expect(st.bad_length >= static_cast<std::uint64_t>(wrong_length), "wrong lengths rejected");
  expect(st.not_ours >= static_cast<std::uint64_t>(unknown), "unknown identifiers ignored");
  expect(st.counter_anomalies == 0 && st.type_conflicts == 0, "no false duplicate or conflict");
  expect(s.known == 8, "exactly nodes 1..8 known");
  expect(s.available == (can::TypeCounts{0, 4, 1, 2}), "legs 1-4, wheel 6 (5 is in fault), legwheels 7-8");
  for (int n = 1; n <= 8; ++n) {
    const can::Availability want = n == 5 ? can::Availability::kFault : can::Availability::kAvailable;
    if (tracker.availability(n, t) != want) {
      std::printf("FAIL node %d: %s\n", n, can::to_string(tracker.availability(n, t)));
      ++failures;
    }
  }
  (void)random;
  std::printf("can_alloc: %d failed\n", failures);
  return failures ? 1 : 0;
}
