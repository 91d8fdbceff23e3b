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
    // Never both tripods in the air: one of them holds its stance.
    const bool a_up = tripod_command(g, 0, Module::kLeg, t).q_target_rad[1] > g.stance_rad;
    const bool b_up = tripod_command(g, 3, Module::kLeg, t).q_target_rad[1] > g.stance_rad;
    EXPECT_FALSE(a_up && b_up) << t;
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
  EXPECT_GT(tripod_command(g, 2, Module::kLegWheel, 5.0, 0.0, 0.0).wheel_rate_rad_s, 0.0);
  EXPECT_EQ(tripod_command(g, 2, Module::kLeg, 5.0).wheel_rate_rad_s, 0.0);
  const PortCommand none = tripod_command(g, 2, Module::kNone, 5.0);
  EXPECT_EQ(none.q_target_rad[0], 0.0);
  EXPECT_EQ(none.wheel_rate_rad_s, 0.0);
}

TEST(TripodGait, CornerLegsSplaySideways) {
  const TripodGait g;
  // Without the sweep only the base offset remains.
  TripodGait still = g;
  still.ramp_s = 0;
  still.sweep_rad = 0;
  const double front_left = tripod_command(still, 0, Module::kLeg, 0).q_target_rad[0];
  const double back_left = tripod_command(still, 2, Module::kLeg, 0).q_target_rad[0];
  EXPECT_NEAR(front_left - kLegJ1Neutral_rad, g.base_offset_rad, 1e-12);  // yawed back (CCW on the left)
  EXPECT_NEAR(back_left - kLegJ1Neutral_rad, -g.base_offset_rad, 1e-12);
}

}  // namespace robogan::sim

namespace robogan::sim {

// A leg-wheel rolls while rolling works: legs sideways (its axle lies along the leg, so only then
// does it roll forward), feet down, wheel driven. Stalled, it walks like a leg and holds its wheel.
TEST(TripodGait, LegWheelsRollUntilRollingStallsThenWalk) {
  const TripodGait g;
  for (double t = 1.0; t < 3.0; t += 0.05) {
    const PortCommand rolling = tripod_command(g, 0, Module::kLegWheel, t, 0.0, 0.0);
    EXPECT_NEAR(rolling.q_target_rad[0], kLegJ1.hi_rad, 1e-12);  // front-left leg pointing left
    EXPECT_NEAR(tripod_command(g, 2, Module::kLegWheel, t, 0.0, 0.0).q_target_rad[0], kLegJ1.lo_rad, 1e-12);
    EXPECT_NEAR(rolling.q_target_rad[1], g.stance_rad, 1e-12);  // never lifts
    EXPECT_NEAR(rolling.wheel_rate_rad_s, g.wheel_rate_rad_s, 1e-12);
    const PortCommand walking = tripod_command(g, 0, Module::kLegWheel, t, 0.0, 1.0);
    const PortCommand leg = tripod_command(g, 0, Module::kLeg, t, 0.0, 1.0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(walking.q_target_rad[k], leg.q_target_rad[k], 1e-12);
    EXPECT_EQ(walking.wheel_rate_rad_s, 0.0);
  }
}

TEST(TripodGait, StallAmountFallsWithForwardSpeed) {
  const TripodGait g;
  EXPECT_EQ(stall_amount(g, -0.1), 1.0);
  EXPECT_EQ(stall_amount(g, 0.0), 1.0);
  EXPECT_NEAR(stall_amount(g, g.stall_speed_m_s / 2), 0.5, 1e-12);
  EXPECT_EQ(stall_amount(g, g.stall_speed_m_s), 0.0);
  EXPECT_EQ(stall_amount(g, 1.0), 0.0);
}

// Heading right of +x (yaw < 0) or standing left of the centre line (y > 0) turns it back; a
// left turn slows the left side's wheels and strides, a right turn the right side's.
TEST(TripodGait, SteeringTurnsBackToTheCentreLine) {
  const TripodGait g;
  EXPECT_GT(steering_turn(g, -0.1, 0.0), 0.0);
  EXPECT_LT(steering_turn(g, 0.0, 0.5), 0.0);
  EXPECT_EQ(steering_turn(g, 0.0, 0.0), 0.0);
  EXPECT_EQ(steering_turn(g, -10.0, 0.0), g.max_turn);
  const double left = tripod_command(g, 1, Module::kWheel, 5.0, 0.3).wheel_rate_rad_s;
  const double right = tripod_command(g, 4, Module::kWheel, 5.0, 0.3).wheel_rate_rad_s;
  EXPECT_LT(left, right);
  EXPECT_NEAR(right, g.wheel_rate_rad_s, 1e-12);
}

}  // namespace robogan::sim
