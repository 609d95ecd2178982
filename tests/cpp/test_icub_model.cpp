// iCub's URDF (from the installed icub-models package) in our articulated model through
// robots/icub.toml: its meshes replaced by boxes, the neck and wrists locked, the base
// turned x forward; and the model builder's and robot file's errors for what iCub needs
// (a mesh without a replacement, a bad lock, a missing package). COMAN's model is checked
// to be the same with and without its (empty) model options. The figures are the design
// report's measurements of the URDF (docs/design/icub/README.md sections 2.1-2.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <functional>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/leg_kinematics.h"
#include "cpgwalk/sim/control/fall_detector.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/env/locomotion_env.h"
#include "cpgwalk/sim/model/articulated_model.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/model/joint_signs.h"
#include "cpgwalk/sim/model/package_urdf.h"
#include "cpgwalk/sim/model/robot_file.h"
#include "cpgwalk/sim/model/urdf_model.h"
#include "robot_file_test_util.h"
#include "test_util.h"

namespace cpgwalk {
namespace {

const std::string kIcubFile = test::robot_file_path("icub");

/// iCub's text with the first `from` replaced by `to` (which must occur), parsed as
/// robots/icub.toml would be.
sim::RobotSpec edited_icub(const std::string& from, const std::string& to) {
  return test::edited_robot("icub", from, to, "edited_icub.toml");
}

/// The installed package's URDF (the tests need icub-models: scripts/setup.sh --test).
const sim::UrdfModel& icub_urdf() {
  static const sim::UrdfModel urdf = sim::parse_urdf_file(sim::load_robot_file(kIcubFile).resolved_urdf_path());
  return urdf;
}

sim::ArticulatedModel icub_model() {
  return sim::build_articulated_model(icub_urdf(), sim::load_robot_file(kIcubFile).model);
}

/// Each body's pose in the base frame at q = 0 (parents precede children).
std::vector<Eigen::Isometry3d> body_poses(const sim::ArticulatedModel& m) {
  std::vector<Eigen::Isometry3d> pose(m.bodies.size(), Eigen::Isometry3d::Identity());
  for (std::size_t b = 1; b < m.bodies.size(); ++b) pose[b] = pose[m.bodies[b].parent] * m.bodies[b].joint_origin;
  return pose;
}

Eigen::Vector3d frame_in_base(const sim::ArticulatedModel& m, const std::string& name,
                              const Eigen::Vector3d& point = Eigen::Vector3d::Zero()) {
  const sim::NamedFrame& f = m.frame(name);
  return body_poses(m)[f.body] * f.pose_in_body * point;
}

std::string model_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const sim::ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError";
  return "";
}

std::string robot_file_error(const std::string& from, const std::string& to) {
  return test::robot_file_error(test::edited_text(test::robot_file_text("icub"), from, to), "edited_icub.toml");
}

/// The world config that simulates `spec` (iCub's, or an edit of it, which must outlive the
/// world) from the URDF its file names, under the tests' physics.
sim::WorldConfig icub_config(const sim::RobotSpec& spec, const std::string& scenario = "a", std::uint64_t seed = 0) {
  sim::WorldConfig c;
  c.physics = test::test_physics();
  c.scenario = scenario;
  c.seed = seed;
  c.model_path = spec.resolved_urdf_path();
  c.robot = &spec;
  return c;
}

// ---- iCub loads ----

TEST(IcubModel, TheRobotFileNamesThePackagesModel) {
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  EXPECT_EQ(s.name, "icub");
  EXPECT_EQ(s.gym_name, "ICub");
  EXPECT_EQ(s.urdf_package.name, "icub-models");
  EXPECT_EQ(s.urdf_model, "iCubErzelli02");
  EXPECT_EQ(s.urdf_package.python_module, "icub_models");
  EXPECT_EQ(s.urdf_package.python_getter, "get_model_file");
  EXPECT_EQ(s.urdf_package.share_dir, "share/iCub/robots");
  EXPECT_EQ(s.urdf_package.install_extra, "icub");
  EXPECT_TRUE(s.urdf_path.empty());
  const std::filesystem::path urdf = s.resolved_urdf_path();
  EXPECT_EQ(urdf.filename(), "model.urdf");
  EXPECT_EQ(urdf.parent_path().filename(), "iCubErzelli02");
  EXPECT_TRUE(std::filesystem::is_regular_file(urdf)) << urdf;
}

TEST(IcubModel, Has23ActuatedJointsInComansRoleOrder) {
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  const sim::ArticulatedModel m = icub_model();
  ASSERT_EQ(s.joints.size(), kJointCount);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(s.joints[j].role, static_cast<int>(j)) << s.joints[j].name;
  // 32 revolute joints less 9 locked: the model's moving joints are exactly the file's.
  EXPECT_EQ(m.bodies.size(), kJointCount + 1);
  std::set<std::string> moving, listed;
  for (std::size_t b = 1; b < m.bodies.size(); ++b) moving.insert(m.bodies[b].joint_name);
  for (const sim::JointSpec& j : s.joints) listed.insert(j.name);
  EXPECT_EQ(moving, listed);
  for (const sim::LockedJoint& l : s.model.locked) EXPECT_EQ(m.body_of_joint(l.joint), -1) << l.joint;
  // The locked links ride on their parents' bodies: the head on the chest, the hands on the forearms.
  EXPECT_EQ(m.frame("head").body, m.frame("chest").body);
  EXPECT_EQ(m.frame("r_hand").body, m.body_of_joint("r_elbow"));
}

TEST(IcubModel, LockingAndReplacingShapesKeepTheUrdfsMass) {
  double urdf_mass = 0.0;
  for (const sim::UrdfLink& l : icub_urdf().links) urdf_mass += l.mass_kg;
  const sim::ArticulatedModel m = icub_model();
  EXPECT_NEAR(urdf_mass, 33.062, 0.001);  // the design's figure for every v2 model
  EXPECT_NEAR(m.total_mass_kg(), urdf_mass, 1e-9);
  EXPECT_NEAR(m.bodies[0].mass_kg, 5.09143, 1e-9);  // root_link alone: the torso pitch is a joint
}

TEST(IcubModel, EveryShapeIsABoxOfTheRobotFile) {
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  const sim::ArticulatedModel m = icub_model();
  std::size_t boxes = 0;
  for (const sim::RigidBody& b : m.bodies) {
    for (const sim::CollisionShape& c : b.collisions) {
      EXPECT_EQ(c.type, sim::ShapeType::kBox) << b.name;
      ++boxes;
    }
  }
  EXPECT_EQ(boxes, s.model.boxes.size());
  // Every URDF link with a mesh is boxed or dropped (else the build would have thrown).
  std::size_t with_meshes = 0;
  for (const sim::UrdfLink& l : icub_urdf().links) with_meshes += l.meshes.empty() ? 0 : 1;
  EXPECT_EQ(with_meshes, 39u);
  // The sole boxes are on the foot bodies, the bodies of the ankle roll joints.
  for (const char* side : {"r", "l"}) {
    const int foot = m.body_of_joint(std::string(side) + "_ankle_roll");
    ASSERT_GE(foot, 0);
    ASSERT_EQ(m.bodies[foot].collisions.size(), 1u) << side;
    EXPECT_NEAR(m.bodies[foot].collisions[0].box_size_m.x(), 0.195, 1e-12);
    EXPECT_NEAR(m.bodies[foot].collisions[0].box_size_m.y(), 0.095, 1e-12);
  }
}

TEST(IcubModel, TheBaseIsXForwardYLeftZUp) {
  const sim::ArticulatedModel m = icub_model();
  for (const char* side : {"right", "left"}) {
    const std::string sole = std::string(side) + "_sole";
    const std::string ankle = side == std::string("right") ? "r_ankle_2" : "l_ankle_2";
    // The toes (the sole box's front, 0.129 m ahead of the ankle) at +x from the ankle.
    const Eigen::Vector3d toe = frame_in_base(m, sole, Eigen::Vector3d(0.129, 0.0, 0.0));
    const Eigen::Vector3d ankle_at = frame_in_base(m, ankle);
    EXPECT_NEAR(toe.x() - ankle_at.x(), 0.129, 1e-3) << side;
    // The ankle straight above its contact sole.
    const Eigen::Vector3d contact = frame_in_base(m, sole);
    EXPECT_NEAR(ankle_at.z() - contact.z(), 0.075, 1e-3) << side;
    EXPECT_NEAR(ankle_at.x() - contact.x(), 0.0, 1e-3) << side;
  }
  // The right leg on -y.
  EXPECT_LT(frame_in_base(m, "right_sole").y(), -0.06);
  EXPECT_GT(frame_in_base(m, "left_sole").y(), 0.06);
  // The IMU has the base's axes, and the head is above the base.
  const sim::NamedFrame& imu = m.frame("imu");
  EXPECT_EQ(imu.body, 0);
  EXPECT_TRUE(imu.pose_in_body.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_GT(frame_in_base(m, "head").z(), 0.2);
}

TEST(IcubModel, TheSolesLieWhereTheUrdfPutsThem) {
  // Straight legs: hip centre 0.1199 below the base, thigh 0.23453, shank 0.2005, ankle to
  // contact plane 0.075; the soles 7.4 mm behind the base origin, 0.0701 to the sides.
  const sim::ArticulatedModel m = icub_model();
  const Eigen::Vector3d r = frame_in_base(m, "right_sole"), l = frame_in_base(m, "left_sole");
  for (const Eigen::Vector3d& p : {r, l}) {
    EXPECT_NEAR(p.z(), -(0.1199 + 0.23453 + 0.2005 + 0.075), 1e-3);
    EXPECT_NEAR(p.x(), -0.0073, 0.5e-3);
  }
  EXPECT_NEAR(r.y(), -0.07009, 0.2e-3);
  EXPECT_NEAR(l.y(), 0.07018, 0.2e-3);
  // The contact plane is 10.5 mm below the URDF's r_sole.
  EXPECT_NEAR(frame_in_base(m, "r_sole").z() - r.z(), 0.0105, 1e-12);
}

TEST(IcubModel, TheWholeBodyComIsWhereTheDesignMeasuredIt) {
  // COM at (-0.0121, 0, -0.0767) in the x-forward base (design section 2.5): the base's
  // turn applies to its own mass properties as well as its children.
  const sim::ArticulatedModel m = icub_model();
  const std::vector<Eigen::Isometry3d> pose = body_poses(m);
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (std::size_t b = 0; b < m.bodies.size(); ++b) com += m.bodies[b].mass_kg * (pose[b] * m.bodies[b].com_in_body_m);
  com /= m.total_mass_kg();
  EXPECT_NEAR(com.x(), -0.0121, 1e-3);
  EXPECT_NEAR(com.y(), 0.0, 1e-3);
  EXPECT_NEAR(com.z(), -0.0767, 1e-3);
}

// ---- joint signs against the roles ----

/// A frame's pose in the base frame with the actuated joints at `q` (vector order).
Eigen::Isometry3d frame_at(const sim::ArticulatedModel& m, const sim::RobotSpec& spec, const Eigen::VectorXd& q,
                           const std::string& name) {
  std::vector<Eigen::Isometry3d> pose(m.bodies.size(), Eigen::Isometry3d::Identity());
  for (std::size_t b = 1; b < m.bodies.size(); ++b) {
    const double angle = q[spec.joint_index(m.bodies[b].joint_name)];
    pose[b] = pose[m.bodies[b].parent] * m.bodies[b].joint_origin * Eigen::AngleAxisd(angle, m.bodies[b].axis_in_body);
  }
  const sim::NamedFrame& f = m.frame(name);
  return pose[f.body] * f.pose_in_body;
}

TEST(JointSigns, ComansAreAllPlusOneByConstruction) {
  // COMAN's roles are its own joints' axes: from its URDF in the source tree as from the
  // compiled-in copy, every sign is +1.0 exactly, and so COMAN's targets, observations and
  // residuals are the role values bit for bit (x * 1.0 == x).
  const sim::RobotSpec& spec = sim::coman_robot();
  const sim::ArticulatedModel m = sim::build_articulated_model(sim::parse_urdf_file(test::coman_urdf()), spec.model);
  const sim::RoleAxes axes = sim::role_axes_in_base(spec, m);
  const engine::JointSigns signs = sim::derive_joint_signs(spec, m);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(signs[j], 1.0) << kJointNames[j];
    EXPECT_EQ(sim::coman_joint_signs()[j], 1.0) << kJointNames[j];
    EXPECT_EQ(axes[j], sim::coman_role_axes()[j]) << kJointNames[j];  // the compiled-in URDF is the file
  }
  EXPECT_NEAR(axes[kWaistLat].x(), 0.9397, 1e-4);  // COMAN's tilted waist roll
  EXPECT_NEAR(axes[kRKneeSag].y(), 1.0, 1e-12);
  sim::World w(test::coman_config("a"));
  EXPECT_EQ(w.joint_signs(), engine::same_signs());
}

TEST(IcubJointSigns, ThirteenOfTwentyThreeTurnAgainstTheirRoles) {
  // The design's measurement (docs/design/icub/mirror_roles_iCubErzelli02.txt, from the URDF
  // by a separate Python tool): iCub's right and left legs are mirror images in their URDF
  // axes, so hip roll, hip yaw and ankle roll differ between the sides; both hip pitches and
  // knees turn against COMAN's.
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  const engine::JointSigns signs = sim::derive_joint_signs(s, icub_model());
  std::set<std::string> negative;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    ASSERT_TRUE(signs[j] == 1.0 || signs[j] == -1.0) << kJointNames[j];
    if (signs[j] < 0) negative.insert(s.joints[s.joint_with_role(static_cast<int>(j))].name);
  }
  const std::set<std::string> expected = {"torso_roll", "torso_yaw", "r_hip_pitch", "r_hip_roll", "r_hip_yaw",
                                          "r_knee", "r_ankle_roll", "l_hip_pitch", "l_knee", "r_shoulder_roll",
                                          "r_elbow", "l_shoulder_yaw", "l_elbow"};
  EXPECT_EQ(negative, expected);
  EXPECT_EQ(negative.size(), 13u);
  // The World derives the same from the model it simulates.
  sim::World w(icub_config(s));
  EXPECT_EQ(w.joint_signs(), signs);
}

TEST(IcubJointSigns, MakeTheEnginesLegKinematicsTheUrdfs) {
  // The engine's leg FK (role space, iCub's [legs.geometry]) against the URDF's chain driven
  // with joint = sign x role angle: over random leg poses the soles agree within the 0.94 mm
  // the idealised leg leaves (design 2.5) and the orientations exactly. One wrong sign, and
  // the sole lands centimetres away or turned.
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  const sim::ArticulatedModel m = icub_model();
  const engine::JointSigns signs = sim::derive_joint_signs(s, m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.4, 0.4), knee(0.0, 1.2);
  double worst_mm = 0.0, worst_rot = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kJointCount));
    for (int side : {-1, 1}) {
      engine::LegAngles a{};
      for (int i = 0; i < kLegJointCount; ++i) a[i] = i == 3 ? knee(rng) : u(rng);
      const int first = side < 0 ? kRightLegFirst : kLeftLegFirst;
      for (int i = 0; i < kLegJointCount; ++i) q[first + i] = signs[first + i] * a[i];
      const Eigen::Isometry3d engine_sole = engine::leg_fk(a, side, s.leg_geometry);
      const Eigen::Isometry3d urdf_sole = frame_at(m, s, q, side < 0 ? s.right_sole_frame : s.left_sole_frame);
      worst_mm = std::max(worst_mm, 1e3 * (engine_sole.translation() - urdf_sole.translation()).norm());
      worst_rot = std::max(worst_rot, (engine_sole.linear() - urdf_sole.linear()).cwiseAbs().maxCoeff());
    }
  }
  std::printf("iCub leg FK, engine vs URDF with the signs: %.3f mm, rotation entries %.2e\n", worst_mm, worst_rot);
  EXPECT_LT(worst_mm, 1.5);
  EXPECT_LT(worst_rot, 1e-9);
  // Without the signs (all +1) the same check fails by far.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(kJointCount));
  const engine::LegAngles bent{-0.3, 0.1, 0.1, 0.6, 0.1, -0.3};
  for (int i = 0; i < kLegJointCount; ++i) q[kRightLegFirst + i] = bent[i];
  const Eigen::Isometry3d engine_sole = engine::leg_fk(bent, -1, s.leg_geometry);
  const Eigen::Isometry3d unsigned_sole = frame_at(m, s, q, s.right_sole_frame);
  EXPECT_GT((engine_sole.translation() - unsigned_sole.translation()).norm(), 0.02);
  EXPECT_GT((engine_sole.linear() - unsigned_sole.linear()).cwiseAbs().maxCoeff(), 0.1);
}

TEST(IcubJointSigns, TheEnvObservesAndActsInRoleSpace) {
  // At a reset the robot stands in the engine's pose, so the observed joint angles are the
  // role-space standing pose exactly (sign x sign x role): knees flexed positive on both
  // sides as COMAN's, the elbows at COMAN's -0.4. A joint residual is a role-space offset:
  // on iCub's knee (sign -1) it lowers the knee joint's target.
  auto spec = std::make_shared<const sim::RobotSpec>(sim::load_robot_file(kIcubFile));
  sim::EnvConfig c;
  c.scenario = "a";
  c.physics = test::test_physics();
  c.robot = spec;
  c.residual_cutoff_hz = 0.0;  // unfiltered, to read the offset directly
  sim::LocomotionEnv env(c, 4);
  std::array<float, sim::kObservationSize> obs{};
  env.reset(std::nullopt, obs.data());
  const engine::JointSigns& signs = env.world().joint_signs();
  engine::EngineConfig role = sim::engine_config(*spec, engine::same_signs(), env.world().leg_limits());
  const engine::JointTargets role_pose = engine::WalkEngine::standing_pose(role);
  const int pos = sim::obs_offset(sim::ObsTerm::kJointPos);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(obs[pos + j], static_cast<float>(role_pose[j])) << kJointNames[j];
  }
  EXPECT_GT(obs[pos + kRKneeSag], 0.3f);
  EXPECT_GT(obs[pos + kLKneeSag], 0.3f);
  EXPECT_FLOAT_EQ(obs[pos + kRElbj], -0.4f);
  EXPECT_FLOAT_EQ(obs[pos + kLElbj], -0.4f);
  EXPECT_EQ(signs[kRKneeSag], -1.0);

  engine::JointTargets residual{};
  residual[kRKneeSag] = 0.05;
  residual[kLAnkSag] = 0.02;  // sign +1
  env.controller().set_joint_residuals(residual);
  env.controller().step();
  const engine::JointTargets& sent = env.controller().last_targets();
  const engine::JointTargets& engine_out = env.controller().last_output().joint_targets_rad;
  EXPECT_EQ(sent[kRKneeSag], engine_out[kRKneeSag] - 0.05);
  EXPECT_EQ(sent[kLAnkSag], engine_out[kLAnkSag] + 0.02);
  EXPECT_EQ(sent[kLKneeSag], engine_out[kLKneeSag]);
}

TEST(IcubJointSignErrors, AJointAboutAnotherAxisThanItsRoleIsNamed) {
  // r_hip_pitch and r_hip_roll given each other's roles: the hip roll joint turns about x,
  // 90 degrees from the hip pitch role's y. Refused when the robot is built, naming it.
  const std::string gains = "\nkp = 2000.0\nkd = 40.0\n[[joints]]\n";
  const sim::RobotSpec s = edited_icub("name = \"r_hip_pitch\"\nrole = \"RHipSag\"" + gains + "name = \"r_hip_roll\"\nrole = \"RHipLat\"",
                                       "name = \"r_hip_pitch\"\nrole = \"RHipLat\"" + gains + "name = \"r_hip_roll\"\nrole = \"RHipSag\"");
  const std::string e = model_error([&] { sim::derive_joint_signs(s, icub_model()); });
  EXPECT_HAS(e, "joint 'r_hip_roll' (role RHipSag) turns about (-1.000, ");
  EXPECT_HAS(e, "90.0 degrees from its role's axis (0.000, 1.000, 0.000) or its opposite (at most 25.8 accepted");
  EXPECT_HAS(e, "edited_icub.toml");
  EXPECT_HAS(model_error([&] { sim::World w(icub_config(s)); }), "joint 'r_hip_roll' (role RHipSag)");
}

// ---- iCub in Bullet ----

TEST(IcubStanding, HoldsAStraightLegPoseForThreeSecondsOnFlatGround) {
  // A joint hold at a simple pose (legs straight, arms slightly out, elbows bent inside
  // their URDF range [0.262, 1.85]) under the robot file's servo gains and the default
  // physics: the box feet carry the robot, the base stays up and level. This checks the
  // model and contacts; IcubStandsUnderTheEngine stands it at the engine's pose.
  // The robot file's spec as it is: the IK now places iCub's hips 0.12 m below the base
  // ([legs.geometry] hip_centre_z), so the World's own nominal pose (built before this test
  // sets its pose) is in reach, and the former stopgap com_above_base_m = 0.03 is not needed.
  const sim::RobotSpec spec = sim::load_robot_file(kIcubFile);
  const sim::WorldConfig c = icub_config(spec);
  sim::World w(c);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(spec.joints.size()));
  for (const char* j : {"r_shoulder_roll", "l_shoulder_roll"}) q[spec.joint_index(j)] = 0.15;
  for (const char* j : {"r_elbow", "l_elbow"}) q[spec.joint_index(j)] = 0.4;
  const sim::ArticulatedModel& m = w.robot().model();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 1.0;
  w.robot().reset(base, q);
  const double sole_z = std::min(w.robot().frame_pose(m.frame(spec.right_sole_frame)).translation().z(),
                                 w.robot().frame_pose(m.frame(spec.left_sole_frame)).translation().z());
  base.translation().z() = 1.0 - sole_z + 1e-3;  // 1 mm above the flat ground
  w.robot().reset(base, q);
  w.robot().set_targets(q, Eigen::VectorXd::Zero(q.size()));
  const double start_z = base.translation().z();
  EXPECT_NEAR(start_z, 0.1199 + 0.23453 + 0.2005 + 0.075 + 1e-3, 2e-3);  // the straight leg
  const int steps_per_s = static_cast<int>(std::lround(1.0 / w.time_step_s()));
  double min_z = INFINITY, max_z = -INFINITY, max_tilt = 0.0;
  for (int s = 0; s < 3 * steps_per_s; ++s) {
    ASSERT_EQ(w.step(1), 1) << "diverged at step " << s;
    const sim::BaseState b = w.base_state();
    if (s >= steps_per_s / 2) {  // after the drop onto the ground has settled
      min_z = std::min(min_z, b.position_m.z());
      max_z = std::max(max_z, b.position_m.z());
    }
    const Eigen::Vector3d up = b.orientation * Eigen::Vector3d::UnitZ();
    max_tilt = std::max(max_tilt, std::acos(std::clamp(up.z(), -1.0, 1.0)));
  }
  EXPECT_GT(min_z, start_z - 0.01);   // the soles' boxes carry it (no sinking, no fall)
  EXPECT_LT(max_z - min_z, 2e-3);     // at rest
  EXPECT_LT(max_tilt, 0.05);          // upright
  const Eigen::Vector3d p = w.base_state().position_m;
  EXPECT_LT(std::hypot(p.x(), p.y()), 0.01);  // no drift on the ground
  const sim::SensorReadings r = w.sensors();
  std::printf("iCub stand 3 s: base z %.4f m (start %.4f), range %.3f mm, max tilt %.4f rad, drift %.2f mm, "
              "feet %.1f + %.1f N\n", p.z(), start_z, 1e3 * (max_z - min_z), max_tilt, 1e3 * std::hypot(p.x(), p.y()),
              r.right_foot.force_world_n.z(), r.left_foot.force_world_n.z());
  EXPECT_TRUE(r.right_foot.in_contact && r.left_foot.in_contact);
  // Both feet share the weight (33.06 kg), within 20 %.
  const double weight = m.total_mass_kg() * c.physics.gravity_mps2;
  EXPECT_NEAR(r.right_foot.force_world_n.z() + r.left_foot.force_world_n.z(), weight, 0.05 * weight);
  EXPECT_GT(std::min(r.right_foot.force_world_n.z(), r.left_foot.force_world_n.z()), 0.3 * weight);
  EXPECT_FALSE(w.non_foot_contact());
}

class IcubStandsUnderTheEngine : public ::testing::TestWithParam<std::string> {};

TEST_P(IcubStandsUnderTheEngine, FiveSecondsWithTheStabilizer) {
  // The engine's own standing pose (its IK at iCub's default COM height, in role space,
  // through the derived joint signs) and its IMU stabilizer, Idle, on each scenario's start:
  // no fall by the env's rule, upright, both feet on the ground, the base where the engine
  // puts it.
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  sim::World w(icub_config(s, GetParam(), 7));
  sim::WalkController ctl(w);
  const long updates = std::lround(5.0 / ctl.update_period_s());
  double max_tilt = 0.0, min_height = INFINITY, max_height = -INFINITY;
  sim::FallReason fall = sim::FallReason::kNone;
  for (long k = 0; k < updates && fall == sim::FallReason::kNone; ++k) {
    ctl.step();
    fall = sim::check_fall(w);
    const sim::BaseState b = w.base_state();
    const Eigen::Vector3d up = b.orientation * Eigen::Vector3d::UnitZ();
    max_tilt = std::max(max_tilt, std::acos(std::clamp(up.z(), -1.0, 1.0)));
    if (k * ctl.update_period_s() >= 1.0) {  // after landing and settling
      const double ground = w.terrain_height(b.position_m.x(), b.position_m.y());
      const double h = b.position_m.z() - (std::isfinite(ground) ? ground : 0.0);
      min_height = std::min(min_height, h);
      max_height = std::max(max_height, h);
    }
  }
  const sim::SensorReadings r = w.sensors();
  std::printf("iCub stands 5 s on (%s) under the engine: %s, base %.4f-%.4f m above the ground, max tilt %.4f rad, "
              "feet %.1f + %.1f N, ik failures %ld\n", GetParam().c_str(), std::string(sim::to_string(fall)).c_str(),
              min_height, max_height, max_tilt, r.right_foot.force_world_n.z(), r.left_foot.force_world_n.z(),
              ctl.last_output().ik_failures);
  EXPECT_EQ(fall, sim::FallReason::kNone) << sim::to_string(fall);
  EXPECT_LT(max_tilt, 0.1);
  EXPECT_TRUE(r.right_foot.in_contact && r.left_foot.in_contact);
  EXPECT_EQ(ctl.last_output().ik_failures, 0L);
  // The engine's waist height over the soles (its COM height less the COM above the base),
  // within the settling of the servos and the terrain under the feet.
  EXPECT_NEAR(min_height, ctl.last_output().waist_height_m, 0.03);
  EXPECT_LT(max_height - min_height, 0.02);
}

INSTANTIATE_TEST_SUITE_P(AllScenarios, IcubStandsUnderTheEngine, ::testing::Values("a", "b", "c", "d"));

TEST(IcubWalks, TenSecondsForwardOnFlatGroundNearItsCommand) {
  // The engine's walk at iCub's robot-file parameters: 1 s standing, then 9 s at 0.1 m/s
  // forward. No fall, no IK failure (the IK keeps to iCub's own URDF limits; its COM height
  // of 0.545 m keeps the ankle pitch inside its 0.611 rad, where 0.52 had the IK refuse 513
  // of these 1800 walking updates), and the mean forward velocity within 0.02 m/s of the
  // command (COMAN's 5-minute walks are within 0.016).
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  sim::World w(icub_config(s));
  sim::WalkController ctl(w);
  const double period = ctl.update_period_s();
  const long stand = std::lround(1.0 / period), total = std::lround(10.0 / period);
  ctl.engine().set_command(engine::command_from_velocity(0.1, 0.0, 0.0, 0.3));
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  sim::FallReason fall = sim::FallReason::kNone;
  for (long k = 0; k < total && fall == sim::FallReason::kNone; ++k) {
    if (k == stand) {
      start = w.base_state().position_m;
      ctl.engine().set_walking(true);
    }
    ctl.step();
    fall = sim::check_fall(w);
    if (!ctl.last_output().ik_ok) ADD_FAILURE() << "IK failure: " << ctl.last_output().last_ik_failure;
  }
  const Eigen::Vector3d end = w.base_state().position_m;
  const double vx = (end.x() - start.x()) / (total * period - 1.0);
  std::printf("iCub walks 9 s at 0.1 m/s: %s, %ld steps, vx %.4f m/s, y drift %.3f m, ik failures %ld\n",
              std::string(sim::to_string(fall)).c_str(), ctl.last_output().steps, vx, end.y() - start.y(),
              ctl.last_output().ik_failures);
  EXPECT_EQ(fall, sim::FallReason::kNone) << sim::to_string(fall);
  EXPECT_EQ(ctl.last_output().ik_failures, 0L);
  EXPECT_GT(ctl.last_output().steps, 25);
  EXPECT_NEAR(vx, 0.1, 0.02);
}

// ---- the IK's joint limits: iCub's URDF ranges in role space ----

TEST(IcubLegLimits, AreItsUrdfRangesThroughItsJointSigns) {
  // Each leg joint's <limit lower upper> in role space: as it is for a +1 joint, negated and
  // swapped for a -1 joint (iCub's right knee [-2.164, 0.070] is [-0.070, 2.164], flexion
  // positive as the IK computes it). The World derives the same, and its engine keeps to them.
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  const sim::ArticulatedModel m = icub_model();
  const engine::JointSigns signs = sim::derive_joint_signs(s, m);
  const engine::LegLimitsPair limits = sim::derive_leg_limits(s, m, signs);
  for (int side : {-1, 1}) {
    const int first = side < 0 ? kRightLegFirst : kLeftLegFirst;
    for (int i = 0; i < kLegJointCount; ++i) {
      const int role = first + i;
      const std::string& name = s.joints[s.joint_with_role(role)].name;
      const sim::UrdfJoint& j = *std::find_if(icub_urdf().joints.begin(), icub_urdf().joints.end(),
                                              [&](const sim::UrdfJoint& u) { return u.name == name; });
      const double lower = signs[role] > 0 ? j.lower_rad : -j.upper_rad;
      const double upper = signs[role] > 0 ? j.upper_rad : -j.lower_rad;
      EXPECT_EQ(limits.of_side(side).lower[i], lower) << name;
      EXPECT_EQ(limits.of_side(side).upper[i], upper) << name;
    }
  }
  // The design's figures (section 2.2), rounded: the ankle pitch half of COMAN's 1.2217.
  EXPECT_NEAR(limits.right.lower[5], -0.611, 1e-3);
  EXPECT_NEAR(limits.right.upper[5], 0.611, 1e-3);
  EXPECT_NEAR(limits.right.lower[3], -0.070, 1e-3);
  EXPECT_NEAR(limits.right.upper[3], 2.164, 1e-3);
  EXPECT_NEAR(limits.left.lower[1], -0.349, 1e-3);   // HipLat, the left leg abducting positive
  EXPECT_NEAR(limits.left.upper[1], 2.094, 1e-3);
  EXPECT_NEAR(limits.right.lower[1], -2.094, 1e-3);
  EXPECT_NEAR(limits.right.upper[1], 0.349, 1e-3);
  sim::World w(icub_config(s));
  sim::WalkController ctl(w);
  for (const engine::LegLimitsPair* p : {&w.leg_limits(), &ctl.engine().config().robot.leg_limits}) {
    EXPECT_EQ(p->right.lower, limits.right.lower);
    EXPECT_EQ(p->right.upper, limits.right.upper);
    EXPECT_EQ(p->left.lower, limits.left.lower);
    EXPECT_EQ(p->left.upper, limits.left.upper);
  }
}

TEST(IcubLegLimits, TheEnginesIkRefusesAnAnklePitchBeyondIcubsRange) {
  // A sole pose that needs 0.7 rad of ankle pitch (reachable: COMAN's 1.2217 rad would take
  // it) is refused by the IK of the engine that drives iCub, naming the joint, the angle
  // and iCub's bound: the report COMAN's limits give (on which WalkEngine holds the leg's
  // last solution and counts an IK failure).
  const sim::RobotSpec s = sim::load_robot_file(kIcubFile);
  sim::World w(icub_config(s));
  sim::WalkController ctl(w);
  const engine::RobotModel& robot = ctl.engine().config().robot;
  for (int side : {-1, 1}) {
    const Eigen::Isometry3d pitched = engine::leg_fk(engine::LegAngles{-0.5, 0.0, 0.0, 1.0, 0.0, 0.7}, side, robot.legs);
    const engine::IkResult r = engine::solve_leg_ik(pitched, side, robot.legs, robot.leg_limits.of_side(side));
    EXPECT_FALSE(r.ok);
    EXPECT_HAS(r.failure, "AnkSag 0.7000 rad outside its limit (bound 0.6109 rad)");
    EXPECT_TRUE(engine::solve_leg_ik(pitched, side, robot.legs, sim::coman_leg_limits().of_side(side)).ok);
    const Eigen::Isometry3d inside = engine::leg_fk(engine::LegAngles{-0.5, 0.0, 0.0, 1.0, 0.0, 0.6}, side, robot.legs);
    EXPECT_TRUE(engine::solve_leg_ik(inside, side, robot.legs, robot.leg_limits.of_side(side)).ok);
  }
}

TEST(IcubModelErrors, AUrdfJointWithLowerAboveUpperNamesTheFileTheJointAndTheValues) {
  // iCub's URDF with r_ankle_pitch's bounds swapped, read as a file: refused when parsed.
  std::ifstream in(sim::load_robot_file(kIcubFile).resolved_urdf_path());
  std::ostringstream text;
  text << in.rdbuf();
  std::string swapped = text.str();
  const std::size_t joint = swapped.find("<joint name=\"r_ankle_pitch\"");
  ASSERT_NE(joint, std::string::npos);
  const std::string from = "lower=\"-0.6108652381980153\" upper=\"0.6108652381980153\"";
  const std::size_t at = swapped.find(from, joint);
  ASSERT_NE(at, std::string::npos);
  swapped.replace(at, from.size(), "lower=\"0.6108652381980153\" upper=\"-0.6108652381980153\"");
  const std::string path = testing::TempDir() + "swapped_limits.urdf";
  std::ofstream(path) << swapped;
  const std::string e = model_error([&] { sim::parse_urdf_file(path); });
  EXPECT_HAS(e, path);
  EXPECT_HAS(e, "<joint name=\"r_ankle_pitch\"> <limit>");
  EXPECT_HAS(e, "lower 0.6109 above upper -0.6109");
  std::remove(path.c_str());
}

// ---- what iCub needs of the loader, refused when wrong ----

TEST(IcubModelErrors, AMeshWithoutAReplacementNamesTheLinkTheMeshAndTheRobotFile) {
  const sim::RobotSpec s = edited_icub("  { link = \"r_lower_leg\",", "  # { link = \"r_lower_leg\",");
  const std::string e = model_error([&] { sim::build_articulated_model(icub_urdf(), s.model); });
  EXPECT_HAS(e, "<link name=\"r_lower_leg\">");
  EXPECT_HAS(e, "sim_sea_2-5_r_shank_prt-binary.stl");
  EXPECT_HAS(e, "edited_icub.toml [collision]");
  // Without a robot file's options, the first mesh stops the build.
  const std::string plain = model_error([&] { sim::build_articulated_model(icub_urdf()); });
  EXPECT_HAS(plain, "mesh collision");
  EXPECT_HAS(plain, "has no replacement");
}

TEST(IcubModelErrors, ALockedJointMustBeAMovingJointOfTheUrdfInsideItsLimits) {
  const std::string unknown = model_error([&] {
    sim::build_articulated_model(icub_urdf(), edited_icub("neck_pitch = 0.0", "neck_pich = 0.0").model);
  });
  EXPECT_HAS(unknown, "edited_icub.toml [lock] neck_pich: no joint 'neck_pich'");
  const std::string fixed = model_error([&] {
    sim::build_articulated_model(icub_urdf(), edited_icub("neck_pitch = 0.0", "r_sole_fixed_joint = 0.0").model);
  });
  EXPECT_HAS(fixed, "[lock] r_sole_fixed_joint: joint 'r_sole_fixed_joint' is not revolute");
  const std::string limits = model_error([&] {
    sim::build_articulated_model(icub_urdf(), edited_icub("neck_pitch = 0.0", "neck_pitch = 1.0").model);
  });
  EXPECT_HAS(limits, "[lock] neck_pitch = 1.000000: outside the joint's URDF limits [-0.698132, 0.383972] rad");
  // An actuated joint cannot be locked; an angle beyond a half turn is no angle.
  EXPECT_HAS(robot_file_error("neck_pitch = 0.0", "r_knee = 0.0"),
             "[lock] r_knee: joint 'r_knee' is in [[joints]]: a joint is actuated or locked, not both");
  EXPECT_HAS(robot_file_error("neck_pitch = 0.0", "neck_pitch = 4.0"), "[lock] neck_pitch: 4 must be in [-3.14159");
}

TEST(IcubModelErrors, ABadBoxOrFrameIsRefusedNamingTheField) {
  EXPECT_HAS(robot_file_error("size = [0.195, 0.095, 0.02]", "size = [0.195, 0.0, 0.02]"),
             "[collision] boxes #1 size: 0 must be in (0, 2] m");
  EXPECT_HAS(robot_file_error("size = [0.195, 0.095, 0.02]", "size = [0.195, 0.095]"),
             "[collision] boxes #1 size: expected three numbers, got 2");
  EXPECT_HAS(robot_file_error("\"r_foot\", \"l_foot\",", "\"r_foot\", \"r_foot\","),
             "[collision] drop: link 'r_foot' is named twice");
  EXPECT_HAS(robot_file_error("rpy = [0.0, 0.0, 3.141592653589793]\n", "rpy = [0.0, 0.0, 7.0]\n"),
             "[base] rpy: 7 must be in [-3.14159");
  const std::string no_parent = model_error([&] {
    sim::build_articulated_model(icub_urdf(), edited_icub("parent = \"r_sole\"", "parent = \"r_soul\"").model);
  });
  EXPECT_HAS(no_parent, "[frames] right_sole: no parent link 'r_soul'");
  const std::string no_link = model_error([&] {
    sim::build_articulated_model(icub_urdf(), edited_icub("link = \"r_sole\"", "link = \"r_soul\"").model);
  });
  EXPECT_HAS(no_link, "[collision] boxes: no link 'r_soul'");
}

TEST(IcubModelErrors, TheUrdfSourceIsAPathOrAPackagesModelWithEveryFieldChecked) {
  EXPECT_HAS(robot_file_error("package = \"icub-models\"", "package = \"icub models; rm\""),
             "edited_icub.toml:19:11: [urdf] package: 'icub models; rm' must be a pip distribution's name");
  EXPECT_HAS(robot_file_error("package = \"icub-models\"", "package = \"-icub\""),
             "[urdf] package: '-icub' must be a pip distribution's name");
  EXPECT_HAS(robot_file_error("model = \"iCubErzelli02\"", "model = \"../../etc\""),
             "[urdf] model: '../../etc' must be a model's name, not a path");
  EXPECT_HAS(robot_file_error("model = \"iCubErzelli02\"", "model = \"iCubErzelli02\"\npath = \"x.urdf\""),
             "give either path or package + model, not both");
  // python_module is imported: an absolute dotted name and nothing else.
  for (const char* bad : {"os; import sys", ".icub_models", "icub_models.", "icub-models", "icub_models..x", "1cub",
                          "icub_models/x", "__import__('os')"}) {
    EXPECT_HAS(robot_file_error("python_module = \"icub_models\"", std::string("python_module = \"") + bad + "\""),
               std::string("[urdf] python_module: '") + bad + "' must be an absolute module name: ASCII identifiers "
               "joined by '.' (it is imported)");
  }
  (void)edited_icub("python_module = \"icub_models\"", "python_module = \"icub_models.sub_2\"");  // dotted is fine
  for (const char* bad : {"get_model_file()", "_private", "a.b", "", "9x"}) {
    const std::string m =
        robot_file_error("python_getter = \"get_model_file\"", std::string("python_getter = \"") + bad + "\"");
    EXPECT_HAS(m, "[urdf] python_getter: ");
    EXPECT_HAS(m, *bad ? "must be a public function's name" : "must not be empty");
  }
  // share_dir is joined to each install prefix: it must stay below it.
  for (const char* bad : {"/usr/share/iCub/robots", "share/../../etc", "share//iCub", "share/iCub/", "./share",
                          "share\\iCub"}) {
    // A TOML literal string ('...'): the backslash reaches the parser as it is.
    EXPECT_HAS(robot_file_error("share_dir = \"share/iCub/robots\"", std::string("share_dir = '") + bad + "'"),
               std::string("[urdf] share_dir: '") + bad + "' must be a relative path below the install prefix");
  }
  EXPECT_HAS(robot_file_error("install_extra = \"icub\"", "install_extra = \"icub] evil[\""),
             "[urdf] install_extra: 'icub] evil[' must be an extra's name");
  EXPECT_HAS(robot_file_error("install_extra = \"icub\"", "install_extra = 3"),
             "[urdf] install_extra: expected a string");
  // A file that names a package gives every field its two readers need (install_extra is optional).
  for (const char* field : {"model = \"iCubErzelli02\"", "python_module = \"icub_models\"",
                            "python_getter = \"get_model_file\"", "share_dir = \"share/iCub/robots\""}) {
    const std::string key = std::string(field).substr(0, std::string(field).find(' '));
    EXPECT_HAS(robot_file_error(field, ""), "[urdf] " + key + ": missing (");
  }
  EXPECT_TRUE(edited_icub("install_extra = \"icub\"", "").urdf_package.install_extra.empty());
  // The package's fields are refused beside a path, and alone without a package.
  EXPECT_HAS(robot_file_error("package = \"icub-models\"", "path = \"x.urdf\""),
             "[urdf] path: give either path or package + model, not both (model is given too)");
  EXPECT_HAS(robot_file_error("package = \"icub-models\"", ""),
             "[urdf] path: missing (the URDF: path = \"...\" relative to this file, or an installed package's model");
  EXPECT_HAS(robot_file_error("package = \"icub-models\"", "package = \"icub-models\"\nurdf_dir = \"x\""),
             "[urdf] urdf_dir: unknown field");
}

TEST(IcubModelErrors, AMissingPackageIsNamedWithItsPipCommandAndWhereItWasLooked) {
  const std::filesystem::path empty = std::filesystem::temp_directory_path() / "cpgwalk_no_icub_models";
  std::filesystem::create_directories(empty);
  const sim::UrdfPackage icub_models = sim::load_robot_file(kIcubFile).urdf_package;
  try {
    sim::find_package_urdf(icub_models, "iCubErzelli02", {empty.string()});
    ADD_FAILURE() << "found a URDF in an empty prefix";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_HAS(m, "needs the icub-models package");
    EXPECT_HAS(m, "pip install 'cpgwalk[icub]' (or pip install icub-models)");
    EXPECT_HAS(m, (empty / "share/iCub/robots/iCubErzelli02/model.urdf").string());
  }
  // A model the package does not have is refused the same way.
  const sim::RobotSpec s = edited_icub("model = \"iCubErzelli02\"", "model = \"iCubNowhere01\"");
  try {
    (void)s.resolved_urdf_path();
    ADD_FAILURE() << "resolved a model the package lacks";
  } catch (const sim::RobotFileError& e) {
    EXPECT_HAS(std::string(e.what()), "edited_icub.toml: [urdf]: robot 'icub': the URDF 'iCubNowhere01' needs the icub-models package");
  }
  std::filesystem::remove_all(empty);
}

TEST(IcubModelErrors, ARobotFileNamingAnotherPackageNeedsNoCode) {
  // Another (not installed) package, declared in the robot file alone: the parser takes it,
  // and resolving its URDF names that package, its pip command and where it looked.
  const std::pair<std::string, std::string> edits[] = {
      {"\"icub-models\"", "\"acme-robot-models\""},
      {"\"icub_models\"", "\"acme_robot_models.urdf\""},
      {"\"get_model_file\"", "\"urdf_of\""},
      {"\"share/iCub/robots\"", "\"share/acme/robots\""},
      {"install_extra = \"icub\"", ""}};
  std::string text = test::robot_file_text("icub");
  for (const auto& [from, to] : edits) text = test::edited_text(text, from, to);
  const sim::RobotSpec s = sim::parse_robot_file(text, "acme.toml", CPGWALK_ROBOTS_DIR);
  EXPECT_EQ(s.urdf_package.name, "acme-robot-models");
  EXPECT_EQ(s.urdf_package.python_module, "acme_robot_models.urdf");
  try {
    (void)s.resolved_urdf_path();
    ADD_FAILURE() << "found acme-robot-models";
  } catch (const sim::RobotFileError& e) {
    const std::string m = e.what();
    EXPECT_HAS(m, "acme.toml: [urdf]: robot 'icub': the URDF 'iCubErzelli02' needs the acme-robot-models package, "
                  "which is not installed here: pip install acme-robot-models into the environment");
    EXPECT_HAS(m, "share/acme/robots/iCubErzelli02/model.urdf");
    EXPECT_EQ(m.find("cpgwalk["), std::string::npos) << m;  // no extra declared, none offered
  }
}

// ---- the URDF reader ----

TEST(UrdfMeshes, AreRecordedAndAFixedJointMayHaveAZeroAxis) {
  const std::string urdf = R"(<robot name="m">
    <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial>
      <collision><origin xyz="0 0 0.5"/><geometry><mesh filename="package://x/a.stl" scale="0.001 0.001 0.001"/></geometry></collision>
      <collision><geometry><box size="1 1 1"/></geometry></collision></link>
    <link name="b"/>
    <joint name="j" type="fixed"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>
  </robot>)";
  const sim::UrdfModel m = sim::parse_urdf_string(urdf, "mem");
  ASSERT_EQ(m.links[0].meshes.size(), 1u);
  EXPECT_EQ(m.links[0].meshes[0].filename, "package://x/a.stl");
  EXPECT_NEAR(m.links[0].meshes[0].scale.x(), 0.001, 1e-15);
  EXPECT_NEAR(m.links[0].meshes[0].origin.translation().z(), 0.5, 1e-15);
  EXPECT_EQ(m.links[0].collisions.size(), 1u);
  // A moving joint still needs an axis.
  std::string revolute = urdf;
  revolute.replace(revolute.find("type=\"fixed\">"), 13, "type=\"revolute\"><limit effort=\"1\" velocity=\"1\"/>");
  try {
    sim::parse_urdf_string(revolute, "mem");
    ADD_FAILURE() << "a revolute joint without an axis parsed";
  } catch (const sim::ModelError& e) {
    EXPECT_HAS(std::string(e.what()), "joint axis has zero length");
  }
}

// ---- COMAN unchanged ----

TEST(ComanModelOptions, AreEmptyAndBuildTheSameModel) {
  const sim::RobotSpec s = sim::load_robot_file(std::string(CPGWALK_ROBOTS_DIR) + "/coman.toml");
  EXPECT_FALSE(s.model.rebase);
  EXPECT_TRUE(s.model.locked.empty() && s.model.boxes.empty() && s.model.drop_collisions.empty() &&
              s.model.frames.empty());
  const sim::UrdfModel urdf = sim::parse_urdf_file(test::coman_urdf());
  const sim::ArticulatedModel a = sim::build_articulated_model(urdf), b = sim::build_articulated_model(urdf, s.model);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].mass_kg, b.bodies[i].mass_kg);
    EXPECT_EQ(a.bodies[i].com_in_body_m, b.bodies[i].com_in_body_m);
    EXPECT_EQ(a.bodies[i].inertia_about_com_kgm2, b.bodies[i].inertia_about_com_kgm2);
    EXPECT_EQ(a.bodies[i].joint_origin.matrix(), b.bodies[i].joint_origin.matrix());
    ASSERT_EQ(a.bodies[i].collisions.size(), b.bodies[i].collisions.size());
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
}

}  // namespace
}  // namespace cpgwalk
