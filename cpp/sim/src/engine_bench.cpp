#include "cpgwalk/sim/engine_bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/walk_controller.h"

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

/// The engine's COM-fit problems of the step just planned (x, then y), rebuilt from its
/// plan, its parameters and the COM state it started from. Mirrors WalkEngine::begin_step:
/// the ZMP reference goes from the feet midpoint onto the support foot during Init Single
/// Support, stays there until the end of Init Double Support, then moves to the next
/// midpoint. replay_max_error_m reports it if the two ever drift apart.
std::array<ComFitProblem, 2> fit_problems(const StepPlan& p, const WalkParameters& params, const EngineConfig& cfg,
                                          const Eigen::Vector2d& com_m, const Eigen::Vector2d& com_vel_mps) {
  const Pose2 to_support = p.support.inverse();
  const Eigen::Vector2d c0 = to_support.transform(com_m), v0 = to_support.rotate(com_vel_mps);
  const Pose2 start_mid = to_support.compose(midpoint(p.support, p.swing_start));
  const Pose2 end_mid = to_support.compose(midpoint(p.support, p.swing_target));
  const double swing_side = p.support_foot == Foot::kRight ? 1.0 : -1.0;
  const Eigen::Vector2d zmp_at(0.0, swing_side * params[Param::kZmpInset]);
  const double t_on = p.single_support_begin_s;
  // Init Double Support and Double Support take equal shares of what follows single support.
  const double t_off = p.single_support_end_s + 0.5 * (p.duration_s - p.single_support_end_s);
  std::array<ComFitProblem, 2> out;
  for (int axis = 0; axis < 2; ++axis) {
    ComFitProblem& f = out[axis];
    f.omega0_rad_s = p.omega0_rad_s;
    f.beta_rad_s = M_PI / p.duration_s;
    f.harmonics = cfg.com_harmonics;
    const int m = cfg.fit_samples;
    f.sample_times_s.resize(m);
    f.zmp_reference_m.resize(m);
    const double from = axis == 0 ? start_mid.x_m : start_mid.y_m, to = axis == 0 ? end_mid.x_m : end_mid.y_m;
    for (int i = 0; i < m; ++i) {
      const double t = (i + 0.5) * p.duration_s / m;
      double z = zmp_at[axis];
      if (t < t_on) z = from + (zmp_at[axis] - from) * t / t_on;
      else if (t >= t_off && p.duration_s > t_off) z = zmp_at[axis] + (to - zmp_at[axis]) * (t - t_off) / (p.duration_s - t_off);
      f.sample_times_s[i] = t;
      f.zmp_reference_m[i] = z;
    }
    f.start_position_m = c0[axis];
    f.start_velocity_mps = v0[axis];
    f.end_position_m = to;
  }
  return out;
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
  WalkEngine engine;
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
    const auto problems = fit_problems(plan, engine.parameters(), engine.config(), before.com_m, before.com_velocity_mps);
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
