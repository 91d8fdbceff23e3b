// Frames decoded and tracked per second on one core: a realistic mix (8 modules' heartbeats,
// unknown identifiers, wrong lengths, random frames), and summaries of a full table.
#include <benchmark/benchmark.h>

#include <vector>

#include "robogan/can/protocol.hpp"
#include "robogan/can/tracker.hpp"
#include "robogan/random.hpp"

namespace can = robogan::can;

static std::vector<can::Frame> mixed_frames(int n) {
  robogan::Rng rng(5);
  std::vector<can::Frame> frames;
  std::uint8_t counter[9] = {};
  for (int i = 0; i < n; ++i) {
    can::Frame f;
    switch (i % 4) {
      case 0: {
        const int node = 1 + (i / 4) % 8;
        f = can::encode(can::Heartbeat{static_cast<std::uint8_t>(node), can::NmtState::kOperational,
                                       can::ModuleType::kLeg, can::Health::kOk, counter[node]++, 10});
        break;
      }
      case 1: f.id = 0x300 + rng.below(0x100); f.len = 8; break;
      case 2: f = can::encode(can::Heartbeat{3, can::NmtState::kOperational, can::ModuleType::kLeg, can::Health::kOk, 0, 10}); f.len = 4; break;
      default:
        f.id = rng.below(0x800);
        f.len = static_cast<std::uint8_t>(rng.below(9));
        for (auto& b : f.data) b = static_cast<std::uint8_t>(rng.below(256));
    }
    frames.push_back(f);
  }
  return frames;
}

static void BM_DecodeAndTrack(benchmark::State& state) {
  const std::vector<can::Frame> frames = mixed_frames(4096);
  can::Tracker tracker;
  can::TimeUs t = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    t += 10;
    benchmark::DoNotOptimize(tracker.on_frame(frames[i], t));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DecodeAndTrack);

static void BM_Decode(benchmark::State& state) {
  const std::vector<can::Frame> frames = mixed_frames(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(can::decode(frames[i]));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Decode);

// A tracker that has heard 127 operational wheels.
static can::Tracker tracker_of_127_wheels() {
  can::Tracker tracker;
  for (int n = 1; n <= 127; ++n)
    tracker.on_frame(can::encode(can::Heartbeat{static_cast<std::uint8_t>(n), can::NmtState::kOperational,
                                                can::ModuleType::kWheel, can::Health::kOk, 0, 100}), 0);
  return tracker;
}

static void BM_Summary127Nodes(benchmark::State& state) {
  const can::Tracker tracker = tracker_of_127_wheels();
  for (auto _ : state) benchmark::DoNotOptimize(tracker.summary(1000));
}
BENCHMARK(BM_Summary127Nodes);

// What `inventory --watch` (piped, as the systemd unit runs it) spends per frame to learn whether
// its view changed: 127 modules at 10 ms bring 12,700 frames a second.
static void BM_ViewFingerprint127Nodes(benchmark::State& state) {
  const can::Tracker tracker = tracker_of_127_wheels();
  for (auto _ : state) benchmark::DoNotOptimize(tracker.view_fingerprint(1000));
}
BENCHMARK(BM_ViewFingerprint127Nodes);

BENCHMARK_MAIN();
