// Live frame times are on CLOCK_MONOTONIC: the kernel's realtime receive stamp converted through
// the frame's age at read time, so a step of the wall clock (NTP on a board without a clock
// battery) moves no frame time and so no timeout.
#include <gtest/gtest.h>
#include <time.h>

#include "robogan/can/socketcan.hpp"
#include "robogan/can/tracker.hpp"

namespace can = robogan::can;

namespace {
constexpr can::TimeUs kS = 1000000;
constexpr can::TimeUs kWall = 1700000000 * kS;  // realtime, 2023
constexpr can::TimeUs kMono = 5000 * kS;        // monotonic: since boot
}  // namespace

TEST(CanClock, AFramesAgeCarriesOverToTheMonotonicClock) {
  EXPECT_EQ(can::monotonic_receive_us(kWall - 300, kWall, kMono), kMono - 300);
  EXPECT_EQ(can::monotonic_receive_us(kWall, kWall, kMono), kMono);
  EXPECT_EQ(can::monotonic_receive_us(kWall - can::kMaxReceiveAgeUs, kWall, kMono), kMono - can::kMaxReceiveAgeUs);
}

TEST(CanClock, AStepOfTheWallClockBetweenStampAndReadIsNoAge) {
  // Stamped, then the wall clock jumps an hour either way before the read: received at the read.
  EXPECT_EQ(can::monotonic_receive_us(kWall, kWall + 3600 * kS, kMono), kMono);
  EXPECT_EQ(can::monotonic_receive_us(kWall, kWall - 3600 * kS, kMono), kMono);
  // A board without a clock battery that boots in 1970 and is set by NTP.
  EXPECT_EQ(can::monotonic_receive_us(30 * kS, kWall, kMono), kMono);
}

TEST(CanClock, HeartbeatsAcrossAWallClockStepKeepAModuleAvailable) {
  // Frames 100 ms apart whose realtime stamps jump back an hour, then forward two: converted,
  // their times stay 100 ms apart and the module neither times out nor lingers.
  can::Tracker tracker;
  can::TimeUs wall = kWall, mono = kMono;
  std::uint8_t counter = 0;
  for (int i = 0; i < 30; ++i) {
    if (i == 10) wall -= 3600 * kS;
    if (i == 20) wall += 7200 * kS;
    const can::TimeUs stamp = wall - 200;  // read 200 us after the kernel's stamp
    const can::TimeUs t = can::monotonic_receive_us(stamp, wall, mono);
    tracker.on_frame(can::encode(can::Heartbeat{3, can::NmtState::kOperational, can::ModuleType::kLeg,
                                                can::Health::kOk, counter++, 100}), t);
    EXPECT_EQ(tracker.availability(3, mono), can::Availability::kAvailable) << i;
    wall += 100000;
    mono += 100000;
  }
  // Silent from here: timed out 3 periods after the last frame on the monotonic clock.
  EXPECT_EQ(tracker.availability(3, mono - 100000 - 200 + 300000), can::Availability::kAvailable);
  EXPECT_EQ(tracker.availability(3, mono - 100000 - 200 + 300001), can::Availability::kTimedOut);
}

#if ROBOGAN_HAVE_SOCKETCAN
TEST(CanClock, LiveTimesAreMonotonicNotWallClock) {
  // CLOCK_MONOTONIC's own reading, whatever the wall clock says (a board without a clock
  // battery reads 1970 until NTP).
  timespec before{}, after{};
  clock_gettime(CLOCK_MONOTONIC, &before);
  const can::TimeUs mono = can::monotonic_now_us();
  clock_gettime(CLOCK_MONOTONIC, &after);
  const auto us = [](const timespec& t) { return static_cast<can::TimeUs>(t.tv_sec) * kS + t.tv_nsec / 1000; };
  EXPECT_GE(mono, us(before));
  EXPECT_LE(mono, us(after));
}
#endif

TEST(CanClock, APollWaitsUntilTheDeadlineNotShortOfIt) {
  EXPECT_EQ(can::poll_wait_ms(kMono, kMono + 900, 50), 1);  // 0.9 ms away: 1 ms, never 0 (a spin)
  EXPECT_EQ(can::poll_wait_ms(kMono, kMono + 1000, 50), 1);
  EXPECT_EQ(can::poll_wait_ms(kMono, kMono + 1001, 50), 2);
  EXPECT_EQ(can::poll_wait_ms(kMono, kMono, 50), 0);        // due: no wait
  EXPECT_EQ(can::poll_wait_ms(kMono, kMono - kS, 50), 0);   // overdue
  EXPECT_EQ(can::poll_wait_ms(kMono, kMono + 3600 * kS, 50), 50);
}
