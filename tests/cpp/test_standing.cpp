// COMAN stands at its nominal pose under position control on every scenario's start.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_util.h"

namespace cpgwalk::sim {
namespace {

struct StandResult {
  double base_drift_m = 0.0;          // relative to the support surface, after settling
  double worst_limit_excess_rad = 0.0;
  bool finite = true;
  Eigen::Vector3d final_base_in_support = Eigen::Vector3d::Zero();
  Eigen::VectorXd final_q;
};

StandResult stand(WorldConfig cfg, double seconds, double settle_s = 1.0) {
  World w(cfg);
  StandResult r;
  const auto in_support = [&] {
    return Eigen::Vector3d(w.scenario().support_pose().inverse() * w.base_state().position_m);
  };
  const int settle = static_cast<int>(settle_s / w.time_step_s());
  const int total = static_cast<int>(seconds / w.time_step_s());
  w.step(settle);
  const Eigen::Vector3d start = in_support();
  const Eigen::VectorXd lo = w.robot().lower_limits(), hi = w.robot().upper_limits();
  for (int i = settle; i < total; i += 20) {
    w.step(20);
    r.finite = r.finite && !w.diverged();
    r.base_drift_m = std::max(r.base_drift_m, (in_support() - start).norm());
    const Eigen::VectorXd q = w.robot().joint_positions();
    r.worst_limit_excess_rad = std::max({r.worst_limit_excess_rad, (lo - q).maxCoeff(),
                                         (q - hi).maxCoeff()});
  }
  r.final_base_in_support = in_support();
  r.final_q = w.robot().joint_positions();
  return r;
}

class StandingTest : public ::testing::TestWithParam<std::string> {};

TEST_P(StandingTest, Stands30SecondsWithoutDrifting) {
  // 3 s to settle: on the 3 deg slope of (d) the feet slide once, about 1 cm, then hold.
  const StandResult r = stand(test::coman_config(GetParam(), 7), 30.0, 3.0);
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.base_drift_m, 0.01) << "scenario " << GetParam();
  EXPECT_LE(r.worst_limit_excess_rad, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(AllScenarios, StandingTest, ::testing::Values("a", "b", "c", "d"));

// Without friction anchors Bullet's friction acts on velocities only, and the unconverged
// solve lets the standing feet creep in yaw until they slip (default: about 5e-6 rad per
// step, a 0.06 rad/s slip at 16.7 s; docs/physics_anchor.md). Anchors hold each contact
// point where it touched down.
TEST(FrictionAnchors, HoldTheStandingFeetStill) {
  WorldConfig c = test::coman_config("a", 2);
  c.physics.friction_anchor = true;
  World w(c);
  const auto& m = w.robot().model();
  const NamedFrame right = m.frame("r_sole"), left = m.frame("l_sole");
  w.step(static_cast<int>(std::lround(3.5 / w.time_step_s())));
  const Eigen::Isometry3d r0 = w.robot().frame_pose(right), l0 = w.robot().frame_pose(left);
  const int every = static_cast<int>(std::lround(0.01 / w.time_step_s()));
  double max_gyro_rad_s = 0.0;
  for (int i = 0; i < 2650; ++i) {  // 26.5 s, read every 10 ms
    w.step(every);
    max_gyro_rad_s = std::max(max_gyro_rad_s, w.sensors().imu_angular_velocity_rad_s.norm());
  }
  const auto turned_rad = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  };
  EXPECT_LT(max_gyro_rad_s, 0.005);
  EXPECT_LT(turned_rad(r0, w.robot().frame_pose(right)), 1e-4);
  EXPECT_LT(turned_rad(l0, w.robot().frame_pose(left)), 1e-4);
}

// The same stand without anchors creeps: the test above measures what they change.
TEST(FrictionAnchors, WithoutThemTheDefaultFeetCreep) {
  WorldConfig c = test::coman_config("a", 2);
  c.physics = PhysicsSettings{};
  World w(c);
  const NamedFrame right = w.robot().model().frame("r_sole");
  w.step(static_cast<int>(std::lround(3.5 / w.time_step_s())));
  const Eigen::Isometry3d r0 = w.robot().frame_pose(right);
  w.step(static_cast<int>(std::lround(10.0 / w.time_step_s())));
  EXPECT_GT(Eigen::AngleAxisd(r0.linear().transpose() * w.robot().frame_pose(right).linear()).angle(), 1e-3);
}

TEST(TimeStep, HalvingTheStepDoesNotChangeStanding) {
  WorldConfig fine = test::coman_config("b", 3);
  fine.physics.time_step_s /= 2.0;
  const StandResult coarse_r = stand(test::coman_config("b", 3), 5.0);
  const StandResult fine_r = stand(fine, 5.0);
  // Documented tolerance (README, "Physics settings"): 5 mm of base position and
  // 0.02 rad per joint after 5 s.
  EXPECT_LT((coarse_r.final_base_in_support - fine_r.final_base_in_support).norm(), 0.005);
  EXPECT_LT((coarse_r.final_q - fine_r.final_q).cwiseAbs().maxCoeff(), 0.02);
}

TEST(Contacts, FeetCarryTheWholeWeightWhenStanding) {
  for (const std::string s : {"a", "b", "d"}) {
    World w(test::coman_config(s, 2));
    // 5 s to settle: on the 3 deg slope of (d) COMAN first sways +-1 cm at about 1 Hz on
    // its compliant ankles, decaying over 4 s.
    w.step(static_cast<int>(5.0 / w.time_step_s()));
    // Averaged over 0.5 s: single steps show contact-force chatter of the iterative solver.
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    const int n = 200;
    for (int k = 0; k < n; ++k) {
      w.step(1);
      const SensorReadings rk = w.sensors();
      total += (rk.right_foot.force_world_n + rk.left_foot.force_world_n) / n;
    }
    const SensorReadings r = w.sensors();
    const double weight = w.robot().model().total_mass_kg() * w.config().physics.gravity_mps2;
    EXPECT_TRUE(r.right_foot.in_contact && r.left_foot.in_contact) << s;
    EXPECT_NEAR(total.z(), weight, 0.03 * weight) << s;
    EXPECT_LT(total.head<2>().norm(), 0.03 * weight) << s;
    // Centres of pressure lie under their own sole.
    const auto& m = w.robot().model();
    for (auto [fc, frame] : {std::pair{r.right_foot, "r_sole"}, std::pair{r.left_foot, "l_sole"}}) {
      const Eigen::Vector3d local = w.robot().frame_pose(m.frame(frame)).inverse() * fc.cop_world_m;
      EXPECT_LT(std::abs(local.x() - 0.03), 0.1 + 1e-3) << s << " " << frame;
      EXPECT_LT(std::abs(local.y()), 0.05 + 1e-3) << s << " " << frame;
    }
    EXPECT_FALSE(w.non_foot_contact()) << s;
    EXPECT_FALSE(w.touching_water()) << s;
  }
}

// After a reset the robot hangs 1 mm above its start: nothing touches it until it lands.
// Bullet keeps the old pose's contact manifolds (and their impulses) until the next
// collision pass; the sensors must not report them.
TEST(Contacts, AResetForgetsTheContactsOfThePoseBefore) {
  World w(test::coman_config("a", 2));
  w.push(Eigen::Vector3d(400, 0, 0), 0.2, Eigen::Vector3d::Zero());
  w.step(static_cast<int>(3.0 / w.time_step_s()));
  ASSERT_TRUE(w.non_foot_contact()) << "precondition: the push must topple COMAN";
  w.reset_robot();
  const SensorReadings r = w.sensors();
  EXPECT_FALSE(r.right_foot.in_contact || r.left_foot.in_contact);
  EXPECT_EQ(r.right_foot.force_world_n.norm() + r.left_foot.force_world_n.norm(), 0.0);
  EXPECT_FALSE(w.non_foot_contact());
  EXPECT_FALSE(w.touching_water());
  w.step(static_cast<int>(0.2 / w.time_step_s()));  // it lands on its feet
  const SensorReadings landed = w.sensors();
  EXPECT_TRUE(landed.right_foot.in_contact && landed.left_foot.in_contact);
  EXPECT_FALSE(w.non_foot_contact());
}

TEST(Imu, ReadsGravityWhenStill) {
  World w(test::coman_config("a", 2));
  w.step(800);
  Eigen::Vector3d up_in_world = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  double max_gyro = 0.0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    w.step(1);
    const SensorReadings r = w.sensors();
    up_in_world += r.imu_orientation * r.imu_linear_acceleration_mps2 / n;
    accel += r.imu_linear_acceleration_mps2 / n;
    max_gyro = std::max(max_gyro, r.imu_angular_velocity_rad_s.norm());
  }
  // Proper acceleration points up; in the IMU frame (rotated pi about y) that is -z.
  EXPECT_NEAR(up_in_world.z(), 9.81, 0.05);
  EXPECT_LT(accel.z(), -9.7);
  EXPECT_LT(max_gyro, 0.05);
}

}  // namespace
}  // namespace cpgwalk::sim
