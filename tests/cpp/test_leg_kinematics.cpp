// Leg IK/FK: round trips and reported failures. (Agreement with the simulated model is
// in test_model.cpp, which has the simulator.)
#include <gtest/gtest.h>

#include <random>

#include "cpgwalk/engine/leg_kinematics.h"
#include "engine_test_robot.h"
#include "leg_samples.h"

namespace cpgwalk::engine {
namespace {

using test::random_reachable_leg;

// COMAN's legs, as its robot file declares them (RobotFile.TheEngineTestRobotIsComansFile).
const LegGeometry kComan = test::coman_test_legs();

TEST(LegKinematics, RoundTripBelowMicrometreOverRandomPoses) {
  std::mt19937 rng(42);
  double worst_pose = 0.0, worst_angle = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const int side = k % 2 ? 1 : -1;
    const LegAngles q = random_reachable_leg(rng, side);
    const Eigen::Isometry3d sole = leg_fk(q, side, kComan);
    const IkResult ik = solve_leg_ik(sole, side, kComan);
    ASSERT_TRUE(ik.ok) << ik.failure;
    const Eigen::Isometry3d again = leg_fk(ik.angles, side, kComan);
    worst_pose = std::max(worst_pose, (sole.matrix() - again.matrix()).cwiseAbs().maxCoeff());
    for (int i = 0; i < kLegJointCount; ++i) worst_angle = std::max(worst_angle, std::fabs(ik.angles[i] - q[i]));
  }
  EXPECT_LT(worst_pose, 1e-6);
  EXPECT_LT(worst_angle, 1e-6);  // the solution is unique for a flexed knee
}

TEST(LegKinematics, UnreachableTargetsAreReportedNotSolved) {
  const LegGeometry& g = kComan;
  Eigen::Isometry3d too_far = Eigen::Isometry3d::Identity();
  too_far.translation() = g.hip_centre(-1) + Eigen::Vector3d(0, 0, -(g.thigh_m() + g.shank_m + g.ankle_to_sole_m + 0.01));
  IkResult r = solve_leg_ik(too_far, -1, kComan);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("out of reach"), std::string::npos) << r.failure;

  Eigen::Isometry3d too_close = Eigen::Isometry3d::Identity();
  too_close.translation() = g.hip_centre(1) + Eigen::Vector3d(0, 0, -g.ankle_to_sole_m);
  r = solve_leg_ik(too_close, 1, kComan);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("too close"), std::string::npos) << r.failure;

  // Reachable by the geometry but beyond a joint limit: the pose of a leg whose HipYaw is
  // 1.1 rad (limit 0.8727); the solution is unique, so IK must refuse it.
  const Eigen::Isometry3d yawed = leg_fk(LegAngles{-0.4, 0.0, 1.1, 0.9, 0.0, -0.5}, -1, kComan);
  r = solve_leg_ik(yawed, -1, kComan);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("HipYaw 1.1000 rad outside its limit"), std::string::npos) << r.failure;

  Eigen::Isometry3d nan_target = Eigen::Isometry3d::Identity();
  nan_target.translation().x() = NAN;
  EXPECT_FALSE(solve_leg_ik(nan_target, 1, kComan).ok);
}

// The stretched leg (all angles zero) is at the edge of reach: its FK distance comes out
// a rounding error above thigh + shank, and IK must still solve it (the README's example).
TEST(LegKinematics, FullyStretchedLegRoundTrips) {
  for (int side : {-1, 1}) {
    const IkResult ik = solve_leg_ik(leg_fk(LegAngles{}, side, kComan), side, kComan);
    ASSERT_TRUE(ik.ok) << ik.failure;
    for (int i = 0; i < kLegJointCount; ++i) EXPECT_NEAR(ik.angles[i], 0.0, 1e-6) << i;
  }
}

}  // namespace
}  // namespace cpgwalk::engine
