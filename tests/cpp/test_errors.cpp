// Bad input gets an exception that names the problem.
#include <gtest/gtest.h>

#include "test_util.h"

namespace cpgwalk::sim {
namespace {

template <typename E, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(Errors, MissingModelFileNamesTheFile) {
  const std::string msg = message_of<ModelError>([] { parse_urdf_file("/nope/robot.urdf"); });
  EXPECT_NE(msg.find("/nope/robot.urdf"), std::string::npos) << msg;
}

TEST(Errors, MalformedXmlNamesTheLine) {
  const std::string msg = message_of<ModelError>([] { parse_urdf_string("<robot><link", "x.urdf"); });
  EXPECT_NE(msg.find("x.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("XML"), std::string::npos) << msg;
}

TEST(Errors, BadElementIsNamed) {
  const std::string urdf = R"(<robot name="r"><link name="a"/><link name="b">
    <inertial><mass value="-1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>)";
  const std::string msg = message_of<ModelError>([&] { parse_urdf_string(urdf, "m.urdf"); });
  EXPECT_NE(msg.find("m.urdf"), std::string::npos) << msg;
  EXPECT_NE(msg.find("<mass>"), std::string::npos) << msg;
  EXPECT_NE(msg.find("link name=\"b\""), std::string::npos) << msg;
}

TEST(Errors, UnknownJointParentIsNamed) {
  const std::string urdf = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="fixed"><parent link="zz"/><child link="b"/></joint></robot>)";
  const std::string msg = message_of<ModelError>([&] { parse_urdf_string(urdf, "m.urdf"); });
  EXPECT_NE(msg.find("zz"), std::string::npos) << msg;
  EXPECT_NE(msg.find("joint name=\"j\""), std::string::npos) << msg;
}

TEST(Errors, NonNumericAttribute) {
  const std::string urdf = R"(<robot name="r"><link name="a"><inertial>
    <origin xyz="0 zero 0"/><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link></robot>)";
  const std::string msg = message_of<ModelError>([&] { parse_urdf_string(urdf, "m.urdf"); });
  EXPECT_NE(msg.find("xyz"), std::string::npos) << msg;
}

TEST(Errors, UnknownScenarioListsTheChoices) {
  const std::string msg = message_of<std::invalid_argument>([] {
    World w(test::coman_config("moon"));
  });
  EXPECT_NE(msg.find("moon"), std::string::npos) << msg;
  EXPECT_NE(msg.find("flat"), std::string::npos) << msg;
}

TEST(Errors, BadPhysicsSettings) {
  WorldConfig c = test::coman_config("a");
  c.physics.time_step_s = 0.0;
  EXPECT_THROW(World w(c), std::invalid_argument);
}

TEST(Errors, BadPushIsRejected) {
  World w(test::coman_config("a"));
  EXPECT_THROW(w.push(Eigen::Vector3d(NAN, 0, 0), 0.1, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(w.push(Eigen::Vector3d(10, 0, 0), -1.0, Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace cpgwalk::sim
