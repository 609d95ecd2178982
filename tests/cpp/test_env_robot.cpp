// The learning environment takes its robot from a robot spec (EnvConfig::robot): its world,
// controller and fall rule are the spec's robot, its URDF comes from the robot file unless
// given, and COMAN read from robots/coman.toml steps exactly as the compiled-in default.
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "cpgwalk/sim/control/fall_detector.h"
#include "cpgwalk/sim/env/locomotion_env.h"
#include "cpgwalk/sim/model/robot_file.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

const std::string kComanFile = std::string(CPGWALK_ROBOTS_DIR) + "/coman.toml";

EnvConfig env_config(std::shared_ptr<const RobotSpec> robot, const std::string& model_path) {
  EnvConfig c;
  c.scenario = "b";
  c.physics = test::test_physics();
  c.robot = std::move(robot);
  c.model_path = model_path;
  return c;
}

TEST(EnvRobot, ANullRobotIsComansCompiledInSpec) {
  LocomotionEnv env(env_config(nullptr, test::coman_urdf()), 3);
  EXPECT_EQ(env.world().config().robot, &coman_robot());
  EXPECT_EQ(env.world().config().model_path, test::coman_urdf());
}

TEST(EnvRobot, TheWorldControllerAndFallRuleAreTheSpecsRobot) {
  // COMAN's file with another fall height: the env's fall rule is that robot's.
  std::ifstream in(kComanFile);
  std::ostringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const std::string from = "fall_height = 0.30";
  ASSERT_NE(t.find(from), std::string::npos);
  t.replace(t.find(from), from.size(), "fall_height = 0.45");
  auto robot = std::make_shared<const RobotSpec>(parse_robot_file(t, "tall.toml", CPGWALK_ROBOTS_DIR));
  LocomotionEnv env(env_config(robot, ""), 3);
  EXPECT_EQ(env.world().config().robot, robot.get());
  EXPECT_EQ(min_base_height_m(env.world()), 0.45);
  // No model_path: the URDF the robot file names, resolved against its folder.
  EXPECT_EQ(env.world().config().model_path, robot->resolved_urdf_path());
  EXPECT_EQ(env.controller().engine().config().robot.com_above_waist_m, robot->com_above_base_m);
}

TEST(EnvRobot, ComanFromItsRobotFileStepsExactlyAsTheDefault) {
  auto coman = std::make_shared<const RobotSpec>(load_robot_file(kComanFile));
  LocomotionEnv from_file(env_config(coman, ""), 5), builtin(env_config(nullptr, test::coman_urdf()), 5);
  std::array<float, kObservationSize> a{}, b{};
  std::array<float, kActionSize> action{};
  from_file.reset(5, a.data());
  builtin.reset(5, b.data());
  ASSERT_EQ(a, b);
  for (int step = 0; step < 150; ++step) {
    for (int k = 0; k < kActionSize; ++k) action[k] = 0.5f * static_cast<float>(((step * 7 + k * 3) % 11) - 5) / 5.0f;
    bool ta = false, tb = false, ua = false, ub = false;
    StepInfo ia, ib;
    const double ra = from_file.step(action.data(), a.data(), ta, ua, ia);
    const double rb = builtin.step(action.data(), b.data(), tb, ub, ib);
    ASSERT_EQ(ra, rb) << "step " << step;
    ASSERT_EQ(a, b) << "step " << step;
    ASSERT_EQ(ta, tb);
    if (ta) break;
  }
}

}  // namespace
}  // namespace cpgwalk::sim
