// Torque sensing against an analytic gravity torque; pushes against their impulse.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"

namespace cpgwalk::sim {
namespace {

TEST(JointTorque, MatchesAnalyticGravityTorque) {
  for (double angle : {0.0, 0.5, -0.8}) {
    World w(test::pendulum_config());
    Eigen::VectorXd target(1), zero = Eigen::VectorXd::Zero(1);
    target << angle;
    w.robot().set_effort_limits(Eigen::VectorXd::Constant(1, 100.0));
    // Stiff enough that the 9.8 N m gravity sag stays below the 1e-3 rad asserted below.
    w.robot().set_gains(Eigen::VectorXd::Constant(1, 2e4), Eigen::VectorXd::Constant(1, 200.0));
    w.robot().reset(w.robot().body_pose(0), target);
    w.robot().set_targets(target, zero);
    w.step(2000);
    // At rest the servo torque balances gravity. Arm along +x rotated by q about +y:
    // lever 0.5 cos(q); gravity torque about +y is +m g l cos(q).
    const double q = w.robot().joint_positions()[0];
    ASSERT_NEAR(q, angle, 1e-3);
    ASSERT_LT(std::abs(w.robot().joint_velocities()[0]), 1e-6);
    const double expected = -2.0 * 9.81 * 0.5 * std::cos(q);
    EXPECT_NEAR(w.robot().joint_torques()[0], expected, 1e-3 * std::abs(expected))
        << "angle " << angle;
  }
}

TEST(Push, ChangesMomentumByItsImpulseInTheAir) {
  WorldConfig c = test::coman_config("a");
  c.physics.gravity_mps2 = 0.0;  // in the air: no weight, no contacts
  World w(c);
  Eigen::Isometry3d lifted = w.robot().body_pose(0);
  lifted.translation().z() += 1.0;  // well clear of the ground whatever it rotates
  w.robot().reset(lifted, w.robot().joint_positions());
  w.step(10);
  const Eigen::Vector3d p0 = w.robot().linear_momentum();
  const Eigen::Vector3d force(60.0, -40.0, 150.0);  // upwards, away from the ground
  const double duration = 0.1;
  w.push(force, duration, Eigen::Vector3d(0.0, 0.0, 0.1));
  w.step(static_cast<int>(std::lround(duration / w.time_step_s())) + 20);
  EXPECT_FALSE(w.push_active());
  EXPECT_FALSE(w.non_foot_contact());
  const Eigen::Vector3d dp = w.robot().linear_momentum() - p0;
  EXPECT_LT((dp - force * duration).norm(), 0.01 * (force * duration).norm())
      << "dp = " << dp.transpose();
  // The same from the whole-body COM velocity, by finite differences.
  const Eigen::Vector3d c0 = w.robot().com_position();
  w.step(40);
  const double mass = w.robot().model().total_mass_kg();
  const Eigen::Vector3d v = (w.robot().com_position() - c0) / (40 * w.time_step_s());
  EXPECT_LT((mass * v - p0 - force * duration).norm(), 0.01 * (force * duration).norm());
}

TEST(Inertia, NonDiagonalTensorGivesTheRightAngularResponse) {
  WorldConfig c;
  c.scenario = "a";
  c.model_path = test::test_data("skewed_inertia.urdf");
  c.robot = nullptr;
  c.base_position_m = Eigen::Vector3d(0, 0, 2);
  c.physics.gravity_mps2 = 0.0;
  World w(c);
  // Force (0, 0, 10) N at (0.1, 0, 0) m from the COM for 0.1 s: angular impulse
  // r x F * T = (0, -0.1, 0) N m s.
  w.push(Eigen::Vector3d(0, 0, 10), 0.1, Eigen::Vector3d(0.1, 0, 0));
  w.step(static_cast<int>(std::lround(0.1 / w.time_step_s())));
  Eigen::Matrix3d inertia;
  inertia << 1.0, 0.3, -0.2, 0.3, 2.0, 0.1, -0.2, 0.1, 3.0;
  const Eigen::Vector3d expected = inertia.inverse() * Eigen::Vector3d(0, -0.1, 0);
  const Eigen::Vector3d omega = w.base_state().angular_velocity_rad_s;
  EXPECT_LT((omega - expected).norm(), 0.02 * expected.norm()) << omega.transpose();
}

}  // namespace
}  // namespace cpgwalk::sim
