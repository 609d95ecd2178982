#include "cpgwalk/sim/bench/engine_bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/model/engine_robot.h"

namespace cpgwalk::sim {
namespace {

using Clock = std::chrono::steady_clock;
using namespace cpgwalk::engine;

double ns_since(Clock::time_point t0) { return std::chrono::duration<double, std::nano>(Clock::now() - t0).count(); }

constexpr double kWeightN = 32.054 * 9.81;  // COMAN's mass (assets/coman) on the feet in contact
constexpr double kInAirM = 1e-3;            // a sole higher than this carries no weight

/// The sensor input of a robot tracking the engine perfectly while swaying a little: the
/// weight shared by the feet on the ground, the torso rocking by 0.01 rad.
EngineInput synthetic_input(const EngineOutput& last, double t_s, double dt_s) {
  EngineInput in;
  in.dt_s = dt_s;
  const bool right_down = last.right_foot.z_m <= kInAirM, left_down = last.left_foot.z_m <= kInAirM;
  const double share = kWeightN / std::max(1, int(right_down) + int(left_down));
  in.right_foot_force_n = right_down ? share : 0.0;
  in.left_foot_force_n = left_down ? share : 0.0;
  const double w_roll = 2 * M_PI * 1.7, w_pitch = 2 * M_PI * 0.9;  // incommensurate with the gait
  in.attitude = {0.01 * std::sin(w_roll * t_s), 0.01 * std::sin(w_pitch * t_s), 0.01 * w_roll * std::cos(w_roll * t_s),
                 0.01 * w_pitch * std::cos(w_pitch * t_s)};
  return in;
}

/// Mean wall time (us) of `repeats` fits, and the last result.
ComFitResult timed_fit(const ComFitProblem& prob, const PfsOscillator* warm, int repeats, double& us) {
  ComFitResult r;
  const auto t0 = Clock::now();
  for (int k = 0; k < repeats; ++k) r = fit_com(prob, warm);
  us = ns_since(t0) / 1e3 / repeats;
  return r;
}

double max_difference(const PfsOscillator& a, const PfsOscillator& b, const Eigen::VectorXd& times) {
  double e = 0.0;
  for (Eigen::Index i = 0; i < times.size(); ++i) e = std::max(e, std::fabs(a.value(times[i]) - b.value(times[i])));
  return e;
}

}  // namespace

EngineBenchResult bench_engine(double sim_seconds, double dt_s, const WalkCommand& command, int fit_repeats) {
  if (!(sim_seconds > 0) || !(dt_s > 0) || fit_repeats < 1) {
    throw std::invalid_argument("bench_engine: sim_seconds and dt_s must be positive, fit_repeats >= 1");
  }
  WalkEngine engine(engine_config(coman_robot(), coman_joint_signs(), coman_leg_limits()));
  engine.set_command(command);
  engine.set_walking(true);
  EngineBenchResult r;
  r.com_harmonics = engine.config().com_harmonics;
  r.fit_samples = engine.config().fit_samples;
  const long long n = std::llround(sim_seconds / dt_s);
  double step_start_ns = 0.0, other_ns = 0.0, cold_us = 0.0, warm_us = 0.0;
  long long step_starts = 0, warm_fits = 0;
  long cold_iterations = 0, warm_iterations = 0;
  PfsOscillator warm[2][2];  // [axis][support foot], as the engine keeps them
  bool warm_valid[2][2] = {{false, false}, {false, false}};
  double half_x = 0.0;
  for (long long k = 0; k < n; ++k) {
    const EngineOutput before = engine.output();
    const EngineInput in = synthetic_input(before, k * dt_s, dt_s);
    const auto t0 = Clock::now();
    const EngineOutput& out = engine.update(in);
    const double ns = ns_since(t0);
    r.max_ns_per_update = std::max(r.max_ns_per_update, ns);
    if (k == n / 2) half_x = out.com_m.x();
    if (!out.step_started) {
      other_ns += ns;
      continue;
    }
    step_start_ns += ns;
    ++step_starts;
    const StepPlan& plan = engine.step_plan();
    const auto& problems = plan.com_fit_problems;
    const int side = plan.support_foot == Foot::kLeft ? 1 : 0;
    for (int axis = 0; axis < 2; ++axis) {
      double us = 0.0;
      const ComFitResult cold = timed_fit(problems[axis], nullptr, fit_repeats, us);
      cold_us += us;
      cold_iterations += cold.iterations;
      ++r.fits;
      ComFitResult used = cold;
      if (warm_valid[axis][side]) {
        used = timed_fit(problems[axis], &warm[axis][side], fit_repeats, us);
        warm_us += us;
        warm_iterations += used.iterations;
        ++warm_fits;
      }
      warm[axis][side] = used.com;
      warm_valid[axis][side] = true;
      const PfsOscillator& engine_com = axis == 0 ? plan.com_x : plan.com_y;
      r.replay_max_error_m =
          std::max(r.replay_max_error_m, max_difference(used.com, engine_com, problems[axis].sample_times_s));
    }
  }
  r.updates = n;
  r.steps = engine.output().steps;
  r.sim_s = n * dt_s;
  r.wall_s = (step_start_ns + other_ns) / 1e9;
  r.ns_per_update = n > 0 ? (step_start_ns + other_ns) / n : 0.0;
  r.ns_per_step_start_update = step_starts > 0 ? step_start_ns / step_starts : 0.0;
  r.ns_per_other_update = n > step_starts ? other_ns / (n - step_starts) : 0.0;
  r.fit_cold_us = r.fits > 0 ? cold_us / r.fits : 0.0;
  r.fit_cold_iterations = r.fits > 0 ? double(cold_iterations) / r.fits : 0.0;
  r.fit_warm_us = warm_fits > 0 ? warm_us / warm_fits : 0.0;
  r.fit_warm_iterations = warm_fits > 0 ? double(warm_iterations) / warm_fits : 0.0;
  const double half_s = r.sim_s - (n / 2) * dt_s;
  r.com_speed_mps = half_s > 0 ? (engine.output().com_m.x() - half_x) / half_s : 0.0;
  return r;
}

ControllerBenchResult bench_controller(const WorldConfig& config, double sim_seconds, const WalkCommand& command) {
  if (!(sim_seconds > 0)) throw std::invalid_argument("bench_controller: sim_seconds must be positive");
  World world(config);
  WalkController controller(world);
  controller.engine().set_command(command);
  controller.engine().set_walking(true);
  const Eigen::Vector3d start = world.base_state().position_m;
  const long long n = std::llround(sim_seconds / controller.update_period_s());
  ControllerBenchResult r;
  r.min_base_height_m = start.z();
  const auto t0 = Clock::now();
  for (long long k = 0; k < n && !world.diverged(); ++k) {
    r.physics_steps += controller.step();
    ++r.steps;
    r.min_base_height_m = std::min(r.min_base_height_m, world.base_state().position_m.z());
  }
  r.wall_s = ns_since(t0) / 1e9;
  r.sim_s = world.time_s();
  const Eigen::Vector3d moved = world.base_state().position_m - start;
  const double yaw = controller.plan_in_world().yaw_rad;
  r.distance_m = std::cos(yaw) * moved.x() + std::sin(yaw) * moved.y();
  return r;
}

}  // namespace cpgwalk::sim
