// Body velocity <-> per-step walking command: the conversion, its inverse, the limits
// expressed as velocities, and (the point of it) agreement with the footstep planner:
// two planned steps move the feet midpoint by the velocity times two step durations.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "cpgwalk/engine/footstep_planner.h"
#include "cpgwalk/engine/velocity_command.h"
#include "cpgwalk/engine/walk_parameters.h"
#include "engine_test_robot.h"

namespace cpgwalk::engine {
namespace {

TEST(VelocityCommand, ConvertsWithTheTwoStepConvention) {
  const WalkCommand c = command_from_velocity(0.2, 0.05, -0.3, 0.3, 0.05);
  EXPECT_NEAR(c.step_length_m, 0.06, 1e-15);  // vx T
  EXPECT_NEAR(c.step_width_m, 0.03, 1e-15);   // vy 2T
  EXPECT_NEAR(c.rotation_rad, -0.18, 1e-15);  // vtheta 2T
  EXPECT_EQ(c.step_height_m, 0.05);
  EXPECT_EQ(c.duration_s, 0.3);
  EXPECT_EQ(command_from_velocity(0, 0, 0, 0.3).step_height_m, WalkCommand{}.step_height_m);
}

TEST(VelocityCommand, InverseRoundTrips) {
  for (double t : {0.2, 0.3, 0.45}) {
    const BodyVelocity v = velocity_of_command(command_from_velocity(-0.1, 0.04, 0.5, t));
    EXPECT_NEAR(v.vx_mps, -0.1, 1e-15);
    EXPECT_NEAR(v.vy_mps, 0.04, 1e-15);
    EXPECT_NEAR(v.vtheta_rad_s, 0.5, 1e-15);
  }
}

TEST(VelocityCommand, RejectsBadInput) {
  EXPECT_THROW(command_from_velocity(0.1, 0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(command_from_velocity(0.1, 0, 0, -0.3), std::invalid_argument);
  EXPECT_THROW(command_from_velocity(NAN, 0, 0, 0.3), std::invalid_argument);
  EXPECT_THROW(command_from_velocity(0, INFINITY, 0, 0.3), std::invalid_argument);
  EXPECT_THROW(command_from_velocity(0, 0, 0, 0.3, NAN), std::invalid_argument);
  WalkCommand zero_duration;
  zero_duration.duration_s = 0.0;
  EXPECT_THROW(velocity_of_command(zero_duration), std::invalid_argument);
  EXPECT_THROW(velocity_limits(test::coman_test_command_limits(), 0.0), std::invalid_argument);
}

TEST(VelocityCommand, LimitsAsVelocitiesAreExactlyTheEdges) {
  const CommandLimits l = test::coman_test_command_limits();
  const double t = 0.3;
  const VelocityLimits v = velocity_limits(l, t);
  EXPECT_NEAR(v.vx_mps.upper, l.upper.step_length_m / t, 1e-15);
  EXPECT_NEAR(v.vx_mps.lower, l.lower.step_length_m / t, 1e-15);
  EXPECT_NEAR(v.vy_mps.upper, l.upper.step_width_m / (2 * t), 1e-15);
  EXPECT_NEAR(v.vtheta_rad_s.lower, l.lower.rotation_rad / (2 * t), 1e-15);
  // The edges themselves are accepted after the round trip through floating point...
  EXPECT_EQ(command_limit_violation(command_from_velocity(v.vx_mps.upper, v.vy_mps.lower,
                                                          v.vtheta_rad_s.upper, t), l), "");
  EXPECT_EQ(command_limit_violation(command_from_velocity(v.vx_mps.lower, v.vy_mps.upper,
                                                          v.vtheta_rad_s.lower, t), l), "");
  // ...and anything measurably beyond them is not, with the component named.
  const std::string bad = command_limit_violation(command_from_velocity(v.vx_mps.upper + 1e-6, 0, 0, t), l);
  EXPECT_NE(bad.find("step_length_m"), std::string::npos) << bad;
  EXPECT_NE(bad.find("[-0.06, 0.08]"), std::string::npos) << bad;
  EXPECT_NE(command_limit_violation(command_from_velocity(0, 0, -0.6, t), l).find("rotation_rad"),
            std::string::npos);
  EXPECT_NE(command_limit_violation(command_from_velocity(0, 0, 0, 0.6), l).find("duration_s"),
            std::string::npos);
  EXPECT_TRUE(v.vx_mps.contains(0.0) && !v.vx_mps.contains(1.0));
}

/// Feet midpoints after each of `n` planned steps (the first on `first` support foot),
/// starting side by side at the origin.
std::vector<Pose2> midpoints_after_steps(const WalkCommand& c, Foot first, int n) {
  const double sep = test::test_parameters()[Param::kFootSeparation];
  Pose2 right{0.0, -0.5 * sep, 0.0}, left{0.0, 0.5 * sep, 0.0};
  std::vector<Pose2> mids;
  Foot support = first;
  for (int k = 0; k < n; ++k) {
    if (support == Foot::kRight) {
      left = plan_footstep(right, Foot::kRight, c, sep);
      support = Foot::kLeft;
    } else {
      right = plan_footstep(left, Foot::kLeft, c, sep);
      support = Foot::kRight;
    }
    mids.push_back(midpoint(right, left));
  }
  return mids;
}

TEST(VelocityCommand, TwoPlannedStepsMoveTheBodyByVelocityTimesTwoSteps) {
  const double t = 0.3;
  struct Case {
    double vx, vy, vtheta;
  };
  // One component at a time: with several, the order of translation and turn within
  // the stride makes the midpoint's path curve, which is the planner's business.
  for (const Case& v : {Case{0.2, 0, 0}, Case{-0.15, 0, 0}, Case{0, 0.05, 0}, Case{0, -0.05, 0},
                        Case{0, 0, 0.4}, Case{0, 0, -0.4}}) {
    for (Foot first : {Foot::kRight, Foot::kLeft}) {
      const std::vector<Pose2> mids =
          midpoints_after_steps(command_from_velocity(v.vx, v.vy, v.vtheta, t), first, 8);
      // From standing, the first step moves only one foot: compare two strides later,
      // in the steady state, over one stride (two steps, 2 T).
      const Pose2 moved = mids[4].inverse().compose(mids[6]);
      const std::string what = std::to_string(v.vx) + " " + std::to_string(v.vy) + " " +
                               std::to_string(v.vtheta) + (first == Foot::kRight ? " R" : " L");
      EXPECT_NEAR(moved.yaw_rad, v.vtheta * 2 * t, 1e-12) << what;
      if (v.vtheta == 0.0) {
        EXPECT_NEAR(moved.x_m, v.vx * 2 * t, 1e-12) << what;
        EXPECT_NEAR(moved.y_m, v.vy * 2 * t, 1e-12) << what;
      } else {
        // Turning on the spot: the feet pivot about the body frame between them, so the
        // midpoint stays within a few millimetres of where it was.
        EXPECT_LT(std::hypot(moved.x_m, moved.y_m), 0.01) << what;
      }
    }
  }
}

}  // namespace
}  // namespace cpgwalk::engine
