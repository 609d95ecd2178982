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
const LegLimitsPair kComanLimits = test::coman_test_leg_limits();

/// COMAN's IK on the leg on `side`, within COMAN's limits.
IkResult coman_ik(const Eigen::Isometry3d& sole, int side) {
  return solve_leg_ik(sole, side, kComan, kComanLimits.of_side(side));
}

TEST(LegKinematics, RoundTripBelowMicrometreOverRandomPoses) {
  std::mt19937 rng(42);
  double worst_pose = 0.0, worst_angle = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const int side = k % 2 ? 1 : -1;
    const LegAngles q = random_reachable_leg(rng, side);
    const Eigen::Isometry3d sole = leg_fk(q, side, kComan);
    const IkResult ik = coman_ik(sole, side);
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
  IkResult r = coman_ik(too_far, -1);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("out of reach"), std::string::npos) << r.failure;

  Eigen::Isometry3d too_close = Eigen::Isometry3d::Identity();
  too_close.translation() = g.hip_centre(1) + Eigen::Vector3d(0, 0, -g.ankle_to_sole_m);
  r = coman_ik(too_close, 1);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("too close"), std::string::npos) << r.failure;

  // Reachable by the geometry but beyond a joint limit: the pose of a leg whose HipYaw is
  // 1.1 rad (limit 0.8727); the solution is unique, so IK must refuse it.
  const Eigen::Isometry3d yawed = leg_fk(LegAngles{-0.4, 0.0, 1.1, 0.9, 0.0, -0.5}, -1, kComan);
  r = coman_ik(yawed, -1);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("HipYaw 1.1000 rad outside its limit"), std::string::npos) << r.failure;

  Eigen::Isometry3d nan_target = Eigen::Isometry3d::Identity();
  nan_target.translation().x() = NAN;
  EXPECT_FALSE(coman_ik(nan_target, 1).ok);
}

// The stretched leg (all angles zero) is at the edge of reach: its FK distance comes out
// a rounding error above thigh + shank, and IK must still solve it (the README's example).
TEST(LegKinematics, FullyStretchedLegRoundTrips) {
  for (int side : {-1, 1}) {
    const IkResult ik = coman_ik(leg_fk(LegAngles{}, side, kComan), side);
    ASSERT_TRUE(ik.ok) << ik.failure;
    for (int i = 0; i < kLegJointCount; ++i) EXPECT_NEAR(ik.angles[i], 0.0, 1e-6) << i;
  }
}

// ---- a pitch-then-roll ankle (iCub) ----

// iCub's leg idealised (docs/design/icub/README.md section 2.5, from iCubErzelli02's URDF):
// the hip centre 0.12 m below the base origin and 6.45 mm behind it, thigh 0.23453 m (the
// yaw joint 0.0887 m below the hip centre), shank 0.2005 m, the contact plane 0.075 m below
// the ankle, and the ankle pitching before it rolls.
LegGeometry icub_legs() {
  LegGeometry g;
  g.hip_centre_x_m = -0.00645;
  g.hip_centre_z_m = -0.11991;
  g.hip_pitch_offset_y_m = 0.0260;
  g.hip_roll_offset_y_m = 0.0441;
  g.thigh_upper_m = 0.0887;
  g.thigh_lower_m = 0.14583;
  g.shank_m = 0.2005;
  g.ankle_to_sole_m = 0.075;
  g.ankle_order = AnkleOrder::kPitchRoll;
  return g;
}

// iCub's URDF limits in role space (section 2.2: the URDF range times the joint's sign).
LegLimits icub_limits(int side) {
  LegLimits l;
  l.lower = {-2.339, -2.094, -1.396, -0.070, -0.436, -0.611};
  l.upper = {0.785, 0.349, 1.396, 2.164, 0.436, 0.611};
  if (side > 0) {  // the left HipLat range is the right's mirror
    l.lower[1] = -0.349;
    l.upper[1] = 2.094;
  }
  return l;
}

// The design's sampling (tools/ik_pitch_roll.py): a flexed knee, the ankle within iCub's limits.
LegAngles random_icub_leg(std::mt19937& rng, int side) {
  auto u = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  return {u(-1.2, 0.4), side * 0.05 + u(-0.3, 0.3), u(-0.6, 0.6), u(0.05, 1.4), u(-0.4, 0.4), u(-0.6, 0.6)};
}

TEST(LegKinematicsIcub, RoundTripOnTheIdealisedLegForBothAnkleOrders) {
  for (AnkleOrder order : {AnkleOrder::kPitchRoll, AnkleOrder::kRollPitch}) {
    LegGeometry g = icub_legs();
    g.ankle_order = order;
    std::mt19937 rng(3);
    double worst_pose = 0.0, worst_angle = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const int side = k % 2 ? 1 : -1;
      const LegAngles q = random_icub_leg(rng, side);
      const LegLimits lim = icub_limits(side);
      const Eigen::Isometry3d sole = leg_fk(q, side, g);
      const IkResult ik = solve_leg_ik(sole, side, g, lim);
      ASSERT_TRUE(ik.ok) << ik.failure;
      const Eigen::Isometry3d again = leg_fk(ik.angles, side, g);
      worst_pose = std::max(worst_pose, (sole.matrix() - again.matrix()).cwiseAbs().maxCoeff());
      for (int i = 0; i < kLegJointCount; ++i) worst_angle = std::max(worst_angle, std::fabs(ik.angles[i] - q[i]));
    }
    SCOPED_TRACE(order == AnkleOrder::kPitchRoll ? "pitch_roll" : "roll_pitch");
    // The design's Python check of the same formulas: 2e-14 rad over 6000 poses.
    EXPECT_LT(worst_pose, 1e-12);
    EXPECT_LT(worst_angle, 1e-9);
  }
}

TEST(LegKinematicsIcub, TheAnkleOrderIsTheChainsOrder) {
  // Pitch then roll: the roll axis is the foot's own x axis, turned by the pitch only, so
  // the roll leaves it where it is; roll then pitch: the pitch axis (the foot's y) stays.
  const LegGeometry pr = icub_legs();
  LegGeometry rp = pr;
  rp.ankle_order = AnkleOrder::kRollPitch;
  const LegAngles q{-0.5, 0.1, 0.2, 0.9, 0.0, -0.3};
  LegAngles rolled = q;
  rolled[4] = 0.35;
  EXPECT_LT((leg_fk(q, -1, pr).linear().col(0) - leg_fk(rolled, -1, pr).linear().col(0)).norm(), 1e-12);
  EXPECT_GT((leg_fk(q, -1, rp).linear().col(0) - leg_fk(rolled, -1, rp).linear().col(0)).norm(), 0.05);
  LegAngles pitched = q;
  pitched[4] = 0.35;
  pitched[5] = 0.4;
  rolled[5] = q[5];
  EXPECT_LT((leg_fk(rolled, -1, rp).linear().col(1) - leg_fk(pitched, -1, rp).linear().col(1)).norm(), 1e-12);
  EXPECT_GT((leg_fk(rolled, -1, pr).linear().col(1) - leg_fk(pitched, -1, pr).linear().col(1)).norm(), 0.1);
  // With both ankle angles non-zero the two orders put the foot differently.
  EXPECT_GT((leg_fk(pitched, 1, pr).matrix() - leg_fk(pitched, 1, rp).matrix()).cwiseAbs().maxCoeff(), 0.01);
}

TEST(LegKinematicsIcub, TheHipCentreIsOffsetInXAndZ) {
  const LegGeometry g = icub_legs();
  for (int side : {-1, 1}) {
    const Eigen::Vector3d hip = g.hip_centre(side);
    EXPECT_EQ(hip.x(), -0.00645);
    EXPECT_NEAR(hip.y(), side * 0.0701, 1e-15);
    EXPECT_EQ(hip.z(), -0.11991);
    // The straight leg hangs from it: thigh + shank + ankle-to-contact below.
    const Eigen::Isometry3d sole = leg_fk(LegAngles{}, side, g);
    EXPECT_LT((sole.translation() - (hip + Eigen::Vector3d(0, 0, -(0.23453 + 0.2005 + 0.075)))).norm(), 1e-12);
    const IkResult ik = solve_leg_ik(sole, side, g, kComanLimits.of_side(side));
    const LegLimits lim = icub_limits(side);
    const IkResult own = solve_leg_ik(sole, side, g, lim);
    ASSERT_TRUE(own.ok) << own.failure;
    for (int i = 0; i < kLegJointCount; ++i) EXPECT_NEAR(own.angles[i], 0.0, 1e-6) << i;
    EXPECT_TRUE(ik.ok) << ik.failure;  // the straight leg is inside COMAN's limits too
  }
}

TEST(LegKinematicsIcub, ItsTighterAnkleLimitsAreReported) {
  // Reachable poses beyond iCub's ankle limits (pitch 0.611, roll 0.436 rad), which COMAN's
  // wider ones (1.2217, 0.6109) accept: the limits passed in are the ones checked.
  const LegGeometry g = icub_legs();
  const LegLimits lim = icub_limits(-1);
  const LegLimits& coman = kComanLimits.right;
  const Eigen::Isometry3d pitched = leg_fk(LegAngles{-0.5, 0.0, 0.0, 1.0, 0.0, 0.7}, -1, g);
  IkResult r = solve_leg_ik(pitched, -1, g, lim);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("AnkSag 0.7000 rad outside its limit (bound 0.6110 rad)"), std::string::npos) << r.failure;
  EXPECT_TRUE(solve_leg_ik(pitched, -1, g, coman).ok);
  const Eigen::Isometry3d rolled = leg_fk(LegAngles{-0.5, 0.0, 0.0, 1.0, -0.5, 0.2}, -1, g);
  r = solve_leg_ik(rolled, -1, g, lim);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("AnkLat -0.5000 rad outside its limit (bound -0.4360 rad)"), std::string::npos) << r.failure;
  EXPECT_TRUE(solve_leg_ik(rolled, -1, g, coman).ok);
  // Out of reach for iCub's shorter leg (0.435 m hip to ankle).
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = g.hip_centre(-1) + Eigen::Vector3d(0, 0, -(0.23453 + 0.2005 + 0.075 + 0.005));
  r = solve_leg_ik(far, -1, g, lim);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("out of reach: hip-ankle distance 0.4400 m > 0.4350 m"), std::string::npos) << r.failure;
}

}  // namespace
}  // namespace cpgwalk::engine
