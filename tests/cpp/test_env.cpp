// The learning environment: symmetry maps (algebra and physics), the zero action as the
// baseline, action checks, the objective task, and the batched env.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>
#include <random>

#include "cpgwalk/sim/env/batched_env.h"
#include "cpgwalk/sim/env/env_layout.h"
#include "cpgwalk/sim/env/locomotion_env.h"
#include "cpgwalk/sim/env/observation_terms.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/model/robot_file.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

EnvConfig env_config(const std::string& scenario) {
  EnvConfig c;
  c.scenario = scenario;
  c.model_path = test::coman_urdf();
  c.physics = test::test_physics();
  return c;
}

using Obs = std::array<float, kObservationSize>;
using Act = std::array<float, kActionSize>;

// The observation is its table of terms: they tile the vector in ObsTerm order, and the
// layout blocks are the terms.
TEST(ObservationTerms, TileTheVectorAndAreTheBlocks) {
  const std::vector<ObservationTerm>& terms = observation_terms();
  const std::vector<LayoutBlock>& blocks = observation_blocks();
  ASSERT_EQ(terms.size(), static_cast<std::size_t>(ObsTerm::kCount));
  ASSERT_EQ(blocks.size(), terms.size());
  int offset = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    EXPECT_EQ(obs_offset(terms[i].id), offset) << terms[i].name;
    EXPECT_EQ(blocks[i].name, terms[i].name);
    EXPECT_EQ(blocks[i].offset, offset);
    EXPECT_EQ(blocks[i].scales, terms[i].scales);
    offset += kObsTermSize[i];
  }
  EXPECT_EQ(offset, kObservationSize);
  // The feet's CoP is scaled x10, their force not: the block says so entry by entry.
  const LayoutBlock& foot = blocks[static_cast<int>(ObsTerm::kRightFoot)];
  EXPECT_EQ(foot.scales, (std::vector<double>{1.0, 10.0, 10.0}));
  EXPECT_TRUE(std::isnan(foot.scale));
}

TEST(Symmetry, MapsAreSignedPermutationsAndInvolutions) {
  ASSERT_FALSE(symmetries().empty());
  std::mt19937 rng(3);
  std::normal_distribution<float> n;
  for (const Symmetry& s : symmetries()) {
    for (const SignedPermutation* p : {&s.observation, &s.action}) {
      std::vector<int> sorted = p->source;
      std::sort(sorted.begin(), sorted.end());
      for (int i = 0; i < static_cast<int>(sorted.size()); ++i) ASSERT_EQ(sorted[i], i) << p->name;
      for (double sign : p->sign) ASSERT_TRUE(sign == 1.0 || sign == -1.0);
    }
    Obs o;
    Act a;
    for (float& v : o) v = n(rng);
    for (float& v : a) v = n(rng);
    EXPECT_EQ(s.observation.apply(s.observation.apply(o)), o);
    EXPECT_EQ(s.action.apply(s.action.apply(a)), a);
  }
  EXPECT_EQ(symmetries()[0].observation.source.size(), static_cast<std::size_t>(kObservationSize));
}

// The proof that the maps are right: a walk and its mirror image stay mirror images.
// Scenario (a) is mirror-symmetric about the robot's start (x axis); the mirrored episode
// starts on the other foot and walks to the mirrored objective under mirrored actions. The
// maps are in role space, so they are every robot's: each robot's run checks its joint
// signs and its model's left-right symmetry as well.
struct MirrorRun {
  double joint_pos = 0, torso = 0, objective = 0, base_xy = 0;  // worst over the run
  double mean_feet = 0, mean_rates = 0;  // worst entry of the time-averaged difference
};

MirrorRun run_mirrored(const EnvConfig& config, const SignedPermutation& f, const SignedPermutation& g,
                       double seconds, float amplitude) {
  LocomotionEnv a_env(config, 1), b_env(config, 1);
  Obs oa, ob;
  a_env.reset_with(engine::Foot::kRight, {2.0, 1.0, 0.6}, oa.data());
  b_env.reset_with(engine::Foot::kLeft, {2.0, -1.0, -0.6}, ob.data());
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-amplitude, amplitude);
  MirrorRun r;
  std::vector<double> mean_diff(kObservationSize, 0.0);
  const int steps = static_cast<int>(seconds / a_env.control_period_s());
  auto worst = [&](const Obs& mo, int offset, int size) {
    double w = 0;
    for (int i = offset; i < offset + size; ++i) w = std::max(w, double(std::fabs(mo[i] - ob[i])));
    return w;
  };
  for (int t = 0; t < steps; ++t) {
    Act a;
    for (float& v : a) v = u(rng);
    const Act ma = g.apply(a);
    bool te = false, tr = false;
    StepInfo info;
    a_env.step(a.data(), oa.data(), te, tr, info);
    EXPECT_FALSE(te) << to_string(info.fall);
    b_env.step(ma.data(), ob.data(), te, tr, info);
    EXPECT_FALSE(te) << to_string(info.fall);
    const Obs mo = f.apply(oa);
    r.joint_pos = std::max(r.joint_pos, worst(mo, obs::kJointPos, kNumJoints));
    r.torso = std::max(r.torso, worst(mo, obs::kTorsoRollPitch, 2));
    r.objective = std::max(r.objective, worst(mo, obs::kObjective, 3));
    for (int i = 0; i < kObservationSize; ++i) mean_diff[i] += (mo[i] - ob[i]) / steps;
    const Eigen::Vector3d pa = a_env.robot_xy_yaw(), pb = b_env.robot_xy_yaw();
    r.base_xy = std::max({r.base_xy, std::fabs(pa.x() - pb.x()), std::fabs(pa.y() + pb.y())});
  }
  for (int i = obs::kJointVel; i < obs::kJointVel + kNumJoints; ++i) r.mean_rates = std::max(r.mean_rates, std::fabs(mean_diff[i]));
  for (int i = obs::kGyro; i < obs::kGyro + 3; ++i) r.mean_rates = std::max(r.mean_rates, std::fabs(mean_diff[i]));
  for (int i = obs::kRightFoot; i < obs::kLeftFoot + 3; ++i) r.mean_feet = std::max(r.mean_feet, std::fabs(mean_diff[i]));
  return r;
}

/// A robot whose mirror images are tested: its name and its env on scenario (a).
struct MirrorCase {
  std::string name;
  EnvConfig (*config)();  // built in the test: iCub's needs the icub-models package
};

std::ostream& operator<<(std::ostream& o, const MirrorCase& c) { return o << c.name; }

EnvConfig icub_env_config() {
  EnvConfig c;
  c.scenario = "a";
  c.robot = std::make_shared<const RobotSpec>(load_robot_file(std::string(CPGWALK_ROBOTS_DIR) + "/icub.toml"));
  c.physics = test::test_physics();
  return c;
}

const MirrorCase kMirrorCases[] = {{"Coman", [] { return env_config("a"); }}, {"Icub", icub_env_config}};

// Stated tolerances over 1.5 s of walking under random residual actions (|a| <= 0.1):
// joint angles 0.04 rad, torso roll/pitch 0.02 rad, base position 1 cm, objective 0.1
// (m, rad); impact-driven entries (joint rates, gyro, foot forces and CoP) differ at
// single touchdown instants, so their time averages are compared: within 0.03 (rates)
// and 0.06 (feet). Larger actions make the gait more chaotic, and the gap grows. The runs
// are not bitwise mirrors: Bullet's solver visits contacts in a fixed order (it also
// gives every walk a slow counter-clockwise yaw drift) and the torso's inertials are
// asymmetric by a few millimetres. iCub keeps to COMAN's tolerances with the same margin
// (default physics; COMAN, iCub: joints 0.0095, 0.0098 rad; torso 0.0033, 0.0017 rad;
// base 2.6, 1.6 mm; objective 0.026, 0.019; mean rates 0.0028, 0.0058; mean feet 0.010,
// 0.0095), so no robot gets a looser one; a wrong HipLat sign opens 0.12 and 0.14 rad.
constexpr MirrorRun kMirrorTolerance{0.04, 0.02, 0.1, 0.01, 0.06, 0.03};

class MirrorTest : public ::testing::TestWithParam<MirrorCase> {};

TEST_P(MirrorTest, MirroredEpisodesStayMirrorImagesInTheSimulator) {
  const MirrorCase& c = GetParam();
  const Symmetry& m = symmetries()[0];
  const MirrorRun r = run_mirrored(c.config(), m.observation, m.action, 1.5, 0.1f);
  std::printf("%s mirror gaps: joints %.4f rad, torso %.4f rad, base %.4f m, objective %.4f, mean rates %.4f, "
              "mean feet %.4f\n", c.name.c_str(), r.joint_pos, r.torso, r.base_xy, r.objective, r.mean_rates,
              r.mean_feet);
  EXPECT_LT(r.joint_pos, kMirrorTolerance.joint_pos);
  EXPECT_LT(r.torso, kMirrorTolerance.torso);
  EXPECT_LT(r.base_xy, kMirrorTolerance.base_xy);
  EXPECT_LT(r.objective, kMirrorTolerance.objective);
  EXPECT_LT(r.mean_rates, kMirrorTolerance.mean_rates);
  EXPECT_LT(r.mean_feet, kMirrorTolerance.mean_feet);
}

// The same check catches a wrong map: mirroring HipLat without flipping its sign.
TEST_P(MirrorTest, TheMirrorTestDetectsAWrongSign) {
  const MirrorCase& c = GetParam();
  const Symmetry& m = symmetries()[0];
  SignedPermutation f = m.observation, g = m.action;
  for (int leg : {kRHipLat, kLHipLat}) {
    f.sign[obs::kJointPos + leg] = 1.0;
    g.sign[act::kJointResiduals + leg] = 1.0;
  }
  const MirrorRun r = run_mirrored(c.config(), f, g, 1.5, 0.1f);
  std::printf("%s with HipLat's sign wrong: worst joint gap %.4f rad\n", c.name.c_str(), r.joint_pos);
  EXPECT_GT(r.joint_pos, kMirrorTolerance.joint_pos) << "worst joint gap " << r.joint_pos;
  RecordProperty("worst_joint_gap_rad", std::to_string(r.joint_pos));
}

INSTANTIATE_TEST_SUITE_P(Robots, MirrorTest, ::testing::ValuesIn(kMirrorCases),
                         [](const ::testing::TestParamInfo<MirrorCase>& i) { return i.param.name; });

TEST(LocomotionEnv, TheZeroActionIsTheBaseline) {
  EnvConfig cfg = env_config("a");
  LocomotionEnv env(cfg, 4);
  Obs o;
  env.reset_with(engine::Foot::kRight, {1.5, 0.5, 0.3}, o.data());
  // The same walk, by hand: the controller with the steering command and nothing else.
  World world([&] {
    WorldConfig w;
    w.scenario = "a";
    w.seed = 4;
    w.model_path = cfg.model_path;
    w.physics = cfg.physics;
    return w;
  }());
  WalkControllerConfig cc;
  cc.noisy_sensors = false;
  WalkController baseline(world, cc);
  baseline.engine().set_walking(true);
  ObjectiveTask task(world.scenario().objective_regions());
  const Act zero = LocomotionEnv::zero_action();
  for (int t = 0; t < 100; ++t) {
    const BaseState b = world.base_state();
    const Eigen::Vector3d h = b.orientation * Eigen::Vector3d::UnitX();
    task.set_objective({1.5, 0.5, 0.3}, b.position_m.head<2>(), std::atan2(h.y(), h.x()));
    const engine::BodyVelocity v = steer(task.objective_in_robot(b.position_m.head<2>(), std::atan2(h.y(), h.x())));
    baseline.engine().set_command(engine::command_from_velocity(v.vx_mps, v.vy_mps, v.vtheta_rad_s, 0.3));
    for (int k = 0; k < cfg.engine_updates_per_step; ++k) baseline.step();
    bool te, tr;
    StepInfo info;
    env.step(zero.data(), o.data(), te, tr, info);
  }
  EXPECT_EQ(env.world().base_state().position_m, world.base_state().position_m);
  for (std::size_t i = 0; i < engine::kParamCount; ++i) {
    EXPECT_EQ(env.controller().engine().parameters().values()[i], sim::robot_param_table(sim::coman_robot())[i].default_value);
  }
  for (double r : env.controller().filtered_residuals()) EXPECT_EQ(r, 0.0);
}

TEST(LocomotionEnv, ActionsAreCheckedAndObservationsBounded) {
  LocomotionEnv env(env_config("b"), 2);
  Obs o;
  env.reset(std::nullopt, o.data());
  Act a = LocomotionEnv::zero_action();
  a[act::kJointResiduals + 3] = NAN;
  bool te, tr;
  StepInfo info;
  try {
    env.step(a.data(), o.data(), te, tr, info);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action[12]"), std::string::npos) << e.what();
  }
  a.fill(5.0f);  // clipped to 1: the previous-action entries show it
  env.step(a.data(), o.data(), te, tr, info);
  for (int i = 0; i < kActionSize; ++i) EXPECT_EQ(o[obs::kPreviousAction + i], 1.0f);
  for (float v : o) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LE(std::fabs(v), kObservationClip);
  }
}

// Pushes for training: intervals U[4 - 1, 4 + 1] s and magnitudes U[0.5 F, F], each one
// seen in the world as it starts; a push too strong to survive is counted as the push's fall.
TEST(LocomotionEnv, TrainingPushesVaryInIntervalAndMagnitudeAndTheirFallsAreCounted) {
  EnvConfig cfg = env_config("a");
  cfg.push_force_n = 60.0;  // gentle: the baseline survives them
  cfg.push_interval_jitter_s = 1.0;
  cfg.push_force_min_fraction = 0.5;
  LocomotionEnv env(cfg, 9);
  Obs o;
  env.reset(std::nullopt, o.data());
  const Act zero = LocomotionEnv::zero_action();
  std::vector<double> starts, magnitudes;
  bool te = false, tr = false;
  StepInfo info;
  for (int t = 0; t < 1500 && !te; ++t) {  // 30 s
    env.step(zero.data(), o.data(), te, tr, info);
    if (info.pushed) {
      starts.push_back(info.episode_s - info.since_push_s);
      magnitudes.push_back(env.world().push_force_n().norm());
    }
  }
  ASSERT_FALSE(te) << "fell at " << info.episode_s << " s";
  ASSERT_GE(starts.size(), 6u);
  EXPECT_EQ(env.push_count(), static_cast<std::int64_t>(starts.size()));
  EXPECT_EQ(env.push_falls(), 0);
  std::vector<double> gaps{starts[0]};
  for (std::size_t i = 1; i < starts.size(); ++i) gaps.push_back(starts[i] - starts[i - 1]);
  for (double g : gaps) {
    EXPECT_GE(g, 3.0 - 0.021);  // to the control step (20 ms) the push waits for
    EXPECT_LE(g, 5.0 + 0.021);
  }
  for (double f : magnitudes) {
    EXPECT_GE(f, 30.0 - 1e-9);
    EXPECT_LE(f, 60.0 + 1e-9);
  }
  EXPECT_GT(*std::max_element(gaps.begin(), gaps.end()) - *std::min_element(gaps.begin(), gaps.end()), 0.2);
  EXPECT_GT(*std::max_element(magnitudes.begin(), magnitudes.end()) -
                *std::min_element(magnitudes.begin(), magnitudes.end()), 3.0);

  // The curriculum's knob: from the next push on, a shove no walker survives.
  env.set_push_force_n(3000.0);
  EXPECT_THROW(env.set_push_force_n(-1.0), std::invalid_argument);
  EXPECT_THROW(env.set_push_force_n(NAN), std::invalid_argument);
  te = false;
  for (int t = 0; t < 500 && !te; ++t) env.step(zero.data(), o.data(), te, tr, info);
  ASSERT_TRUE(te);
  EXPECT_GE(info.since_push_s, 0.0);
  EXPECT_LE(info.since_push_s, cfg.push_fall_window_s);
  EXPECT_EQ(env.push_falls(), 1);
  EXPECT_GE(env.world().push_force_n().norm(), 1500.0 - 1e-9);
}

TEST(LocomotionEnv, PushVarietyIsChecked) {
  EnvConfig cfg = env_config("a");
  cfg.push_interval_jitter_s = 4.0;  // not below the interval
  EXPECT_THROW(LocomotionEnv(cfg, 1), std::invalid_argument);
  cfg.push_interval_jitter_s = 0.0;
  cfg.push_force_min_fraction = 1.5;
  EXPECT_THROW(LocomotionEnv(cfg, 1), std::invalid_argument);
}

TEST(ObjectiveTask, ObjectivesAreReachableAndInsideTheRegions) {
  for (const std::string s : {"a", "c", "d"}) {
    World w(test::coman_config(s, 9));
    ObjectiveTask task(w.scenario().objective_regions());
    std::mt19937_64 rng(5);
    const Eigen::Vector3d start = w.scenario().start_xy_yaw();
    Eigen::Vector2d from = start.head<2>();
    task.reset(from, 0.0, rng);
    for (int k = 0; k < 200; ++k) {
      const Objective& o = task.objective();
      const Eigen::Vector2d p(o.x_m, o.y_m);
      EXPECT_LE((p - from).norm(), 5.0 + 1e-9) << s;
      EXPECT_TRUE(task.allowed(p)) << s;
      EXPECT_TRUE(task.segment_allowed(from, p)) << s;
      // Stand on it long enough to conquer it: a new objective follows.
      const int before = task.conquered();
      for (double t = 0; t < 1.6; t += 0.02) task.update(p, o.theta_rad, 0.02, rng);
      EXPECT_EQ(task.conquered(), before + 1);
      from = p;
    }
  }
}

TEST(ObjectiveTask, RewardIsProgressInDistanceAndAngle) {
  ObjectiveTask task({{-8, 8, -8, 8}});
  std::mt19937_64 rng(1);
  task.set_objective({3.0, 0.0, 1.0}, {0.0, 0.0}, 0.0);
  const double r = task.update({0.5, 0.0}, 0.2, 0.02, rng);
  EXPECT_NEAR(r, 2.0 * 0.5 + 3.5 * 0.2, 1e-12);
  // Conquest needs 1.5 s inside 15 cm, continuously.
  task.set_objective({1.0, 0.0, 0.0}, {0.0, 0.0}, 0.0);
  for (int i = 0; i < 70; ++i) task.update({1.1, 0.0}, 0.0, 0.02, rng);
  task.update({1.3, 0.0}, 0.0, 0.02, rng);  // steps out: the clock restarts
  for (int i = 0; i < 70; ++i) task.update({1.1, 0.0}, 0.0, 0.02, rng);
  EXPECT_EQ(task.conquered(), 0);
  for (int i = 0; i < 10; ++i) task.update({1.1, 0.0}, 0.0, 0.02, rng);
  EXPECT_EQ(task.conquered(), 1);
}

struct Buffers {
  std::vector<float> obs, rew, final_obs, secs;
  std::vector<std::uint8_t> term, trunc;
  std::vector<std::int32_t> fall, conq;
  explicit Buffers(int n)
      : obs(n * kObservationSize), rew(n), final_obs(n * kObservationSize), secs(n), term(n), trunc(n), fall(n), conq(n) {}
  BatchOutputs outputs() {
    return {obs.data(), rew.data(), term.data(), trunc.data(), final_obs.data(), fall.data(), secs.data(), conq.data()};
  }
};

TEST(BatchedEnv, ThreadsGiveTheSameResultsAsOneThread) {
  EnvConfig cfg = env_config("b");
  cfg.observation_noise = 0.1;
  cfg.push_force_n = 100.0;
  BatchedEnv one(cfg, 3, 1, 20), two(cfg, 3, 2, 20);
  Buffers a(3), b(3);
  one.reset(std::nullopt, a.obs.data());
  two.reset(std::nullopt, b.obs.data());
  std::vector<float> actions(3 * kActionSize);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  for (int t = 0; t < 60; ++t) {
    for (float& v : actions) v = u(rng);
    one.step(actions.data(), a.outputs());
    two.step(actions.data(), b.outputs());
    ASSERT_EQ(a.obs, b.obs);
    ASSERT_EQ(a.rew, b.rew);
  }
}

TEST(BatchedEnv, EndedEpisodesResetInTheSameStep) {
  EnvConfig cfg = env_config("a");
  cfg.max_episode_s = 0.4;  // 20 steps
  BatchedEnv envs(cfg, 2, 2, 1);
  Buffers b(2);
  envs.reset(std::nullopt, b.obs.data());
  const std::vector<float> actions(2 * kActionSize, 0.0f);
  int ended = 0;
  for (int t = 0; t < 20; ++t) {
    envs.step(actions.data(), b.outputs());
    for (int i = 0; i < 2; ++i) {
      EXPECT_FALSE(b.term[i]);
      if (b.trunc[i]) {
        ++ended;
        EXPECT_NEAR(b.secs[i], 0.4, 1e-6);
        // The next episode starts standing, Idle: phase 0 (sin 0, cos 1).
        EXPECT_EQ(b.obs[i * kObservationSize + obs::kPhase + 1], 1.0f);
        EXPECT_EQ(envs.env(i).world().time_s(), 0.0);
      }
    }
  }
  EXPECT_EQ(ended, 2);
  std::vector<float> bad(actions);
  bad[kActionSize + 2] = INFINITY;
  EXPECT_THROW(envs.step(bad.data(), b.outputs()), std::invalid_argument);
}

}  // namespace
}  // namespace cpgwalk::sim
