// Same seed, same trajectory, bit for bit; threads change nothing.
#include <gtest/gtest.h>
#include <BulletDynamics/ConstraintSolver/btTypedConstraint.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/physics/physics_settings.h"
#include "cpgwalk/sim/env/thread_pool.h"
#include "test_util.h"

namespace cpgwalk::sim {
namespace {

/// Steps a world with moving joint targets and a push; returns its final state.
std::vector<double> run(const WorldConfig& cfg) {
  World w(cfg);
  const engine::JointTargets nominal = standing_pose_rad(coman_robot(), coman_joint_signs(), coman_leg_limits());
  Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(nominal.data(), nominal.size());
  for (int k = 0; k < 400; ++k) {
    Eigen::VectorXd target = q0;
    for (int j = 0; j < target.size(); ++j) target[j] += 0.1 * std::sin(0.05 * k + j);
    w.robot().set_targets(target, Eigen::VectorXd::Zero(target.size()));
    if (k == 100) w.push(Eigen::Vector3d(80, 30, 0), 0.025, Eigen::Vector3d::Zero());
    w.step(2);
  }
  std::vector<double> out;
  const SensorReadings s = w.sensors(true);
  for (int j = 0; j < s.joint_pos_rad.size(); ++j) out.push_back(s.joint_pos_rad[j]);
  const BaseState b = w.base_state();
  for (int i = 0; i < 3; ++i) out.push_back(b.position_m[i]);
  out.push_back(b.orientation.w());
  out.push_back(s.right_foot.force_world_n.z());
  return out;
}

WorldConfig noisy(const std::string& scenario, std::uint64_t seed) {
  WorldConfig c = test::coman_config(scenario, seed);
  c.observation_noise = 0.1;
  return c;
}

TEST(Determinism, SameSeedSameTrajectoryBitForBit) {
  for (const std::string s : {"b", "c", "d"}) {
    EXPECT_EQ(run(noisy(s, 11)), run(noisy(s, 11))) << s;
  }
}

TEST(Determinism, DifferentSeedsDiffer) {
  EXPECT_NE(run(noisy("b", 11)), run(noisy("b", 12)));
}

// Worlds are built on the batched env's worker threads. A scenario must not touch state
// shared between worlds while it builds or tears down (Bullet's one-body constraints all
// anchor to a single static body, and adding a constraint writes to it: the seesaws of
// (d) once corrupted the heap when two threads built their worlds at the same moment).
TEST(Determinism, WorldsBuiltAndDestroyedOnFourThreadsAtOnce) {
  constexpr int kThreads = 4, kWorldsPerThread = 25;
  std::vector<std::thread> threads;
  std::vector<int> built(kThreads, 0);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([t, &built] {
      for (int k = 0; k < kWorldsPerThread; ++k) {
        World w(test::coman_config("d", 100 * t + k));
        w.step(1);
        built[t] += std::isfinite(w.base_state().position_m.z()) ? 1 : 0;
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(built[t], kWorldsPerThread) << "thread " << t;
  // The race needs two threads in the same few instructions, so the loop above rarely
  // catches it; what makes it possible can be seen directly: a world with seesaws must
  // leave Bullet's shared static body alone.
  {
    World d(test::coman_config("d", 1));
    EXPECT_EQ(btTypedConstraint::getFixedBody().getNumConstraintRefs(), 0);
  }
}

TEST(Determinism, TwoThreadsEqualSequential) {
  const std::vector<double> a = run(noisy("b", 5)), b = run(noisy("d", 6));
  std::vector<double> ta, tb;
  std::thread t1([&] { ta = run(noisy("b", 5)); });
  std::thread t2([&] { tb = run(noisy("d", 6)); });
  t1.join();
  t2.join();
  EXPECT_EQ(a, ta);
  EXPECT_EQ(b, tb);
}

// Threads take task indices as they free up: every index runs exactly once per call,
// whatever the tasks cost and however many calls follow each other.
TEST(ThreadPool, RunsEveryTaskOnceWhenTheirCostsDiffer) {
  ThreadPool pool(3);
  for (int call = 0; call < 50; ++call) {
    const int n = 1 + call % 17;
    std::vector<std::atomic<int>> runs(n);
    pool.parallel_for(n, [&](int i) {
      if (i % 4 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
      runs[i].fetch_add(1);
    });
    for (int i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "call " << call << ", task " << i;
  }
  EXPECT_THROW(pool.parallel_for(5, [](int i) { if (i == 3) throw std::runtime_error("task 3"); }),
               std::runtime_error);
}

TEST(PhysicsPresets, NamedSettingsAndAClearErrorForOthers) {
  EXPECT_EQ(physics_preset("default").solver_iterations, PhysicsSettings{}.solver_iterations);
  EXPECT_EQ(physics_preset("iterations20").solver_iterations, 20);
  EXPECT_EQ(physics_preset("iterations20").time_step_s, PhysicsSettings{}.time_step_s);
  EXPECT_FALSE(physics_preset("default").friction_anchor);
  EXPECT_FALSE(physics_preset("iterations20").friction_anchor);
  EXPECT_TRUE(physics_preset("anchor").friction_anchor);
  EXPECT_EQ(physics_preset("anchor").solver_iterations, PhysicsSettings{}.solver_iterations);
  const PhysicsSettings dt200 = physics_preset("dt200_rows");
  EXPECT_EQ(dt200.time_step_s, 1.0 / 200.0);
  EXPECT_TRUE(dt200.servo_rows_on_legs && dt200.friction_anchor);
  EXPECT_EQ(dt200.solver_iterations, 12);
  try {
    physics_preset("fast");
    FAIL() << "no error for an unknown preset";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("default, iterations20"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cpgwalk::sim
