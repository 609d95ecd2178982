#include "cpgwalk/sim/bench/benchmark.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/engine_robot.h"

namespace cpgwalk::sim {
namespace {

using Clock = std::chrono::steady_clock;

long long run(World& w, double sim_seconds, bool moving_targets, double* min_base_height_m) {
  const long long n = std::llround(sim_seconds / w.time_step_s());
  const engine::JointTargets nominal = standing_pose_rad(coman_robot(), coman_joint_signs(), coman_leg_limits());
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(nominal.data(), nominal.size());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q0.size());
  Eigen::VectorXd target = q0;
  double lowest = INFINITY;
  const Eigen::Vector3d start = w.scenario().start_xy_yaw();
  const double ground = w.terrain_height(start.x(), start.y());
  for (long long k = 0; k < n; ++k) {
    if (moving_targets) {
      // Waist (0.1 rad) and arms (0.3 rad) swing while the legs hold the pose: a load
      // that keeps COMAN upright (0.2 rad at the waist topples it), so the figure is for
      // a standing robot, not one lying on the ground.
      const double phase = 2.0 * M_PI * 1.0 * w.time_s();
      for (int j = 0; j < target.size(); ++j) {
        if (is_leg_joint(j)) continue;
        const double amplitude_rad = j < kRHipSag ? 0.1 : 0.3;  // waist, arms
        target[j] = q0[j] + amplitude_rad * std::sin(phase + j);
      }
      w.robot().set_targets(target, zero);
    }
    w.step(1);
    if (k % 100 == 0) lowest = std::min(lowest, w.base_state().position_m.z() - ground);
  }
  *min_base_height_m = lowest;
  return n;
}

}  // namespace

PhysicsBenchResult bench_world(const WorldConfig& config, double sim_seconds, bool moving_targets) {
  World w(config);
  PhysicsBenchResult r;
  const auto t0 = Clock::now();
  r.steps = run(w, sim_seconds, moving_targets, &r.min_base_height_m);
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.sim_s = r.steps * w.time_step_s();
  return r;
}

PhysicsBenchResult bench_threads(const WorldConfig& config, int threads, double sim_seconds,
                                 bool moving_targets) {
  if (threads < 1 || threads > kMaxThreads) {
    throw std::invalid_argument("threads must be in [1, " + std::to_string(kMaxThreads) + "], got " +
                                std::to_string(threads));
  }
  std::vector<std::unique_ptr<World>> worlds;
  for (int i = 0; i < threads; ++i) {
    WorldConfig c = config;
    c.seed = config.seed + static_cast<std::uint64_t>(i);
    worlds.push_back(std::make_unique<World>(c));
  }
  std::vector<long long> steps(threads, 0);
  std::vector<double> lowest(threads, INFINITY);
  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) {
    pool.emplace_back([&, i] { steps[i] = run(*worlds[i], sim_seconds, moving_targets, &lowest[i]); });
  }
  for (auto& t : pool) t.join();
  PhysicsBenchResult r;
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (long long s : steps) r.steps += s;
  for (double h : lowest) r.min_base_height_m = std::min(r.min_base_height_m, h);
  r.sim_s = r.steps * config.physics.time_step_s;
  return r;
}

}  // namespace cpgwalk::sim
