// The baseline walk engine walking COMAN in Bullet on flat ground, across the command
// range, and insensitive to halving the physics time step.
#include <gtest/gtest.h>

#include "cpgwalk/engine/velocity_command.h"
#include "cpgwalk/sim/control/fall_detector.h"
#include "cpgwalk/sim/control/gait_meter.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

struct WalkRun {
  FallReason fall = FallReason::kNone;
  double fell_at_s = -1.0;
  Eigen::Vector3d body_velocity = Eigen::Vector3d::Zero();  // measured after the ramp-up
  long ik_failures = 0;
  double mean_step_s = 0.0;
};

// Stands 1 s, walks `seconds`; velocity measured over the last `seconds - 5` (the command
// filter needs about 5 s to bring the stride to the target).
WalkRun walk(WorldConfig cfg, const engine::WalkCommand& cmd, double seconds) {
  World world(cfg);
  WalkController controller(world);
  WalkRun r;
  const int stand = static_cast<int>(1.0 / controller.update_period_s());
  for (int i = 0; i < stand; ++i) controller.step();
  controller.engine().set_command(cmd);
  controller.engine().set_walking(true);
  GaitMeter meter;
  const int n = static_cast<int>(seconds / controller.update_period_s());
  const int ramp = static_cast<int>(5.0 / controller.update_period_s());
  for (int i = 0; i < n; ++i) {
    controller.step();
    if (i >= ramp) meter.record(world.base_state(), controller.last_output(), world.time_s());
    r.fall = check_fall(world);
    if (r.fall != FallReason::kNone) {
      r.fell_at_s = i * controller.update_period_s();
      break;
    }
  }
  r.body_velocity = meter.mean_body_velocity();
  r.ik_failures = controller.last_output().ik_failures;
  r.mean_step_s = meter.mean_step_duration_s();
  return r;
}

struct GridCase {
  double vx, vy, vtheta, step_s;
};
void PrintTo(const GridCase& c, std::ostream* os) {
  *os << "vx " << c.vx << " vy " << c.vy << " vtheta " << c.vtheta << " T " << c.step_s;
}

class CommandGrid : public ::testing::TestWithParam<GridCase> {};

// The documented command range at the default 0.3 s step: vx in [-0.2, 0.27] m/s, vy in
// [-0.067, 0.067] m/s, vtheta in [-0.58, 0.58] rad/s (the engine's CommandLimits), and
// step durations 0.25-0.4 s. Each case walks 15 s and must not fall; the velocity,
// measured in the robot's heading frame, must follow the command.
TEST_P(CommandGrid, WalksWithoutFallingAndTracksTheCommand) {
  const GridCase c = GetParam();
  const engine::WalkCommand cmd = engine::command_from_velocity(c.vx, c.vy, c.vtheta, c.step_s);
  const WalkRun r = walk(test::coman_config("a", 5), cmd, 15.0);
  EXPECT_EQ(r.fall, FallReason::kNone) << to_string(r.fall) << " at " << r.fell_at_s << " s";
  EXPECT_EQ(r.ik_failures, 0);
  // Steps end early when the swing foot touches down before its timer (closed loop): the
  // servos track the swing foot to within a millimetre, so a body roll of ~0.015 rad
  // brings a sole corner down in the last 10-20 % of single support. Steps never run
  // long, and touchdowns shorten them by at most 15 %.
  EXPECT_LE(r.mean_step_s, c.step_s + 0.01);
  EXPECT_GE(r.mean_step_s, 0.85 * c.step_s);
  // Tolerances: 0.06 m/s and 0.2 rad/s; the feet slip in yaw by up to ~0.08 rad/s, the
  // stride falls a little short of the plan, and early touchdowns raise the cadence (by
  // 12 % at 0.4 s steps) and every rate with it (see README, "Walking").
  EXPECT_NEAR(r.body_velocity.x(), c.vx, 0.06);
  EXPECT_NEAR(r.body_velocity.y(), c.vy, 0.06);
  EXPECT_NEAR(r.body_velocity.z(), c.vtheta, 0.2);
}

INSTANTIATE_TEST_SUITE_P(
    FlatGround, CommandGrid,
    ::testing::Values(GridCase{0.0, 0.0, 0.0, 0.3}, GridCase{0.2, 0.0, 0.0, 0.3},
                      GridCase{0.26, 0.0, 0.0, 0.3}, GridCase{-0.2, 0.0, 0.0, 0.3},
                      GridCase{0.0, 0.05, 0.0, 0.3}, GridCase{0.0, -0.05, 0.0, 0.3},
                      GridCase{0.0, 0.0, 0.5, 0.3}, GridCase{0.0, 0.0, -0.5, 0.3},
                      GridCase{0.2, 0.05, 0.3, 0.3}, GridCase{-0.15, -0.05, -0.3, 0.3},
                      GridCase{0.2, 0.0, 0.0, 0.25}, GridCase{0.1, 0.0, 0.0, 0.4},
                      GridCase{0.15, -0.04, 0.4, 0.4}));

TEST(WalkingTimeStep, HalvingThePhysicsStepDoesNotChangeTheOutcome) {
  const engine::WalkCommand cmd = engine::command_from_velocity(0.2, 0.0, 0.0, 0.3);
  WorldConfig coarse = test::coman_config("a", 2), fine = coarse;
  fine.physics.time_step_s /= 2.0;
  const WalkRun a = walk(coarse, cmd, 15.0);
  // Same engine rate (200 Hz): the controller derives twice the physics steps per update
  // (4 at 1/800 s).
  World world(fine);
  WalkController controller(world);
  ASSERT_EQ(controller.config().physics_steps_per_update, 2 * physics_steps_per_update(coarse.physics.time_step_s));
  const int stand = static_cast<int>(1.0 / controller.update_period_s());
  for (int i = 0; i < stand; ++i) controller.step();
  controller.engine().set_command(cmd);
  controller.engine().set_walking(true);
  GaitMeter meter;
  FallReason fall = FallReason::kNone;
  const int n = static_cast<int>(15.0 / controller.update_period_s());
  const int ramp = static_cast<int>(5.0 / controller.update_period_s());
  for (int i = 0; i < n && fall == FallReason::kNone; ++i) {
    controller.step();
    if (i >= ramp) meter.record(world.base_state(), controller.last_output(), world.time_s());
    fall = check_fall(world);
  }
  EXPECT_EQ(a.fall, FallReason::kNone);
  EXPECT_EQ(fall, FallReason::kNone);
  // Documented tolerance: the two outcomes agree within 0.03 m/s forward and sideways
  // and 0.05 rad/s in yaw.
  const Eigen::Vector3d b = meter.mean_body_velocity();
  EXPECT_NEAR(a.body_velocity.x(), b.x(), 0.03);
  EXPECT_NEAR(a.body_velocity.y(), b.y(), 0.03);
  EXPECT_NEAR(a.body_velocity.z(), b.z(), 0.05);
}

}  // namespace
}  // namespace cpgwalk::sim
