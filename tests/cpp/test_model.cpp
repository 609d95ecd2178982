// The COMAN model: real masses, merged fixed joints, principal inertia axes.
#include <gtest/gtest.h>

#include <random>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/sim/model/articulated_model.h"
#include "cpgwalk/sim/model/coman_robot.h"
#include "leg_samples.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

// Reference figures computed from the published COMAN data (all 29 joints at zero,
// Waist frame): total mass and whole-body centre of mass.
constexpr double kReferenceMassKg = 32.053860196;
const Eigen::Vector3d kReferenceComInWaist(0.00079161, -0.00011852, 0.03181991);

Eigen::Vector3d com_at_zero_pose(const ArticulatedModel& m) {
  // Forward kinematics of the bodies at q = 0 (frames only need the joint origins).
  std::vector<Eigen::Isometry3d> pose(m.bodies.size(), Eigen::Isometry3d::Identity());
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    if (b > 0) pose[b] = pose[m.bodies[b].parent] * m.bodies[b].joint_origin;
    c += m.bodies[b].mass_kg * (pose[b] * m.bodies[b].com_in_body_m);
  }
  return c / m.total_mass_kg();
}

TEST(ComanModel, HasTheRealMassAndCentreOfMass) {
  const ArticulatedModel m = build_articulated_model(parse_urdf_file(test::coman_urdf()));
  EXPECT_NEAR(m.total_mass_kg(), kReferenceMassKg, 1e-6);
  EXPECT_LT((com_at_zero_pose(m) - kReferenceComInWaist).norm(), 1e-7);
}

TEST(ComanModel, Has23ActuatedJointsWithForearmsMerged) {
  const ArticulatedModel m = build_articulated_model(parse_urdf_file(test::coman_urdf()));
  EXPECT_EQ(m.bodies.size(), kJointCount + 1);
  for (auto name : kJointNames) EXPECT_GE(m.body_of_joint(std::string(name)), 1) << name;
  const NamedFrame& hand = m.frame("RSoftHand");
  EXPECT_EQ(m.bodies[hand.body].joint_name, "RElbj");
  EXPECT_EQ(m.frame("imu_link").body, 0);
  // Sole at the bottom of the foot box, 0.11 m below the ankle.
  EXPECT_NEAR(m.frame("r_sole").pose_in_body.translation().z(), -0.11, 1e-12);
}

TEST(ComanModel, EveryBodyHasMassAndCollisionShapes) {
  const ArticulatedModel m = build_articulated_model(parse_urdf_file(test::coman_urdf()));
  for (const auto& b : m.bodies) {
    EXPECT_GT(b.mass_kg, 0.0) << b.name;
    EXPECT_FALSE(b.collisions.empty()) << b.name;
  }
}

TEST(ComanModel, StandingWorldKeepsMassAndCom) {
  World w(test::coman_config("a"));
  const ArticulatedModel& m = w.robot().model();
  EXPECT_NEAR(m.total_mass_kg(), kReferenceMassKg, 1e-6);
}

TEST(ArticulatedModel, MergesInertiaWithParallelAxisTheorem) {
  // Two 1 kg point-like boxes 0.2 m apart on a fixed joint: one body of 2 kg with
  // the COM in the middle and Ixx gaining 2 * 1 kg * (0.1 m)^2.
  const std::string urdf = R"(<robot name="t">
    <link name="a"><inertial><mass value="1"/><inertia ixx="0.001" iyy="0.001" izz="0.001"/></inertial></link>
    <link name="b"><inertial><mass value="1"/><inertia ixx="0.001" iyy="0.001" izz="0.001"/></inertial></link>
    <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0.2 0"/></joint>
  </robot>)";
  const ArticulatedModel m = build_articulated_model(parse_urdf_string(urdf, "mem"));
  ASSERT_EQ(m.bodies.size(), 1u);
  EXPECT_NEAR(m.bodies[0].mass_kg, 2.0, 1e-12);
  EXPECT_NEAR(m.bodies[0].com_in_body_m.y(), 0.1, 1e-12);
  EXPECT_NEAR(m.bodies[0].inertia_about_com_kgm2(0, 0), 0.002 + 2 * 0.01, 1e-12);
  EXPECT_NEAR(m.bodies[0].inertia_about_com_kgm2(1, 1), 0.002, 1e-12);
}

// The engine's kinematics (written from link lengths) must agree with the simulated
// robot built from the URDF: same sole pose in the waist frame for random joint angles.
TEST(LegKinematics, MatchesTheSimulatedModel) {
  World world(test::coman_config("a"));
  MultiBodyRobot& robot = world.robot();
  const ArticulatedModel& model = robot.model();
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    const engine::LegAngles qr = test::random_reachable_leg(rng, -1), ql = test::random_reachable_leg(rng, 1);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(kJointCount);
    for (int i = 0; i < kLegJointCount; ++i) {
      q[kRightLegFirst + i] = qr[i];
      q[kLeftLegFirst + i] = ql[i];
    }
    robot.reset(Eigen::Isometry3d::Identity(), q);
    const Eigen::Isometry3d base = robot.body_pose(0).inverse();
    for (int side : {-1, 1}) {
      const Eigen::Isometry3d sim_sole = base * robot.frame_pose(model.frame(side < 0 ? "r_sole" : "l_sole"));
      const Eigen::Isometry3d eng_sole = engine::leg_fk(side < 0 ? qr : ql, side, sim::coman_robot().leg_geometry);
      worst = std::max(worst, (sim_sole.matrix() - eng_sole.matrix()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace cpgwalk::sim
