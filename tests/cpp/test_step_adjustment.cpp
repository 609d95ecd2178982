// The engine's capture-point step adjustment alone (no physics): off, it leaves every
// footstep where the planner put it; on, a tilt moves the landing point by the capture
// point's excess over the deadband, within its bound and never inside the foot separation.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "cpgwalk/engine/walk_engine.h"
#include "engine_test_robot.h"

namespace cpgwalk::engine {
namespace {

constexpr double kDt = 0.005;

EngineConfig config_with(double gain, double max_m, double deadband_m) {
  EngineConfig c = test::test_engine_config();
  c.step_adjustment = {gain, max_m, deadband_m};
  return c;
}

struct Landing {
  Pose2 swing;        // where the swing foot stands once single support has ended (plan frame)
  Foot support_foot;  // of the step it swung in
  Eigen::Vector2d offset_m;
};

double desired_pitch(const EngineConfig& c) { return WalkParameters(c.robot.params)[Param::kTorsoPitch]; }

/// Walks straight at 0.04 m per step to its 7th step, then feeds `tilt` through that step's
/// single support (before it, the torso at its desired pitch: no deviation) and returns
/// where its swing foot lands.
Landing land(const EngineConfig& config, const TorsoAttitude& tilt) {
  WalkEngine e(config);
  WalkCommand c;
  c.step_length_m = 0.04;
  e.set_command(c);
  e.set_walking(true);
  EngineInput in;
  in.dt_s = kDt;
  in.attitude.pitch_rad = desired_pitch(config);
  while (e.output().steps < 7) e.update(in);
  while (e.output().state != WalkState::kSingleSupport) e.update(in);
  in.attitude = tilt;
  while (e.output().state == WalkState::kSingleSupport) e.update(in);
  const Foot support = e.step_plan().support_foot;
  const EngineOutput& o = e.output();
  return {support == Foot::kRight ? o.left_foot.pose : o.right_foot.pose, support, o.step_adjustment_m};
}

/// The engine's capture estimate from a pitch rate alone (pitch at the desired pitch).
double capture_from_pitch_rate(const EngineConfig& c, double rate_rad_s) {
  const WalkParameters p(c.robot.params);
  const double h = p[Param::kComHeight];
  return h * rate_rad_s / std::sqrt(c.gravity_mps2 / h);
}

TorsoAttitude pitching(const EngineConfig& c, double rate_rad_s) {
  TorsoAttitude a;
  a.pitch_rad = desired_pitch(c);
  a.pitch_rate_rad_s = rate_rad_s;
  return a;
}

TEST(StepAdjustment, OffTheFootstepsAreThePlannersWhateverTheTilt) {
  const EngineConfig off = test::test_engine_config();
  ASSERT_FALSE(off.step_adjustment.enabled());  // the default: the paper's engine
  const Landing upright = land(off, pitching(off, 0.0));
  const Landing tilted = land(off, pitching(off, 1.5));
  EXPECT_EQ(tilted.swing.x_m, upright.swing.x_m);
  EXPECT_EQ(tilted.swing.y_m, upright.swing.y_m);
  EXPECT_EQ(tilted.offset_m, Eigen::Vector2d::Zero());
  // On, but within the deadband: nothing moves either.
  const EngineConfig on = config_with(1.0, 0.08, 0.03);
  const double rate = 0.5 * 0.03 / capture_from_pitch_rate(on, 1.0);  // half the deadband
  const Landing small = land(on, pitching(on, rate));
  EXPECT_NEAR(small.swing.x_m, upright.swing.x_m, 1e-12);
  EXPECT_NEAR(small.swing.y_m, upright.swing.y_m, 1e-12);
}

TEST(StepAdjustment, AForwardTiltMovesTheLandingForwardByTheCapturePointsExcess) {
  const EngineConfig on = config_with(0.8, 0.08, 0.02);
  const Landing upright = land(test::test_engine_config(), pitching(on, 0.0));
  for (double rate : {0.6, 1.0, -1.0}) {
    SCOPED_TRACE(testing::Message() << "pitch rate " << rate);
    const double capture = capture_from_pitch_rate(on, rate);
    const double expected = std::copysign(0.8 * (std::fabs(capture) - 0.02), capture);
    ASSERT_GT(std::fabs(expected), 0.005);
    ASSERT_LT(std::fabs(expected), 0.08);
    const Landing l = land(on, pitching(on, rate));
    EXPECT_NEAR(l.swing.x_m - upright.swing.x_m, expected, 1e-9);  // straight ahead: support x = plan x
    EXPECT_NEAR(l.swing.y_m, upright.swing.y_m, 1e-9);
  }
  // A larger tilt stops at the bound.
  const Landing far = land(on, pitching(on, 5.0));
  EXPECT_NEAR(far.swing.x_m - upright.swing.x_m, 0.08, 1e-9);
}

TEST(StepAdjustment, ASidewaysTiltWidensTheStepButNeverCrossesTheFeet) {
  const EngineConfig on = config_with(1.0, 0.08, 0.0);
  const Landing upright = land(test::test_engine_config(), pitching(on, 0.0));
  const double swing_side = upright.support_foot == Foot::kRight ? 1.0 : -1.0;  // +1: the left foot swings
  // Roll rate towards the swing side (the COM falls that way): the swing foot lands further out.
  TorsoAttitude out = pitching(on, 0.0);
  out.roll_rate_rad_s = -swing_side * 0.5;  // roll < 0 lowers the left side
  const Landing wide = land(on, out);
  EXPECT_GT(swing_side * (wide.swing.y_m - upright.swing.y_m), 0.01);
  EXPECT_NEAR(wide.swing.x_m, upright.swing.x_m, 1e-9);
  // Towards the support side: the feet are already at their separation, so it stays put.
  TorsoAttitude in = out;
  in.roll_rate_rad_s = -out.roll_rate_rad_s;
  const Landing narrow = land(on, in);
  EXPECT_NEAR(narrow.swing.y_m, upright.swing.y_m, 1e-12);
}

TEST(StepAdjustment, BadSettingsAreRejectedWithTheirRange) {
  for (const StepAdjustment& bad : {StepAdjustment{-0.1, 0.05, 0.0}, StepAdjustment{2.5, 0.05, 0.0},
                                    StepAdjustment{1.0, 0.6, 0.0}, StepAdjustment{1.0, 0.05, -0.01},
                                    StepAdjustment{std::nan(""), 0.05, 0.0}}) {
    try {
      WalkEngine e(config_with(bad.gain, bad.max_m, bad.deadband_m));
      ADD_FAILURE() << "accepted gain " << bad.gain << " max " << bad.max_m << " deadband " << bad.deadband_m;
    } catch (const std::invalid_argument& err) {
      EXPECT_NE(std::string(err.what()).find("step_adjustment"), std::string::npos) << err.what();
      EXPECT_NE(std::string(err.what()).find("accepted"), std::string::npos) << err.what();
    }
  }
}

// The one statement of the ranges: the flags and the policy reader name its field and range.
TEST(StepAdjustment, TheCheckNamesTheFirstFieldOutOfRange) {
  EXPECT_FALSE(check_step_adjustment(StepAdjustment{}));  // the engine's default: off
  EXPECT_FALSE(check_step_adjustment(StepAdjustment{0.5, 0.08, 0.03}, true));
  const StepAdjustmentViolation unbounded = check_step_adjustment(StepAdjustment{0.5, 0.0, 0.03}, true);
  ASSERT_TRUE(unbounded);
  EXPECT_STREQ(unbounded.field, "max_m");
  EXPECT_EQ(unbounded.message(), "max_m = 0 is outside the accepted (0, 0.5] m");
  const StepAdjustmentViolation gain = check_step_adjustment(StepAdjustment{std::nan(""), 0.9, 0.0});
  ASSERT_TRUE(gain);
  EXPECT_STREQ(gain.field, "gain");  // the first of two fields out of range
  EXPECT_EQ(gain.range, "[0, 2]");
}

}  // namespace
}  // namespace cpgwalk::engine
