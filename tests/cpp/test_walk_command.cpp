// The walking command's first-order lag filter: step response and limits.
#include <gtest/gtest.h>

#include <cmath>

#include "cpgwalk/engine/walk_command.h"
#include "engine_test_robot.h"

namespace cpgwalk::engine {
namespace {

TEST(CommandFilter, StepResponseIsFirstOrder) {
  CommandFilter f(0.2, test::coman_test_command_limits());
  WalkCommand target = f.filtered();
  target.step_length_m = 0.05;
  f.set_target(target);
  for (int k = 1; k <= 10; ++k) {
    f.advance();
    // After k updates a first-order lag has covered 1 - (1 - gain)^k of the step.
    EXPECT_NEAR(f.filtered().step_length_m, 0.05 * (1.0 - std::pow(0.8, k)), 1e-12);
  }
  EXPECT_EQ(f.filtered().step_width_m, 0.0);
}

TEST(CommandFilter, TargetsAreClampedToTheLimits) {
  CommandFilter f(0.2, test::coman_test_command_limits());
  WalkCommand big{1.0, -1.0, 1.0, 5.0, 9.0};
  f.set_target(big);
  const CommandLimits& l = f.limits();
  EXPECT_EQ(f.target().step_length_m, l.upper.step_length_m);
  EXPECT_EQ(f.target().step_width_m, l.lower.step_width_m);
  EXPECT_EQ(f.target().rotation_rad, l.upper.rotation_rad);
  EXPECT_EQ(f.target().duration_s, l.upper.duration_s);
  for (int k = 0; k < 200; ++k) f.advance();
  EXPECT_NEAR(f.filtered().step_length_m, l.upper.step_length_m, 1e-12);
}

TEST(CommandFilter, RejectsBadInput) {
  const CommandLimits coman = test::coman_test_command_limits();
  EXPECT_THROW(CommandFilter(0.0, coman), std::invalid_argument);
  EXPECT_THROW(CommandFilter(1.5, coman), std::invalid_argument);
  // Limits nobody set (NaN), or upside down, are refused: the robot must declare them.
  EXPECT_THROW(CommandFilter(0.2, CommandLimits{}), std::invalid_argument);
  CommandLimits flipped = coman;
  std::swap(flipped.lower.rotation_rad, flipped.upper.rotation_rad);
  EXPECT_THROW(CommandFilter(0.2, flipped), std::invalid_argument);
  CommandFilter f(0.2, coman);
  WalkCommand bad;
  bad.rotation_rad = NAN;
  EXPECT_THROW(f.set_target(bad), std::invalid_argument);
}

}  // namespace
}  // namespace cpgwalk::engine
