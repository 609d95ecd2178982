#include "cpgwalk/sim/env/locomotion_env.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/sim/env/observation_terms.h"

namespace cpgwalk::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("env config: " + what);
}

}  // namespace

LocomotionEnv::LocomotionEnv(const EnvConfig& config, std::uint64_t seed) : config_(config) {
  require(config_.engine_updates_per_step >= 1, "engine_updates_per_step must be >= 1");
  require(config_.physics_steps_per_update >= 0, "physics_steps_per_update must be >= 0 (0: derived from the time step)");
  require(config_.max_episode_s >= 0.0, "max_episode_s must be >= 0 (0: no limit)");
  require(config_.push_force_n >= 0.0 && std::isfinite(config_.push_force_n), "push_force_n must be >= 0");
  require(config_.push_interval_s > 0.0, "push_interval_s must be > 0");
  require(config_.push_duration_s > 0.0, "push_duration_s must be > 0");
  require(config_.push_interval_jitter_s >= 0.0 && config_.push_interval_jitter_s < config_.push_interval_s,
          "push_interval_jitter_s must be in [0, push_interval_s)");
  require(config_.push_force_min_fraction >= 0.0 && config_.push_force_min_fraction <= 1.0,
          "push_force_min_fraction must be in [0, 1]");
  require(config_.push_fall_window_s >= 0.0 && std::isfinite(config_.push_fall_window_s),
          "push_fall_window_s must be >= 0");
  require(config_.observation_noise >= 0.0 && config_.observation_noise < 1.0, "observation_noise must be in [0, 1)");
  require(config_.nominal_step_duration_s > 0.0, "nominal_step_duration_s must be > 0");
  if (config_.record_pushes) push_log_ = std::make_unique<PushLog>(config_.push_fall_window_s);
  build_world(seed);
  std::array<float, kObservationSize> scratch{};
  reset(std::nullopt, scratch.data());
}

LocomotionEnv::~LocomotionEnv() = default;

double LocomotionEnv::control_period_s() const {
  return config_.engine_updates_per_step * controller_->update_period_s();
}

void LocomotionEnv::build_world(std::uint64_t seed) {
  rng_.seed(seed);
  WorldConfig wc;
  wc.scenario = config_.scenario;
  wc.seed = seed;
  wc.robot = config_.robot ? config_.robot.get() : &coman_robot();
  wc.model_path = config_.model_path.empty() && config_.robot ? config_.robot->resolved_urdf_path() : config_.model_path;
  wc.physics = config_.physics;
  wc.observation_noise = config_.observation_noise;
  controller_.reset();  // it refers to the old world: destroy it before the world
  world_ = std::make_unique<World>(wc);
  WalkControllerConfig cc;
  cc.physics_steps_per_update = config_.physics_steps_per_update;
  cc.residual_cutoff_hz = config_.residual_cutoff_hz;
  cc.noisy_sensors = config_.observation_noise > 0.0;
  cc.engine.step_adjustment = config_.step_adjustment;
  controller_ = std::make_unique<WalkController>(*world_, cc);
  task_ = std::make_unique<ObjectiveTask>(world_->scenario().objective_regions(), config_.task);
  const ArticulatedModel& m = world_->robot().model();
  const RobotSpec& robot = *world_->config().robot;
  sole_frames_ = {m.frame(robot.right_sole_frame), m.frame(robot.left_sole_frame)};
}

Eigen::Vector3d LocomotionEnv::robot_xy_yaw() const {
  const BaseState b = world_->base_state();
  const Eigen::Vector3d heading = b.orientation * Eigen::Vector3d::UnitX();
  return {b.position_m.x(), b.position_m.y(), std::atan2(heading.y(), heading.x())};
}

void LocomotionEnv::begin_episode(engine::Foot first_support) {
  if (push_log_) push_log_->on_step(episode_s_, false, true, FallReason::kNone);  // a reset cuts a push's window
  controller_->reset(first_support);
  controller_->engine().set_walking(true);  // the learning task always walks
  previous_action_.fill(0.0f);
  episode_s_ = 0.0;
  last_push_s_ = -1.0;
  next_push_s_ = next_push_interval_s();
}

void LocomotionEnv::record_push(double force_n, double world_direction_rad) {
  const engine::EngineOutput& o = controller_->last_output();
  PushEvent e;
  e.episode_s = episode_s_;
  e.force_n = force_n;
  e.direction_rad = std::remainder(world_direction_rad - robot_xy_yaw().z(), 2 * M_PI);
  e.walk_state = o.state;
  e.support_foot = o.support_foot;
  e.phase = o.phase;
  e.step_time_s = o.step_time_s;
  push_log_->on_push(e);
}

std::vector<PushEvent> LocomotionEnv::take_push_events() {
  return push_log_ ? push_log_->take() : std::vector<PushEvent>{};
}

double LocomotionEnv::next_push_interval_s() {
  // No draw without jitter (or without pushes): the RNG stream, and so every episode, is
  // then that of an env without these settings.
  if (config_.push_interval_jitter_s <= 0.0 || config_.push_force_n <= 0.0) return config_.push_interval_s;
  std::uniform_real_distribution<double> u(config_.push_interval_s - config_.push_interval_jitter_s,
                                           config_.push_interval_s + config_.push_interval_jitter_s);
  return u(rng_);
}

void LocomotionEnv::set_push_force_n(double force_n) {
  require(force_n >= 0.0 && std::isfinite(force_n), "push_force_n must be >= 0");
  config_.push_force_n = force_n;
}

void LocomotionEnv::reset(std::optional<std::uint64_t> seed, float* obs_out) {
  if (seed) build_world(*seed);
  begin_episode(engine::Foot::kRight);
  const Eigen::Vector3d r = robot_xy_yaw();
  task_->reset(r.head<2>(), r.z(), rng_);
  apply_action({});
  observe(obs_out);
}

void LocomotionEnv::reset_with(engine::Foot first_support, const Objective& objective, float* obs_out) {
  begin_episode(first_support);
  const Eigen::Vector3d r = robot_xy_yaw();
  task_->set_objective(objective, r.head<2>(), r.z());
  apply_action({});
  observe(obs_out);
}

std::array<float, kActionSize> LocomotionEnv::zero_action() { return {}; }

void LocomotionEnv::apply_action(const std::array<double, kActionSize>& a) {
  const std::vector<double>& scale = action_scales();
  engine::WalkEngine& eng = controller_->engine();
  // Step command: the baseline steering plus the residuals, clamped to the engine's limits.
  const Eigen::Vector3d r = robot_xy_yaw();
  const engine::BodyVelocity v = steer(task_->objective_in_robot(r.head<2>(), r.z()), config_.steering);
  const double duration = config_.nominal_step_duration_s + scale[act::kStepDuration] * a[act::kStepDuration];
  const engine::CommandLimits& lim = eng.config().robot.command_limits;
  engine::WalkCommand cmd = engine::command_from_velocity(
      v.vx_mps, v.vy_mps, v.vtheta_rad_s, std::clamp(duration, lim.lower.duration_s, lim.upper.duration_s));
  cmd.step_length_m += scale[act::kStepLength] * a[act::kStepLength];
  cmd.step_width_m += scale[act::kStepWidth] * a[act::kStepWidth];
  cmd.rotation_rad += scale[act::kRotation] * a[act::kRotation];
  eng.set_command(cmd);  // clamped to the limits by the filter
  // Engine parameters relative to their defaults.
  using engine::Param;
  auto set = [&](Param p, int entry) {
    eng.parameters().set_clamped(p, eng.parameters().info(p).default_value + scale[entry] * a[entry]);
  };
  set(Param::kComHeight, act::kComHeight);
  set(Param::kPitchKp, act::kPitchKp);
  set(Param::kPitchKd, act::kPitchKd);
  set(Param::kRollKp, act::kRollKp);
  set(Param::kRollKd, act::kRollKd);
  engine::JointTargets residual{};
  for (int j = 0; j < kNumJoints; ++j) residual[j] = scale[act::kJointResiduals + j] * a[act::kJointResiduals + j];
  controller_->set_joint_residuals(residual);
}

double LocomotionEnv::step(const float* action, float* obs_out, bool& terminated, bool& truncated, StepInfo& info) {
  std::array<double, kActionSize> a{};
  for (int i = 0; i < kActionSize; ++i) {
    if (!std::isfinite(action[i])) {
      throw std::invalid_argument("action[" + std::to_string(i) + "] is not finite");
    }
    a[i] = std::clamp(static_cast<double>(action[i]), -1.0, 1.0);
    previous_action_[i] = static_cast<float>(a[i]);
  }
  apply_action(a);
  info = StepInfo{};
  terminated = truncated = false;
  for (int k = 0; k < config_.engine_updates_per_step; ++k) {
    if (config_.push_force_n > 0.0 && episode_s_ + 1e-9 >= next_push_s_) {
      std::uniform_real_distribution<double> angle(0.0, 2 * M_PI);
      const double phi = angle(rng_);
      double magnitude = config_.push_force_n;
      if (config_.push_force_min_fraction < 1.0) {
        std::uniform_real_distribution<double> u(config_.push_force_min_fraction * config_.push_force_n,
                                                 config_.push_force_n);
        magnitude = u(rng_);
      }
      world_->push(magnitude * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0), config_.push_duration_s,
                   Eigen::Vector3d::Zero());
      if (push_log_) record_push(magnitude, phi);
      last_push_s_ = episode_s_;
      next_push_s_ += next_push_interval_s();
      info.pushed = true;
      ++push_count_;
    }
    controller_->step();
    episode_s_ += controller_->update_period_s();
    if (world_->diverged()) break;
  }
  const Eigen::Vector3d r = robot_xy_yaw();
  double reward = 0.0;
  info.fall = check_fall(*world_, config_.fall);
  if (info.fall == FallReason::kNone) {
    reward = task_->update(r.head<2>(), r.z(), control_period_s(), rng_);
  }
  terminated = info.fall != FallReason::kNone;
  info.since_push_s = last_push_s_ < 0.0 ? -1.0 : episode_s_ - last_push_s_;
  if (terminated && last_push_s_ >= 0.0 && info.since_push_s <= config_.push_fall_window_s + 1e-9) ++push_falls_;
  truncated = !terminated && config_.max_episode_s > 0.0 && episode_s_ + 1e-9 >= config_.max_episode_s;
  if (push_log_) push_log_->on_step(episode_s_, terminated, truncated, info.fall);
  info.conquered = task_->conquered();
  info.episode_s = episode_s_;
  observe(obs_out);
  if (!std::isfinite(reward)) reward = 0.0;
  return reward;
}

ObservationInputs LocomotionEnv::observation_inputs() const {
  ObservationInputs in;
  in.sensors = &controller_->last_sensors();
  in.engine = &controller_->last_output();
  in.attitude = &controller_->last_attitude();
  const Eigen::Quaterniond imu_in_waist(world_->imu_in_base().linear());
  in.gyro_waist_rad_s = imu_in_waist * in.sensors->imu_angular_velocity_rad_s;
  in.weight_n = world_->robot().model().total_mass_kg() * world_->config().physics.gravity_mps2;
  for (int f = 0; f < 2; ++f) in.world_to_sole[f] = world_->robot().frame_pose(sole_frames_[f]).inverse();
  const Eigen::Vector3d r = robot_xy_yaw();
  in.objective = task_->objective_in_robot(r.head<2>(), r.z());
  const double d = in.objective.head<2>().norm();
  if (d > config_.task.max_objective_distance_m) in.objective.head<2>() *= config_.task.max_objective_distance_m / d;
  in.previous_action = previous_action_.data();
  in.joint_sign = &world_->joint_signs();
  return in;
}

void LocomotionEnv::observe(float* out) {
  std::fill(out, out + kObservationSize, 0.0f);
  if (world_->diverged()) return;  // no NaN reaches the policy; the episode ends
  const ObservationInputs in = observation_inputs();
  std::uniform_real_distribution<double> noise(1.0 - config_.observation_noise, 1.0 + config_.observation_noise);
  const bool noisy = config_.observation_noise > 0.0;
  std::array<double, kObservationSize> raw{};
  for (const ObservationTerm& term : observation_terms()) {
    const int offset = obs_offset(term.id), size = kObsTermSize[static_cast<int>(term.id)];
    term.fill(in, raw.data() + offset);
    for (int i = 0; i < size; ++i) {
      const double v = term.noisy && noisy ? raw[offset + i] * noise(rng_) : raw[offset + i];
      const double entry = term.scales[i] * v;
      out[offset + i] = static_cast<float>(std::clamp(std::isfinite(entry) ? entry : 0.0, -kObservationClip, kObservationClip));
    }
  }
}

}  // namespace cpgwalk::sim
