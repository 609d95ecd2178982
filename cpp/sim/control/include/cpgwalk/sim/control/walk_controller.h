// Couples the walk engine to a simulated world: reads the sensors, runs the engine at
// its control rate, adds joint residuals after IK, sends the targets to the servos and
// steps the physics in between. This is the baseline controller of the paper, and the
// inner loop of the learning environment.
#pragma once

#include <Eigen/Core>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::sim {

/// Physics steps per engine update for a physics step of `physics_dt_s`: the engine's
/// period over the physics step, rounded, at least 1 (2 at the default 1/400 s). Throws
/// std::invalid_argument for a step outside (0, kMaxTimeStep_s].
int physics_steps_per_update(double physics_dt_s);

struct WalkControllerConfig {
  /// Physics steps per engine update; 0 (the default): physics_steps_per_update() of the
  /// world's time step. The controller's config() holds the value in use.
  int physics_steps_per_update = 0;
  /// Read sensors with the world's observation noise (the engine sees what a robot would).
  bool noisy_sensors = true;
  /// Cut-off (Hz) of the first-order low-pass filter the joint residuals go through,
  /// evaluated at the engine rate; 0 passes them unfiltered.
  double residual_cutoff_hz = 4.0;
  /// The engine's numerics; its robot model is always the world's robot's (the
  /// controller's config() holds the one in use).
  engine::EngineConfig engine;
};

class WalkController {
 public:
  /// `world` must outlive the controller and hold a robot (WorldConfig::robot).
  explicit WalkController(World& world, WalkControllerConfig config = {});

  engine::WalkEngine& engine() { return engine_; }
  const engine::WalkEngine& engine() const { return engine_; }
  World& world() { return world_; }
  const WalkControllerConfig& config() const { return config_; }
  double update_period_s() const { return config_.physics_steps_per_update * world_.time_step_s(); }

  /// Robot back at the scenario start in the standing pose, engine Idle, residuals zero;
  /// the first step stands on `first_support`.
  void reset(engine::Foot first_support = engine::Foot::kRight);
  /// One engine update, then `physics_steps_per_update` physics steps. Returns the
  /// physics steps taken (fewer if the world diverged).
  int step();

  /// Joint-position offsets (rad, `Joint` order, role space: each times the robot's joint
  /// sign) added to the engine's targets after IK, through the low-pass filter. Throws
  /// std::invalid_argument on non-finite values.
  void set_joint_residuals(const engine::JointTargets& residuals_rad);
  const engine::JointTargets& joint_residuals() const { return residuals_; }
  const engine::JointTargets& filtered_residuals() const { return filtered_residuals_; }

  const engine::EngineOutput& last_output() const { return engine_.output(); }
  /// The targets last sent to the servos (engine + residuals), rad, the robot's joint
  /// directions (as the sensors' joint angles).
  const engine::JointTargets& last_targets() const { return targets_; }
  const SensorReadings& last_sensors() const { return sensors_; }
  /// The waist attitude the engine was given, derived from last_sensors() (IMU).
  const engine::TorsoAttitude& last_attitude() const { return attitude_; }

  /// The engine's plan frame in the world (ground plane): the start pose of the robot.
  const engine::Pose2& plan_in_world() const { return plan_in_world_; }
  /// A plan-frame point (x, y) in world coordinates.
  Eigen::Vector2d plan_to_world(const Eigen::Vector2d& p) const { return plan_in_world_.transform(p); }

 private:
  World& world_;
  WalkControllerConfig config_;
  engine::WalkEngine engine_;
  engine::JointTargets residuals_{}, filtered_residuals_{}, targets_{};
  void read_sensors();

  SensorReadings sensors_;
  engine::TorsoAttitude attitude_;
  engine::Pose2 plan_in_world_;
  Eigen::Quaterniond imu_in_waist_ = Eigen::Quaterniond::Identity();
};

}  // namespace cpgwalk::sim
