#include <gtest/gtest.h>

#include <cmath>

#include "sim/controller.hpp"
#include "sim/robot_model.hpp"

namespace robogan::sim {

TEST(TripodGait, TripodsAreHalfAPeriodApart) {
  const TripodGait g;
  for (double t : {0.6, 1.3, 2.9}) {
    // Ports 1 (tripod B) and 4 (tripod A) are mirror images of each other; half a period apart
    // their lifts agree.
    EXPECT_NEAR(tripod_command(g, 1, Module::kLeg, t).q_target_rad[1],
                tripod_command(g, 4, Module::kLeg, t + g.period_s / 2).q_target_rad[1], 1e-12);
    // Never both tripods in the air.
    EXPECT_EQ(tripod_command(g, 0, Module::kLeg, t).q_target_rad[1] * tripod_command(g, 3, Module::kLeg, t).q_target_rad[1], 0.0);
  }
}

TEST(TripodGait, FootLiftsWhileItSwingsForward) {
  const TripodGait g;
  for (int port = 0; port < kPortCount; ++port) {
    const double forward_sign = port_is_left(port) ? -1.0 : 1.0;
    for (double t = 1.0; t < 3.0; t += 0.05) {
      const PortCommand now = tripod_command(g, port, Module::kLeg, t);
      const PortCommand later = tripod_command(g, port, Module::kLeg, t + 1e-4);
      const double forward_rate = forward_sign * (later.q_target_rad[0] - now.q_target_rad[0]);
      if (std::abs(forward_rate) > 1e-6 && std::abs(now.q_target_rad[1]) > 1e-3) {
        EXPECT_EQ(forward_rate > 0, now.q_target_rad[1] > 0) << "port " << port << " t " << t;
      }
    }
  }
}

TEST(TripodGait, TargetsStayInsideJointRanges) {
  const TripodGait g;
  for (int port = 0; port < kPortCount; ++port) {
    for (double t = 0; t < 3.0; t += 0.01) {
      const PortCommand c = tripod_command(g, port, Module::kLegWheel, t);
      EXPECT_GE(c.q_target_rad[0], kLegJ1.lo_rad);
      EXPECT_LE(c.q_target_rad[0], kLegJ1.hi_rad);
      EXPECT_GE(c.q_target_rad[1], kLegJ2.lo_rad);
      EXPECT_LE(c.q_target_rad[1], kLegJ2.hi_rad);
      EXPECT_GE(c.q_target_rad[2], kLegJ3.lo_rad);
      EXPECT_LE(c.q_target_rad[2], kLegJ3.hi_rad);
      EXPECT_LE(std::abs(c.wheel_rate_rad_s), kWheelDrive.speed_rad_s);
    }
  }
}

TEST(TripodGait, WheelsDriveForwardLegsDoNot) {
  const TripodGait g;
  EXPECT_GT(tripod_command(g, 2, Module::kWheel, 5.0).wheel_rate_rad_s, 0.0);
  EXPECT_GT(tripod_command(g, 2, Module::kLegWheel, 5.0).wheel_rate_rad_s, 0.0);
  EXPECT_EQ(tripod_command(g, 2, Module::kLeg, 5.0).wheel_rate_rad_s, 0.0);
  const PortCommand none = tripod_command(g, 2, Module::kNone, 5.0);
  EXPECT_EQ(none.q_target_rad[0], 0.0);
  EXPECT_EQ(none.wheel_rate_rad_s, 0.0);
}

TEST(TripodGait, CornerLegsSplaySideways) {
  const TripodGait g;
  // At a zero crossing of the sweep (t = 0 with the ramp off), only the base offset remains.
  TripodGait still = g;
  still.ramp_s = 0;
  const double front_left = tripod_command(still, 0, Module::kLeg, 0).q_target_rad[0];
  const double back_left = tripod_command(still, 2, Module::kLeg, 0).q_target_rad[0];
  EXPECT_NEAR(front_left - kLegJ1Neutral_rad, g.base_offset_rad, 1e-12);  // yawed back (CCW on the left)
  EXPECT_NEAR(back_left - kLegJ1Neutral_rad, -g.base_offset_rad, 1e-12);
}

}  // namespace robogan::sim
