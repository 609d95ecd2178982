// The robot file parser (cpp/sim/model/robot_file.cpp) and COMAN's robot file
// (robots/coman.toml): the file holds exactly COMAN's numbers, bit for bit (the goldens
// depend on them), and a bad file fails with a message naming the file, the line, the
// field, the value and what is accepted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/engine/walk_parameters.h"
#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/model/robot_file.h"
#include "engine_test_robot.h"
#include "robot_file_test_util.h"

namespace cpgwalk {
namespace {

const std::string kComanFile = std::string(CPGWALK_ROBOTS_DIR) + "/coman.toml";

std::string coman_text() { return test::robot_file_text("coman"); }

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
#define EXPECT_BITS(a, b) EXPECT_EQ(bits(a), bits(b)) << #a << " = " << (a) << " vs " << #b << " = " << (b)

// ---- COMAN's file equals today's literals ----

TEST(RobotFile, ComanJointsAreTheJointLayoutInOrderWithTheirRoles) {
  const sim::RobotSpec s = sim::load_robot_file(kComanFile);
  EXPECT_EQ(s.name, "coman");
  EXPECT_EQ(s.gym_name, "Coman");
  EXPECT_EQ(s.base_link, "Waist");
  ASSERT_EQ(s.joints.size(), kJointCount);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(s.joints[j].name, kJointNames[j]);
    EXPECT_EQ(s.joints[j].role, static_cast<int>(j));
  }
}

TEST(RobotFile, ComanUrdfResolvesToTheShippedModel) {
  const sim::RobotSpec s = sim::load_robot_file(kComanFile);
  EXPECT_EQ(s.urdf_path, "../assets/coman/coman.urdf");
  std::ifstream urdf(s.resolved_urdf_path());
  EXPECT_TRUE(urdf.good()) << s.resolved_urdf_path();
}

TEST(RobotFile, ComanFrames) {
  const sim::RobotSpec s = sim::load_robot_file(kComanFile);
  EXPECT_EQ(s.right_sole_frame, "r_sole");
  EXPECT_EQ(s.left_sole_frame, "l_sole");
  EXPECT_EQ(s.imu_frame, "imu_link");
  EXPECT_EQ(s.torso_frame, "torso");
}

TEST(RobotFile, ComanServoGainsAreStiffWithSofterAnkles) {
  const sim::RobotSpec s = sim::load_robot_file(kComanFile);
  EXPECT_BITS(s.default_kp_nm_per_rad, 1000.0);
  EXPECT_BITS(s.default_kd_nms_per_rad, 20.0);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const bool ankle = j == kRAnkLat || j == kRAnkSag || j == kLAnkLat || j == kLAnkSag;
    SCOPED_TRACE(std::string(kJointNames[j]));
    EXPECT_BITS(s.joints[j].kp_nm_per_rad, ankle ? 500.0 : 1000.0);
    EXPECT_BITS(s.joints[j].kd_nms_per_rad, ankle ? 5.0 : 20.0);
  }
}

TEST(RobotFile, ComanLegsStandingAndFallHeightAreTheLiterals) {
  const sim::RobotSpec s = sim::load_robot_file(kComanFile);
  EXPECT_EQ(s.leg_geometry.ankle_order, engine::AnkleOrder::kRollPitch);
  EXPECT_EQ(s.right_leg_root, "RHipSag");
  EXPECT_EQ(s.left_leg_root, "LHipSag");
  const engine::LegGeometry g = test::coman_test_legs();
  EXPECT_BITS(s.leg_geometry.hip_centre_x_m, 0.0);
  EXPECT_BITS(s.leg_geometry.hip_centre_z_m, 0.0);
  EXPECT_BITS(s.leg_geometry.hip_pitch_offset_y_m, 0.023);
  EXPECT_BITS(s.leg_geometry.hip_roll_offset_y_m, 0.0496);
  EXPECT_BITS(s.leg_geometry.thigh_upper_m, 0.1024);
  EXPECT_BITS(s.leg_geometry.thigh_lower_m, 0.1234);
  EXPECT_BITS(s.leg_geometry.shank_m, 0.201);
  EXPECT_BITS(s.leg_geometry.ankle_to_sole_m, 0.11);
  EXPECT_BITS(s.leg_geometry.hip_pitch_offset_y_m, g.hip_pitch_offset_y_m);
  EXPECT_BITS(s.leg_geometry.hip_roll_offset_y_m, g.hip_roll_offset_y_m);
  EXPECT_BITS(s.leg_geometry.thigh_upper_m, g.thigh_upper_m);
  EXPECT_BITS(s.leg_geometry.thigh_lower_m, g.thigh_lower_m);
  EXPECT_BITS(s.leg_geometry.shank_m, g.shank_m);
  EXPECT_BITS(s.leg_geometry.ankle_to_sole_m, g.ankle_to_sole_m);
  // World::place_robot_on_ground's former grid over the 0.2 x 0.1 m foot.
  const double probe_x[] = {-0.07, -0.02, 0.03, 0.08, 0.13}, probe_y[] = {-0.05, 0.0, 0.05};
  ASSERT_EQ(s.ground_probe_x_m.size(), 5u);
  ASSERT_EQ(s.ground_probe_y_m.size(), 3u);
  for (int i = 0; i < 5; ++i) EXPECT_BITS(s.ground_probe_x_m[i], probe_x[i]);
  for (int i = 0; i < 3; ++i) EXPECT_BITS(s.ground_probe_y_m[i], probe_y[i]);

  EXPECT_BITS(s.fall_height_m, 0.30);
  EXPECT_BITS(s.com_above_base_m, 0.0318);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    SCOPED_TRACE(std::string(kJointNames[j]));
    if (j != kRShLat && j != kLShLat && j != kRElbj && j != kLElbj) EXPECT_BITS(s.upper_body_pose_rad[j], 0.0);
  }
  EXPECT_BITS(s.upper_body_pose_rad[kRShLat], -0.15);
  EXPECT_BITS(s.upper_body_pose_rad[kLShLat], 0.15);
  EXPECT_BITS(s.upper_body_pose_rad[kRElbj], -0.4);
  EXPECT_BITS(s.upper_body_pose_rad[kLElbj], -0.4);
}

TEST(RobotFile, ComanWalkParametersFillTheRowsTheEngineLeavesToTheRobot) {
  const sim::RobotSpec s = sim::load_robot_file(kComanFile);
  ASSERT_EQ(s.params.size(), 5u);
  // By name: a TOML table has no order.
  const double literal[5][3] = {{3.0, 0.0, 8.0}, {0.52, 0.44, 0.55}, {0.1452, 0.12, 0.20},
                                {60.0, 5.0, 400.0}, {0.015, 0.0, 0.04}};
  const char* names[5] = {"arm_swing", "com_height", "foot_separation", "touchdown_force", "zmp_inset"};
  const engine::ParamTable table = sim::robot_param_table(s);
  for (int i = 0; i < 5; ++i) {
    const sim::ParamOverride& o = s.params[i];
    SCOPED_TRACE(o.name);
    EXPECT_EQ(o.name, names[i]);
    EXPECT_BITS(o.default_value, literal[i][0]);
    EXPECT_BITS(o.lower, literal[i][1]);
    EXPECT_BITS(o.upper, literal[i][2]);
    const engine::Param p = engine::WalkParameters::from_name(o.name);
    EXPECT_TRUE(engine::robot_sets(p));  // the shared table leaves it to the robot
    const engine::ParamInfo& row = table[static_cast<std::size_t>(p)];
    EXPECT_BITS(row.default_value, o.default_value);
    EXPECT_BITS(row.lower, o.lower);
    EXPECT_BITS(row.upper, o.upper);
  }
  // The other rows are the shared table's.
  for (std::size_t i = 0; i < engine::kParamCount; ++i) {
    if (engine::robot_sets(static_cast<engine::Param>(i))) continue;
    EXPECT_BITS(table[i].default_value, engine::param_table()[i].default_value);
  }
}

TEST(RobotFile, ComanCommandLimitsAreTheFormerLiterals) {
  // walk_command.h's CommandLimits held {-0.06, -0.04, 0.0, -0.35, 0.2} to {0.08, 0.04, 0.08, 0.35, 0.5}.
  const sim::RobotSpec s = sim::load_robot_file(kComanFile);
  const engine::CommandLimits& l = s.command_limits;
  EXPECT_BITS(l.lower.step_length_m, -0.06);
  EXPECT_BITS(l.upper.step_length_m, 0.08);
  EXPECT_BITS(l.lower.step_width_m, -0.04);
  EXPECT_BITS(l.upper.step_width_m, 0.04);
  EXPECT_BITS(l.lower.step_height_m, 0.0);
  EXPECT_BITS(l.upper.step_height_m, 0.08);
  EXPECT_BITS(l.lower.rotation_rad, -0.35);
  EXPECT_BITS(l.upper.rotation_rad, 0.35);
  EXPECT_BITS(l.lower.duration_s, 0.2);
  EXPECT_BITS(l.upper.duration_s, 0.5);
  // The engine receives them with the rest of the robot.
  const engine::WalkEngine e(sim::engine_config(s, sim::coman_joint_signs(), sim::coman_leg_limits()));
  EXPECT_BITS(e.config().robot.command_limits.upper.rotation_rad, 0.35);
}

TEST(RobotFile, TheEngineTestRobotIsComansFile) {
  // The engine-only tests drive a hand-built COMAN (engine_test_robot.h): it must be
  // exactly what the robot file gives the engine.
  const engine::RobotModel file =
      sim::engine_robot_model(sim::load_robot_file(kComanFile), sim::coman_joint_signs(), sim::coman_leg_limits());
  const engine::RobotModel hand = test::coman_test_robot();
  EXPECT_BITS(file.com_above_waist_m, hand.com_above_waist_m);
  EXPECT_EQ(file.legs.ankle_order, hand.legs.ankle_order);
  EXPECT_BITS(file.legs.hip_centre_x_m, hand.legs.hip_centre_x_m);
  EXPECT_BITS(file.legs.hip_centre_z_m, hand.legs.hip_centre_z_m);
  EXPECT_BITS(file.legs.hip_pitch_offset_y_m, hand.legs.hip_pitch_offset_y_m);
  EXPECT_BITS(file.legs.hip_roll_offset_y_m, hand.legs.hip_roll_offset_y_m);
  EXPECT_BITS(file.legs.thigh_upper_m, hand.legs.thigh_upper_m);
  EXPECT_BITS(file.legs.thigh_lower_m, hand.legs.thigh_lower_m);
  EXPECT_BITS(file.legs.shank_m, hand.legs.shank_m);
  EXPECT_BITS(file.legs.ankle_to_sole_m, hand.legs.ankle_to_sole_m);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_BITS(file.upper_body_pose[j], hand.upper_body_pose[j]);
  // The leg limits from COMAN's URDF are the numbers the IK had compiled in, bit for bit.
  for (int side : {-1, 1}) {
    for (int i = 0; i < kLegJointCount; ++i) {
      EXPECT_BITS(file.leg_limits.of_side(side).lower[i], hand.leg_limits.of_side(side).lower[i]);
      EXPECT_BITS(file.leg_limits.of_side(side).upper[i], hand.leg_limits.of_side(side).upper[i]);
    }
  }
  const engine::WalkCommand* file_limits[] = {&file.command_limits.lower, &file.command_limits.upper};
  const engine::WalkCommand* hand_limits[] = {&hand.command_limits.lower, &hand.command_limits.upper};
  for (int b = 0; b < 2; ++b) {
    EXPECT_BITS(file_limits[b]->step_length_m, hand_limits[b]->step_length_m);
    EXPECT_BITS(file_limits[b]->step_width_m, hand_limits[b]->step_width_m);
    EXPECT_BITS(file_limits[b]->step_height_m, hand_limits[b]->step_height_m);
    EXPECT_BITS(file_limits[b]->rotation_rad, hand_limits[b]->rotation_rad);
    EXPECT_BITS(file_limits[b]->duration_s, hand_limits[b]->duration_s);
  }
  for (std::size_t i = 0; i < engine::kParamCount; ++i) {
    SCOPED_TRACE(std::string((*file.params)[i].name));
    EXPECT_BITS((*file.params)[i].default_value, (*hand.params)[i].default_value);
    EXPECT_BITS((*file.params)[i].lower, (*hand.params)[i].lower);
    EXPECT_BITS((*file.params)[i].upper, (*hand.params)[i].upper);
  }
}

TEST(RobotFile, TheCompiledInComanFileIsTheInstalledOne) {
  // coman_robot() parses the text the build compiled in from robots/coman.toml.
  const sim::RobotSpec file = sim::load_robot_file(kComanFile);
  const sim::RobotSpec& built = sim::coman_robot();
  EXPECT_EQ(built.urdf_path, file.urdf_path);
  EXPECT_EQ(built.right_sole_frame, file.right_sole_frame);
  EXPECT_EQ(built.right_leg_root, file.right_leg_root);
  EXPECT_BITS(built.fall_height_m, file.fall_height_m);
  ASSERT_EQ(built.joints.size(), file.joints.size());
  for (std::size_t j = 0; j < file.joints.size(); ++j) {
    EXPECT_EQ(built.joints[j].name, file.joints[j].name);
    EXPECT_BITS(built.joints[j].kp_nm_per_rad, file.joints[j].kp_nm_per_rad);
  }
}

// ---- bad files ----

/// COMAN's text with the first `from` replaced by `to` (which must occur).
std::string edited(const std::string& from, const std::string& to) {
  return test::edited_text(coman_text(), from, to);
}

/// The message of parsing `text` as "bad.toml", which must fail.
std::string error_of(const std::string& text) { return test::robot_file_error(text, "bad.toml"); }

TEST(RobotFileErrors, MissingFieldIsNamed) {
  const std::string e = error_of(edited("fall_height = 0.30", ""));
  EXPECT_HAS(e, "bad.toml:");
  EXPECT_HAS(e, "[standing] fall_height: missing");
}

TEST(RobotFileErrors, MissingTableIsNamed) {
  const std::string e = error_of(edited("[frames]\n", "[frames_typo]\n"));
  EXPECT_HAS(e, "frames: missing (a table)");
}

TEST(RobotFileErrors, WrongTypeNamesTheTypes) {
  const std::string e = error_of(edited("fall_height = 0.30", "fall_height = \"low\""));
  EXPECT_HAS(e, "[standing] fall_height: expected a number, got a string");
  const std::string f = error_of(edited("imu = \"imu_link\"", "imu = 3"));
  EXPECT_HAS(f, "[frames] imu: expected a string");
  EXPECT_HAS(f, "got an integer");
}

TEST(RobotFileErrors, OutOfRangeNamesTheValueTheRangeAndTheLine) {
  const std::string t = edited("fall_height = 0.30", "fall_height = -0.3");
  const std::string e = error_of(t);
  const std::size_t line = 1 + std::count(t.begin(), t.begin() + t.find("fall_height = -0.3"), '\n');
  EXPECT_HAS(e, "bad.toml:" + std::to_string(line) + ":");
  EXPECT_HAS(e, "[standing] fall_height: -0.3 must be in (0, 2] m");
  const std::string g = error_of(edited("kp = 500.0", "kp = 0"));
  EXPECT_HAS(g, "[[joints]] #8 kp: 0 must be in (0, 100000] N m/rad");
}

TEST(RobotFileErrors, UnknownRoleListsTheRoles) {
  const std::string e = error_of(edited("role = \"RKneeSag\"", "role = \"RKnee\""));
  EXPECT_HAS(e, "[[joints]] #7 role: unknown role 'RKnee' (accepted: WaistLat, WaistSag");
}

TEST(RobotFileErrors, DuplicateJointAndRoleAreRefused) {
  const std::string e = error_of(edited("name = \"LElbj\"", "name = \"RElbj\""));
  EXPECT_HAS(e, "[[joints]] #23 name: joint 'RElbj' is listed twice");
  const std::string f = error_of(edited("role = \"LElbj\"", "role = \"RElbj\""));
  EXPECT_HAS(f, "[[joints]] #23 role: role 'RElbj' already belongs to joint 'RElbj'");
}

TEST(RobotFileErrors, UnknownFieldIsATypoNotIgnored) {
  const std::string e = error_of(edited("fall_height = 0.30", "fall_heigth = 0.30\nfall_height = 0.30"));
  EXPECT_HAS(e, "[standing] fall_heigth: unknown field (accepted here:");
}

TEST(RobotFileErrors, LegRootMustBeAJointAndAnkleOrderKnown) {
  EXPECT_HAS(error_of(edited("right_root = \"RHipSag\"", "right_root = \"RHip\"")),
             "[legs] right_root: 'RHip' is not a joint of [[joints]]");
  EXPECT_HAS(error_of(edited("ankle_order = \"roll_pitch\"", "ankle_order = \"yaw\"")),
             "[legs] ankle_order: 'yaw' is not roll_pitch or pitch_roll");
  EXPECT_EQ(sim::parse_robot_file(edited("ankle_order = \"roll_pitch\"", "ankle_order = \"pitch_roll\""), "pr.toml")
                .leg_geometry.ankle_order,
            engine::AnkleOrder::kPitchRoll);
  EXPECT_HAS(error_of(edited("hip_centre_z = 0.0", "hip_centre_z = -1.5")),
             "[legs.geometry] hip_centre_z: -1.5 must be in [-1, 1] m");
}

TEST(RobotFileErrors, WalkParameterMustBeKnownAndItsDefaultInsideItsBounds) {
  EXPECT_HAS(error_of(edited("com_height = [", "com_hieght = [")),
             "[engine] com_hieght: unknown walk parameter (accepted: com_height, foot_separation");
  EXPECT_HAS(error_of(edited("com_height = [0.52, 0.44, 0.55]", "com_height = [0.60, 0.44, 0.55]")),
             "[engine] com_height: default 0.6 must be in [0.44, 0.55]");
  EXPECT_HAS(error_of(edited("com_height = [0.52, 0.44, 0.55]", "com_height = [0.52, 0.44]")),
             "[engine] com_height: expected [default, lower, upper], got 2 values");
}

TEST(RobotFileErrors, AParameterTheEngineLeavesToTheRobotMustBeSet) {
  const std::string e = error_of(edited("touchdown_force = [60.0, 5.0, 400.0]", ""));
  EXPECT_HAS(e, "bad.toml:");
  EXPECT_HAS(e, "[engine] touchdown_force: missing (the walk engine's table leaves its [default, lower, upper] to the robot)");
}

TEST(RobotFileErrors, GroundProbeNeedsNumbersInRange) {
  const std::string t = edited("y = [-0.05, 0.0, 0.05]", "y = [-0.05, 0.0, 5.0]");
  const std::size_t line = 1 + std::count(t.begin(), t.begin() + t.find("y = [-0.05, 0.0, 5.0]"), '\n');
  const std::string e = error_of(t);
  EXPECT_HAS(e, "bad.toml:" + std::to_string(line) + ":");
  EXPECT_HAS(e, "[legs.ground_probe] y[2]: 5 must be in [-1, 1] m");
  EXPECT_HAS(error_of(edited("y = [-0.05, 0.0, 0.05]", "y = []")),
             "[legs.ground_probe] y: expected an array of 1 to 16 numbers in m, got 0 values");
  EXPECT_HAS(error_of(edited("x = [-0.07,", "x = [\"front\",")),
             "[legs.ground_probe] x[0]: expected a number, got a string");
  EXPECT_HAS(error_of(edited("[legs.ground_probe]", "[legs.ground_probes]")),
             "[legs] ground_probe: missing (a table)");
}

TEST(RobotFileErrors, CommandLimitsAreCheckedComponentByComponent) {
  EXPECT_HAS(error_of(edited("rotation = [-0.35, 0.35]", "rotation = [0.35, -0.35]")),
             "[engine.command_limits] rotation: lower 0.35 must not be above upper -0.35");
  EXPECT_HAS(error_of(edited("step_length = [-0.06, 0.08]", "step_length = [-0.06, 3.0]")),
             "[engine.command_limits] step_length[1]: 3 must be in [-1, 1] m");
  EXPECT_HAS(error_of(edited("duration = [0.2, 0.5]", "duration = [0.2]")),
             "[engine.command_limits] duration: expected an array of 2 numbers in s, got 1 value");
  // The engine starts from a standing command (0.3 s steps, 0.04 m apex) inside the limits.
  EXPECT_HAS(error_of(edited("duration = [0.2, 0.5]", "duration = [0.35, 0.5]")),
             "[engine.command_limits] duration: [0.35, 0.5] must hold the engine's starting command 0.3");
  EXPECT_HAS(error_of(edited("duration = [0.2, 0.5]", "")),
             "[engine.command_limits] duration: missing");
  EXPECT_HAS(error_of(edited("duration = [0.2, 0.5]", "duration = [0.2, 0.5]\nspeed = [0.0, 1.0]")),
             "[engine.command_limits] speed: unknown field");
}

TEST(RobotFileErrors, UpperBodyPoseNeedsRoles) {
  EXPECT_HAS(error_of(edited("RElbj = -0.4", "RElbow = -0.4")),
             "[standing.upper_body_pose] RElbow: unknown role");
}

TEST(RobotFileErrors, InvalidTomlAndMissingFileNameTheFile) {
  EXPECT_HAS(error_of("name = \"coman\"\ngym_name = \n"), "bad.toml:2:");
  EXPECT_HAS(error_of("name = \"coman\"\ngym_name = \n"), "not valid TOML");
  try {
    sim::load_robot_file("/nonexistent/robot.toml");
    ADD_FAILURE() << "loaded a missing file";
  } catch (const sim::RobotFileError& e) {
    EXPECT_HAS(std::string(e.what()), "/nonexistent/robot.toml: cannot read the robot file");
  }
}

}  // namespace
}  // namespace cpgwalk
