// Bad input gets an exception that names the problem (and, for bounds, the range).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <fstream>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/env/batched_env.h"
#include "cpgwalk/sim/env/mlp_policy.h"
#include "cpgwalk/sim/model/engine_robot.h"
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

// Letters and names come from one registry, which also gives each its part of the Gymnasium ids.
TEST(Errors, ScenarioRegistryNamesEveryScenarioOnce) {
  const std::vector<ScenarioInfo>& r = scenario_registry();
  ASSERT_EQ(r.size(), scenario_names().size());
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(r[i].id), i);
    EXPECT_EQ(parse_scenario(r[i].letter), r[i].id);
    EXPECT_EQ(parse_scenario(r[i].name), r[i].id);
    EXPECT_EQ(scenario_letter(r[i].id), scenario_names()[i]);
    EXPECT_FALSE(r[i].gym_name.empty());
    EXPECT_TRUE(std::isupper(static_cast<unsigned char>(r[i].gym_name[0]))) << r[i].gym_name;
    EXPECT_EQ(r[i].make()->id(), r[i].id);
  }
  EXPECT_EQ(scenario_choices(), "a (flat), b (uneven), c (tilting) or d (islands)");
}

TEST(Errors, BadPhysicsSettings) {
  WorldConfig c = test::coman_config("a");
  c.physics.time_step_s = 0.0;
  EXPECT_THROW(World w(c), std::invalid_argument);
  c.physics.time_step_s = 1.5 * kMaxTimeStep_s;  // the one bound, also cpgwalk-gait's
  const std::string msg = message_of<std::invalid_argument>([&] { World w(c); });
  EXPECT_NE(msg.find("time_step_s must be in (0, 0.01] s"), std::string::npos) << msg;
}

// The engine rate is declared once; the physics steps per update follow from the time step.
TEST(Errors, PhysicsStepsPerUpdateAreDerived) {
  EXPECT_EQ(physics_steps_per_update(PhysicsSettings{}.time_step_s), 2);
  EXPECT_EQ(physics_steps_per_update(1.0 / 800.0), 4);
  EXPECT_EQ(physics_steps_per_update(kMaxTimeStep_s), 1);
  World w(test::coman_config("a"));
  WalkController ctl(w);
  EXPECT_EQ(ctl.config().physics_steps_per_update, 2);
  EXPECT_DOUBLE_EQ(ctl.update_period_s(), engine::kUpdatePeriod_s);
}

TEST(Errors, BadPushIsRejected) {
  World w(test::coman_config("a"));
  EXPECT_THROW(w.push(Eigen::Vector3d(NAN, 0, 0), 0.1, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(w.push(Eigen::Vector3d(10, 0, 0), -1.0, Eigen::Vector3d::Zero()), std::invalid_argument);
}

void expect_contains(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
}

TEST(Errors, GravityOutsideItsRange) {
  for (double g : {std::nan(""), -1e9, 1e9}) {
    WorldConfig c = test::coman_config("a");
    c.physics.gravity_mps2 = g;
    const std::string msg = message_of<std::invalid_argument>([&] { World w(c); });
    expect_contains(msg, "gravity_mps2 must be in [0, 30] m/s^2");
  }
}

TEST(Errors, SolverSoftnessOutsideItsRange) {
  for (double v : {std::nan(""), -0.1, 1.5}) {
    WorldConfig c = test::coman_config("a");
    c.physics.articulated_warmstarting_factor = v;
    expect_contains(message_of<std::invalid_argument>([&] { World w(c); }),
                    "physics.articulated_warmstarting_factor must be in [0, 1]");
    c = test::coman_config("a");
    c.physics.global_cfm = v;
    expect_contains(message_of<std::invalid_argument>([&] { World w(c); }), "physics.global_cfm must be in [0, 1]");
  }
}

// The bounds are checked before any thread starts or world is built: these return at once.
TEST(Errors, BatchedEnvResourceBounds) {
  EnvConfig c;
  c.scenario = "a";
  c.model_path = test::coman_urdf();
  expect_contains(message_of<std::invalid_argument>([&] { BatchedEnv e(c, 1'000'000'000, 1, 0); }),
                  "num_envs must be in [1, 1024], got 1000000000");
  expect_contains(message_of<std::invalid_argument>([&] { BatchedEnv e(c, 0, 1, 0); }), "num_envs");
  expect_contains(message_of<std::invalid_argument>([&] { BatchedEnv e(c, 1, 100'000, 0); }),
                  "num_threads must be in [1, 64], got 100000");
}

TEST(Errors, EngineUpdateBounds) {
  engine::WalkEngine e(sim::engine_config(sim::coman_robot(), sim::coman_joint_signs(), sim::coman_leg_limits()));
  e.set_walking(true);
  engine::EngineInput in;
  in.dt_s = 1e300;  // used to loop over the state machine's timer for ever
  expect_contains(message_of<std::invalid_argument>([&] { e.update(in); }), "is outside (0, 0.05] s");
  in.dt_s = 0.005;
  in.attitude.roll_rad = 1e6;  // used to give joint targets of 300,000 rad
  expect_contains(message_of<std::invalid_argument>([&] { e.update(in); }), "must be in [-pi, pi]");
  in.attitude.roll_rad = 0.1;
  EXPECT_NO_THROW(e.update(in));
}

// The controller's update period is checked where the pairing is made.
TEST(Errors, ControllerUpdatePeriodBeyondTheEngine) {
  WorldConfig c = test::coman_config("a");
  c.physics.time_step_s = kMaxTimeStep_s;
  World w(c);
  WalkControllerConfig cc;
  cc.physics_steps_per_update = 6;  // 0.06 s
  expect_contains(message_of<std::invalid_argument>([&] { WalkController ctl(w, cc); }),
                  "exceeds the engine's longest update");
}

class PolicyFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const std::string path = ::testing::TempDir() + "policy_" +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt";
    std::ofstream(path) << text;
    return path;
  }
  static std::string error_of(const std::string& path) {
    return message_of<std::runtime_error>([&] { MlpPolicy p(path); });
  }
  // A valid 2-input, 1-output, one-layer policy up to its weights.
  static constexpr const char* kHead =
      "cpgwalk-mlp 1\nobs_size 2 act_size 1 activation tanh layers 1 clip 10 epsilon 1e-8\n"
      "mean 0 0\nvar 1 1\nlayer 2 1\n";
};

TEST_F(PolicyFile, AValidFileLoads) {
  const MlpPolicy p(write(std::string(kHead) + "0.5 -0.5\n0.1\n"));
  EXPECT_EQ(p.observation_size(), 2);
  EXPECT_NEAR(p.act(Eigen::Vector2d(1, 1))[0], 0.1, 1e-12);
}

TEST_F(PolicyFile, Format2RecordsThePhysicsItWasTrainedUnder) {
  const std::string body = "mean 0 0\nvar 1 1\nlayer 2 1\n0.5 -0.5\n0.1\n";
  const std::string head = "cpgwalk-mlp 2\nobs_size 2 act_size 1 activation tanh layers 1 clip 10 epsilon 1e-8 physics ";
  EXPECT_EQ(MlpPolicy(write(head + "dt200_rows\n" + body)).physics_preset(), "dt200_rows");
  EXPECT_EQ(MlpPolicy(write(std::string(kHead) + "0.5 -0.5\n0.1\n")).physics_preset(), "");  // format 1: none
  const std::string msg = error_of(write(head + "warp9\n" + body));
  expect_contains(msg, "line 2: physics: ");
  expect_contains(msg, "warp9");
  expect_contains(error_of(write("cpgwalk-mlp 4\n")), "unsupported format version '4' (this reads 1, 2 and 3)");
}

TEST_F(PolicyFile, Format3RecordsTheStepAdjustmentItWasTrainedWith) {
  const std::string body = "mean 0 0\nvar 1 1\nlayer 2 1\n0.5 -0.5\n0.1\n";
  const std::string head = "obs_size 2 act_size 1 activation tanh layers 1 clip 10 epsilon 1e-8 physics dt200_rows";
  const MlpPolicy on(write("cpgwalk-mlp 3\n" + head + " step_adjustment 0.5 0.08 0.03\n" + body));
  EXPECT_EQ(on.step_adjustment().gain, 0.5);
  EXPECT_EQ(on.step_adjustment().max_m, 0.08);
  EXPECT_EQ(on.step_adjustment().deadband_m, 0.03);
  EXPECT_EQ(on.physics_preset(), "dt200_rows");
  // Format 2 has no such field: the engine without it.
  EXPECT_FALSE(MlpPolicy(write("cpgwalk-mlp 2\n" + head + "\n" + body)).step_adjustment().enabled());
  // Format 3 requires it; format 2 does not read it.
  expect_contains(error_of(write("cpgwalk-mlp 3\n" + head + "\n" + body)), "expected 'step_adjustment', found 'mean'");
  expect_contains(error_of(write("cpgwalk-mlp 2\n" + head + " step_adjustment 0.5 0.08 0.03\n" + body)),
                  "expected 'mean', found 'step_adjustment'");
}

TEST_F(PolicyFile, ABadStepAdjustmentNamesTheFileTheFieldAndTheRange) {
  const std::string body = "mean 0 0\nvar 1 1\nlayer 2 1\n0.5 -0.5\n0.1\n";
  const std::string head = "cpgwalk-mlp 3\nobs_size 2 act_size 1 activation tanh layers 1 clip 10 epsilon 1e-8 "
                           "physics default step_adjustment ";
  const struct {
    const char* values;
    const char* message;
  } cases[] = {{"3 0.08 0.03", "line 2: step_adjustment gain = 3 is outside the accepted [0, 2]"},
               {"0.5 0 0.03", "line 2: step_adjustment max_m = 0 is outside the accepted (0, 0.5] m"},
               {"0.5 0.08 -0.01", "line 2: step_adjustment deadband_m = -0.01 is outside the accepted [0, 0.5] m"},
               {"0.5 0.08 wide", "line 2: bad number for step_adjustment deadband_m: 'wide'"}};
  for (const auto& c : cases) {
    const std::string path = write(head + c.values + "\n" + body);
    const std::string msg = error_of(path);
    expect_contains(msg, path + ": ");
    expect_contains(msg, c.message);
  }
}

TEST_F(PolicyFile, EmptyFile) { expect_contains(error_of(write("")), "empty file: not a cpgwalk MLP export"); }

TEST_F(PolicyFile, TruncatedFileNamesTheLineAndTheSizes) {
  const std::string msg = error_of(write(std::string(kHead) + "0.5\n"));
  expect_contains(msg, "truncated after line 6");
  expect_contains(msg, "layer 0 weights (1 x 2) needs 2 numbers, the file ends after 1");
}

TEST_F(PolicyFile, GarbageNamesTheLineAndTheEntry) {
  const std::string msg = error_of(write("cpgwalk-mlp 1\nobs_size 2 act_size 1 activation tanh layers 1 clip 10 "
                                         "epsilon 1e-8\nmean 0 zero\n"));
  expect_contains(msg, "line 3: bad number for mean[1]: 'zero'");
  expect_contains(error_of(write("PK\x03\x04 binary")), "not a cpgwalk MLP export");
}

TEST_F(PolicyFile, SizesThatDoNotChain) {
  const std::string msg = error_of(write("cpgwalk-mlp 1\nobs_size 2 act_size 1 activation tanh layers 1 clip 10 "
                                         "epsilon 1e-8\nmean 0 0\nvar 1 1\nlayer 3 1\n"));
  expect_contains(msg, "line 5: layer 0 takes 3 inputs, the previous gives 2");
  expect_contains(error_of(write(std::string(kHead) + "0.5 -0.5\n0.1\n7\n")), "line 8: unexpected '7'");
}

}  // namespace
}  // namespace cpgwalk::sim
