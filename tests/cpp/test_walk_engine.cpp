// The walk engine alone (no physics): step timing, command latching, the ZMP of the
// fitted COM inside the support foot, the return to Idle, the stabilizer's signs and the
// parameter table.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "cpgwalk/engine/walk_engine.h"
#include "engine_test_robot.h"

namespace cpgwalk::engine {
namespace {

constexpr double kDt = 0.005;

EngineInput input(TorsoAttitude a = {}) {
  EngineInput in;
  in.dt_s = kDt;
  in.attitude = a;
  return in;
}

// Sole box of COMAN in the sole frame (x: heel -0.07 to toe 0.13, y: +-0.05).
bool inside_sole(const Eigen::Vector2d& p, double margin = 0.0) {
  return p.x() >= -0.07 - margin && p.x() <= 0.13 + margin && std::fabs(p.y()) <= 0.05 + margin;
}

struct GridResult {
  double worst_outside_m = 0.0;  // how far the ZMP left the sole in single support
  double worst_fit_rms_m = 0.0;
  long ik_failures = 0;
  int steps = 0;
};

GridResult walk_engine_only(const WalkCommand& cmd, int steps) {
  WalkEngine e(test::test_engine_config());
  e.set_command(cmd);
  e.set_walking(true);
  GridResult r;
  while (e.output().steps < steps) {
    const EngineOutput& o = e.update(input());
    if (o.step_started && o.steps > 2) r.worst_fit_rms_m = std::max(r.worst_fit_rms_m, e.step_plan().fit_rms_zmp_error_m);
    // The first two steps start from rest and the command is still ramping up in the
    // filter; from the third on the gait is in its regime.
    if (o.state == WalkState::kSingleSupport && o.steps > 2) {
      const Pose2& sup = e.step_plan().support;
      const Eigen::Vector2d zmp_local = sup.inverse().transform(o.zmp_m);
      if (!inside_sole(zmp_local)) {
        const double dx = std::max({0.0, -0.07 - zmp_local.x(), zmp_local.x() - 0.13});
        const double dy = std::max(0.0, std::fabs(zmp_local.y()) - 0.05);
        r.worst_outside_m = std::max(r.worst_outside_m, std::hypot(dx, dy));
      }
    }
  }
  r.ik_failures = e.output().ik_failures;
  r.steps = static_cast<int>(e.output().steps);
  return r;
}

TEST(WalkEngine, ZmpStaysInsideTheSupportSoleAcrossTheCommandRange) {
  const CommandLimits lim = test::coman_test_command_limits();
  for (double wx : {lim.lower.step_length_m, 0.0, 0.04, lim.upper.step_length_m}) {
    for (double wy : {lim.lower.step_width_m, 0.0, lim.upper.step_width_m}) {
      for (double wt : {lim.lower.rotation_rad, 0.0, lim.upper.rotation_rad}) {
        for (double dur : {0.25, 0.3, 0.4}) {
          WalkCommand c{wx, wy, 0.04, wt, dur};
          const GridResult r = walk_engine_only(c, 14);
          SCOPED_TRACE(testing::Message() << "wx " << wx << " wy " << wy << " wt " << wt << " T " << dur);
          EXPECT_EQ(r.worst_outside_m, 0.0);
          // Stated bounds on the RMS distance between the fitted LIPM ZMP and the
          // piecewise-linear reference (its corners cannot be followed by 6 harmonics):
          // 1 cm when walking straight, 3.5 cm with lateral steps or turns.
          EXPECT_LT(r.worst_fit_rms_m, wy == 0.0 && wt == 0.0 ? 0.01 : 0.035);
          EXPECT_EQ(r.ik_failures, 0);
        }
      }
    }
  }
}

TEST(WalkEngine, StepsLastTheCommandedDurationAndFollowThePhaseShares) {
  WalkEngine e(test::test_engine_config());
  WalkCommand c;
  c.step_length_m = 0.04;
  c.duration_s = 0.3;
  e.set_command(c);
  e.set_walking(true);
  // Let the filter converge so the latched duration is the commanded one.
  while (e.output().steps < 40) e.update(input());
  double last_start = -1.0, t = 0.0;
  double in_single = 0.0, in_step = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const EngineOutput& o = e.update(input());
    t += kDt;
    if (o.step_started) {
      if (last_start >= 0) EXPECT_NEAR(t - last_start, 0.3, kDt + 1e-9);
      last_start = t;
    }
    in_step += kDt;
    if (o.state == WalkState::kSingleSupport) in_single += kDt;
  }
  EXPECT_NEAR(in_single / in_step, 1.0 - e.parameters()[Param::kDoubleSupportRatio], 0.02);
}

TEST(WalkEngine, ANewCommandTakesEffectOnlyAtTheStartOfInitSingleSupport) {
  WalkEngine e(test::test_engine_config());
  e.set_walking(true);
  while (e.output().state != WalkState::kSingleSupport) e.update(input());
  const WalkCommand before = e.step_plan().command;
  WalkCommand c;
  c.step_length_m = 0.08;
  e.set_command(c);
  while (!e.update(input()).step_started) {
    EXPECT_EQ(e.step_plan().command.step_length_m, before.step_length_m);
    EXPECT_EQ(e.command_filtered().step_length_m, before.step_length_m);
  }
  EXPECT_EQ(e.output().state, WalkState::kInitSingleSupport);
  // First-order lag, gain 0.2: one fifth of the way to the new target.
  EXPECT_NEAR(e.step_plan().command.step_length_m, before.step_length_m + 0.2 * (0.08 - before.step_length_m), 1e-12);
}

TEST(WalkEngine, ReturnsToIdleAndSettlesBetweenTheFeet) {
  WalkEngine e(test::test_engine_config());
  WalkCommand c;
  c.step_length_m = 0.05;
  e.set_command(c);
  e.set_walking(true);
  while (e.output().steps < 10) e.update(input());
  e.set_walking(false);
  const long steps = e.output().steps;
  int guard = 0;
  while (e.output().state != WalkState::kIdle && ++guard < 1000) e.update(input());
  ASSERT_EQ(e.output().state, WalkState::kIdle);
  EXPECT_EQ(e.output().steps, steps);  // the step in progress finished, no new one began
  for (int i = 0; i < 600; ++i) e.update(input());
  const EngineOutput& o = e.output();
  const Eigen::Vector2d mid = 0.5 * (o.right_foot.pose.position() + o.left_foot.pose.position());
  EXPECT_LT((o.com_m - mid).norm(), 1e-3);
  EXPECT_EQ(o.right_foot.z_m, 0.0);
  EXPECT_EQ(o.left_foot.z_m, 0.0);
}

TEST(WalkEngine, EarlyTouchdownEndsSingleSupportAndKeepsTheFootWhereItLanded) {
  WalkEngine e(test::test_engine_config());
  WalkCommand c;
  c.step_length_m = 0.06;
  e.set_command(c);
  e.set_walking(true);
  while (e.output().steps < 6) e.update(input());
  while (e.output().state != WalkState::kSingleSupport) e.update(input());
  while (e.state_machine().time_in_state_s() < 0.7 * e.state_machine().state_duration_s()) e.update(input());
  const bool left_swings = e.step_plan().support_foot == Foot::kRight;
  EngineInput touch = input();
  (left_swings ? touch.left_foot_force_n : touch.right_foot_force_n) = 200.0;
  const FootReference swing_before = left_swings ? e.output().left_foot : e.output().right_foot;
  const EngineOutput& o = e.update(touch);
  EXPECT_TRUE(o.early_touchdown);
  EXPECT_EQ(o.state, WalkState::kInitDoubleSupport);
  const FootReference swing_after = left_swings ? o.left_foot : o.right_foot;
  EXPECT_NEAR(swing_after.pose.x_m, swing_before.pose.x_m, 1e-12);
  EXPECT_EQ(swing_after.z_m, 0.0);
}

TEST(WalkEngine, FootstepsFollowTheCommandOverTwoSteps) {
  const double sep = 0.1452;
  const Pose2 right{0.0, -sep / 2, 0.0};
  const WalkCommand c{0.05, 0.03, 0.04, 0.2, 0.3};
  // Right support: the left foot leads both the left step and the counter-clockwise turn.
  const Pose2 left_target = plan_footstep(right, Foot::kRight, c, sep);
  const Pose2 right_target = plan_footstep(left_target, Foot::kLeft, c, sep);
  // The body frame (half a separation inside the support foot) after two steps: moved by
  // (w_x, w_y, w_theta) on the leading step, then by (w_x, 0, 0) on the closing one.
  const Pose2 body0 = right.compose({0.0, sep / 2, 0.0});
  const Pose2 body2 = right_target.compose({0.0, sep / 2, 0.0});
  const Pose2 expected = body0.compose({c.step_length_m, c.step_width_m, c.rotation_rad}).compose({c.step_length_m, 0.0, 0.0});
  EXPECT_NEAR(body2.x_m, expected.x_m, 1e-12);
  EXPECT_NEAR(body2.y_m, expected.y_m, 1e-12);
  EXPECT_NEAR(body2.yaw_rad, 0.2, 1e-12);
  EXPECT_NEAR(right_target.yaw_rad, left_target.yaw_rad, 1e-12);  // the closing foot aligns
  // Feet never closer than the separation.
  EXPECT_NEAR(left_target.inverse().compose(right_target).y_m, -sep, 1e-12);
}

TEST(Stabilizer, ATiltIsCorrectedInTheRightDirectionOnEachAxis) {
  WalkParameters p = test::test_parameters();
  p.set(Param::kWaistShare, 0.3);
  p.set(Param::kArmShare, 0.3);
  const StabilizerOutput none = stabilize({}, p);
  for (double v : none.joint_offsets_rad) EXPECT_EQ(v, 0.0);
  // Leaning forward (pitch > 0) or pitching forward: hips and ankles pitch the body back,
  // the waist carries the torso back, the arms swing forward.
  for (TorsoAttitude a : {TorsoAttitude{0, 0.1, 0, 0}, TorsoAttitude{0, 0, 0, 0.5}}) {
    const StabilizerOutput s = stabilize(a, p);
    EXPECT_GT(s.pitch_correction_rad, 0.0);
    for (int first : {kRightLegFirst, kLeftLegFirst}) {
      EXPECT_GT(s.joint_offsets_rad[first + 0], 0.0);  // HipSag
      EXPECT_GT(s.joint_offsets_rad[first + 5], 0.0);  // AnkSag
      EXPECT_EQ(s.joint_offsets_rad[first + 1], 0.0);  // no roll correction
    }
    EXPECT_LT(s.joint_offsets_rad[kWaistSag], 0.0);
    EXPECT_LT(s.joint_offsets_rad[kRShSag], 0.0);
  }
  // Rolling left side up (roll > 0).
  for (TorsoAttitude a : {TorsoAttitude{0.1, 0, 0, 0}, TorsoAttitude{0, 0, 0.5, 0}}) {
    const StabilizerOutput s = stabilize(a, p);
    EXPECT_GT(s.roll_correction_rad, 0.0);
    for (int first : {kRightLegFirst, kLeftLegFirst}) {
      EXPECT_GT(s.joint_offsets_rad[first + 1], 0.0);  // HipLat
      EXPECT_GT(s.joint_offsets_rad[first + 4], 0.0);  // AnkLat
      EXPECT_EQ(s.joint_offsets_rad[first + 0], 0.0);
    }
    EXPECT_LT(s.joint_offsets_rad[kWaistLat], 0.0);
  }
  // The desired torso pitch is the reference: leaning by exactly it needs no correction.
  p.set(Param::kTorsoPitch, 0.1);
  EXPECT_EQ(stabilize(TorsoAttitude{0, 0.1, 0, 0}, p).pitch_correction_rad, 0.0);
}

TEST(Stabilizer, AttitudeFromTheWaistOrientation) {
  const Eigen::Quaterniond lean(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitX()));
  const TorsoAttitude a = attitude_from_waist(lean, Eigen::Vector3d(0.3, -0.2, 1.0));
  EXPECT_NEAR(a.pitch_rad, 0.1, 1e-12);  // heading does not leak into roll or pitch
  EXPECT_NEAR(a.roll_rad, -0.05, 1e-12);
  EXPECT_EQ(a.roll_rate_rad_s, 0.3);
  EXPECT_EQ(a.pitch_rate_rad_s, -0.2);
}

TEST(WalkParameters, BoundsAreEnforcedWithTheParameterNamed) {
  WalkParameters p = test::test_parameters();
  for (std::size_t i = 0; i < kParamCount; ++i) {
    const ParamInfo& info = p.info(static_cast<Param>(i));
    EXPECT_LE(info.lower, info.default_value) << info.name;
    EXPECT_GE(info.upper, info.default_value) << info.name;
    EXPECT_EQ(WalkParameters::from_name(info.name), static_cast<Param>(i));
  }
  try {
    p.set(Param::kComHeight, 0.9);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("com_height"), std::string::npos) << e.what();
  }
  EXPECT_THROW(p.set(Param::kPitchKp, NAN), std::invalid_argument);
  EXPECT_THROW(p.set_clamped(Param::kPitchKp, NAN), std::invalid_argument);
  p.set_clamped(Param::kPitchKp, 99.0);
  EXPECT_EQ(p[Param::kPitchKp], p.info(Param::kPitchKp).upper);
  EXPECT_THROW(WalkParameters::from_name("no_such"), std::invalid_argument);
}

TEST(WalkEngine, AnUnreachableLegDegradesGracefully) {
  EngineConfig cfg = test::test_engine_config();
  cfg.robot.legs.shank_m = 0.12;  // a leg too short for the default COM height
  WalkEngine e(cfg);
  e.set_walking(true);
  for (int i = 0; i < 100; ++i) e.update(input());
  const EngineOutput& o = e.output();
  EXPECT_FALSE(o.ik_ok);
  EXPECT_GT(o.ik_failures, 0);
  EXPECT_NE(o.last_ik_failure.find("out of reach"), std::string::npos) << o.last_ik_failure;
  for (double q : o.joint_targets_rad) EXPECT_TRUE(std::isfinite(q));
}

TEST(WalkEngine, JointSignsMapTheRoleAnglesOntoTheRobotsJoints) {
  // A COMAN whose right hip roll, left knee, right ankle pitch and one shoulder turn the
  // other way (as 13 of iCub's joints do): the engine's targets for them are exactly the
  // negated role angles, every other joint's are unchanged, at standing and while walking.
  EngineConfig flipped = test::test_engine_config();
  const int flip[] = {kRHipLat, kLKneeSag, kRAnkSag, kLShSag};
  for (int j : flip) flipped.robot.joint_sign[j] = -1.0;
  auto sign_of = [&flip](std::size_t j) {
    for (int f : flip) if (static_cast<int>(j) == f) return -1.0;
    return 1.0;
  };
  const JointTargets stand = WalkEngine::standing_pose(test::test_engine_config());
  const JointTargets stand_flipped = WalkEngine::standing_pose(flipped);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(stand_flipped[j], sign_of(j) * stand[j]) << kJointNames[j];

  WalkEngine plain(test::test_engine_config()), other(flipped);
  for (WalkEngine* e : {&plain, &other}) {
    e->set_command(WalkCommand{0.04, 0.0, 0.04, 0.1, 0.3});
    e->set_walking(true);
  }
  int compared = 0;
  while (plain.output().steps < 4) {
    const TorsoAttitude tilt{0.02, -0.01};  // with stabilizer offsets and the arm swing in play
    const JointTargets& a = plain.update(input(tilt)).joint_targets_rad;
    const JointTargets& b = other.update(input(tilt)).joint_targets_rad;
    for (std::size_t j = 0; j < kJointCount; ++j) ASSERT_EQ(b[j], sign_of(j) * a[j]) << kJointNames[j];
    ++compared;
  }
  EXPECT_GT(compared, 100);  // four steps of the engine's updates, all compared
  EXPECT_NE(plain.output().joint_targets_rad[kLShSag], 0.0);  // the arm swing moved it
}

TEST(WalkEngine, BadInputIsRejected) {
  EngineConfig bad_sign = test::test_engine_config();
  bad_sign.robot.joint_sign[kRKneeSag] = 0.5;
  try {
    WalkEngine e(bad_sign);
    ADD_FAILURE() << "a sign of 0.5 was accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("joint_sign[RKneeSag] = 0.500000, must be +1 or -1"), std::string::npos)
        << ex.what();
  }
  // Leg limits nobody set (NaN), or a range upside down, are refused: the IK would check nothing.
  EngineConfig no_limits = test::test_engine_config();
  no_limits.robot.leg_limits = LegLimitsPair{};
  EXPECT_THROW(WalkEngine{no_limits}, std::invalid_argument);
  EXPECT_THROW(WalkEngine::standing_pose(no_limits), std::invalid_argument);
  EngineConfig upside_down = test::test_engine_config();
  std::swap(upside_down.robot.leg_limits.left.lower[5], upside_down.robot.leg_limits.left.upper[5]);
  try {
    WalkEngine e(upside_down);
    ADD_FAILURE() << "an upside-down AnkSag range was accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("robot.leg_limits.left AnkSag [1.221700, -1.221700]"), std::string::npos)
        << ex.what();
  }
  WalkEngine e(test::test_engine_config());
  EngineInput in = input();
  in.dt_s = 0.0;
  EXPECT_THROW(e.update(in), std::invalid_argument);
  in = input();
  in.attitude.pitch_rad = NAN;
  EXPECT_THROW(e.update(in), std::invalid_argument);
  WalkCommand c;
  c.step_length_m = INFINITY;
  EXPECT_THROW(e.set_command(c), std::invalid_argument);
}

}  // namespace
}  // namespace cpgwalk::engine
