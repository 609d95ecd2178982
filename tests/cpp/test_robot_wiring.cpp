// The robot file drives the simulator and the engine: a file that differs from COMAN's in
// one fact (fall height, servo gains, upper-body pose, COM above the base, an engine
// default) changes what the world, the fall rule, the controller and the engine use; and
// robots are found by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cpgwalk/sim/control/fall_detector.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/model/robot_file.h"
#include "cpgwalk/sim/model/robot_lookup.h"
#include "robot_file_test_util.h"
#include "test_util.h"

namespace cpgwalk {
namespace {

const std::string kRobotsDir = CPGWALK_ROBOTS_DIR;

std::string coman_text() { return test::robot_file_text("coman"); }

/// COMAN's robot file with the first `from` replaced by `to` (which must occur).
sim::RobotSpec edited_coman(const std::string& from, const std::string& to) {
  return test::edited_robot("coman", from, to, "edited.toml");
}

/// COMAN's world in scenario (a) as the spec `robot` describes it (which must outlive it).
sim::WorldConfig world_of(const sim::RobotSpec* robot) {
  sim::WorldConfig c = test::coman_config("a");
  c.robot = robot;
  return c;
}

TEST(RobotWiring, TheFallHeightIsTheRobotFiles) {
  const sim::RobotSpec coman = sim::parse_robot_file(coman_text(), "coman.toml");
  const sim::RobotSpec tall = edited_coman("fall_height = 0.30", "fall_height = 0.6");
  sim::World a(world_of(&coman)), b(world_of(&tall));
  EXPECT_EQ(sim::min_base_height_m(a), 0.30);
  EXPECT_EQ(sim::min_base_height_m(b), 0.6);
  // COMAN stands at about 0.49 m: fallen only under a fall height above that.
  EXPECT_EQ(sim::check_fall(a), sim::FallReason::kNone);
  EXPECT_EQ(sim::check_fall(b), sim::FallReason::kTooLow);
}

TEST(RobotWiring, TheServoGainsAreTheRobotFiles) {
  // [servo] kp 1000 -> 50 for every joint without its own (all but the ankles): the
  // knees give way under the weight, so the base sinks further than with COMAN's gains.
  const sim::RobotSpec coman = sim::parse_robot_file(coman_text(), "coman.toml");
  const sim::RobotSpec soft = edited_coman("kp = 1000.0", "kp = 50.0");
  ASSERT_EQ(soft.joints[kRKneeSag].kp_nm_per_rad, 50.0);
  ASSERT_EQ(soft.joints[kRAnkSag].kp_nm_per_rad, 500.0);
  sim::World stiff_world(world_of(&coman)), soft_world(world_of(&soft));
  const double z0 = stiff_world.base_state().position_m.z();
  ASSERT_EQ(soft_world.base_state().position_m.z(), z0);  // the same start
  const int steps = static_cast<int>(std::lround(0.3 / stiff_world.time_step_s()));
  for (sim::World* w : {&stiff_world, &soft_world}) {
    w->robot().set_targets(w->robot().joint_positions(), Eigen::VectorXd::Zero(kJointCount));
    w->step(steps);
  }
  const double stiff_sink = z0 - stiff_world.base_state().position_m.z();
  const double soft_sink = z0 - soft_world.base_state().position_m.z();
  EXPECT_LT(stiff_sink, 0.01);
  EXPECT_GT(soft_sink, stiff_sink + 0.005) << "stiff " << stiff_sink << " m, soft " << soft_sink << " m";
}

TEST(RobotWiring, TheUpperBodyPoseIsTheRobotFiles) {
  const sim::RobotSpec bent = edited_coman("RElbj = -0.4", "RElbj = -0.7");
  sim::World world(world_of(&bent));
  EXPECT_NEAR(world.robot().joint_positions()[kRElbj], -0.7, 1e-12);  // the reset pose
  sim::WalkController ctl(world);
  EXPECT_EQ(ctl.engine().config().robot.upper_body_pose[kRElbj], -0.7);
  ctl.step();
  EXPECT_DOUBLE_EQ(ctl.last_output().joint_targets_rad[kRElbj], -0.7);  // the engine holds it
  EXPECT_DOUBLE_EQ(ctl.last_output().joint_targets_rad[kLElbj], -0.4);
}

TEST(RobotWiring, TheEngineDefaultsAndComAboveTheBaseAreTheRobotFiles) {
  const sim::RobotSpec coman = sim::parse_robot_file(coman_text(), "coman.toml");
  const sim::RobotSpec low = edited_coman("com_height = [0.52, 0.44, 0.55]", "com_height = [0.48, 0.40, 0.53]");
  const sim::RobotSpec high_com = edited_coman("com_above_base = 0.0318", "com_above_base = 0.05");
  sim::World wc(world_of(&coman)), wl(world_of(&low)), wh(world_of(&high_com));
  sim::WalkController c(wc), l(wl), h(wh);
  using engine::Param;
  EXPECT_EQ(l.engine().parameters()[Param::kComHeight], 0.48);
  EXPECT_EQ(l.engine().parameters().info(Param::kComHeight).lower, 0.40);
  EXPECT_EQ(l.engine().parameters().info(Param::kComHeight).upper, 0.53);
  EXPECT_THROW(l.engine().parameters().set(Param::kComHeight, 0.54), std::invalid_argument);
  EXPECT_EQ(c.engine().parameters()[Param::kComHeight], 0.52);
  // The waist sits at COM height minus the COM above it; a lower COM bends the knees more.
  EXPECT_DOUBLE_EQ(c.last_output().waist_height_m, 0.52 - 0.0318);
  EXPECT_DOUBLE_EQ(l.last_output().waist_height_m, 0.48 - 0.0318);
  EXPECT_DOUBLE_EQ(h.last_output().waist_height_m, 0.52 - 0.05);
  EXPECT_GT(std::fabs(wl.robot().joint_positions()[kRKneeSag]), std::fabs(wc.robot().joint_positions()[kRKneeSag]));
}

TEST(RobotWiring, AWorldWithoutARobotSpecHasNoFallRuleOrController) {
  sim::World w(test::pendulum_config());
  EXPECT_THROW(sim::min_base_height_m(w), std::invalid_argument);
  EXPECT_THROW(sim::WalkController ctl(w), std::invalid_argument);
}

// ---- robots by name ----

TEST(RobotLookup, ComanIsFoundInTheSourceTree) {
  EXPECT_EQ(sim::find_robot_file("coman", {kRobotsDir}), kRobotsDir + "/coman.toml");
  const std::vector<std::string> known = sim::known_robots({kRobotsDir});
  EXPECT_NE(std::find(known.begin(), known.end(), "coman"), known.end());
}

TEST(RobotLookup, TheFirstDirectoryHoldingTheRobotWins) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "cpgwalk_robot_lookup";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "coman.toml") << "# a local COMAN\n";
  std::ofstream(dir / "zeta.toml") << "# another robot\n";
  EXPECT_EQ(sim::find_robot_file("coman", {dir.string(), kRobotsDir}), (dir / "coman.toml").string());
  EXPECT_EQ(sim::find_robot_file("coman", {kRobotsDir, dir.string()}), kRobotsDir + "/coman.toml");
  const std::vector<std::string> known = sim::known_robots({kRobotsDir, dir.string()});
  EXPECT_EQ(std::count(known.begin(), known.end(), "coman"), 1);  // listed once
  EXPECT_EQ(std::count(known.begin(), known.end(), "zeta"), 1);
  std::filesystem::remove_all(dir);
}

TEST(RobotLookup, AnUnknownNameNamesItTheKnownRobotsAndTheDirectories) {
  for (const std::string name : {"nobot", "../robots/coman", ""}) {
    try {
      sim::find_robot_file(name, {kRobotsDir, "/nonexistent"});
      ADD_FAILURE() << "found '" << name << "'";
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("unknown robot '" + name + "'"), std::string::npos) << m;
      EXPECT_NE(m.find("known: coman"), std::string::npos) << m;
      EXPECT_NE(m.find("searched: " + kRobotsDir + ", /nonexistent"), std::string::npos) << m;
    }
  }
}

TEST(RobotLookup, ARobotValueIsANameOrARobotFilesPath) {
  EXPECT_EQ(sim::resolve_robot_file("coman", {kRobotsDir}), kRobotsDir + "/coman.toml");
  EXPECT_EQ(sim::resolve_robot_file(kRobotsDir + "/coman.toml", {}), kRobotsDir + "/coman.toml");
  for (const std::string value : {"/nonexistent/robot.toml", "nothere.toml", "robots/coman"}) {
    try {
      sim::resolve_robot_file(value, {kRobotsDir});
      ADD_FAILURE() << "resolved '" << value << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("robot '" + value + "': no such robot file"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(sim::resolve_robot_file("nobot", {kRobotsDir}), std::invalid_argument);  // a name: find_robot_file's error
}

}  // namespace
}  // namespace cpgwalk
