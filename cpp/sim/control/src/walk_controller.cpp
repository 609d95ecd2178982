#include "cpgwalk/sim/control/walk_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cpgwalk/sim/model/engine_robot.h"

namespace cpgwalk::sim {
namespace {

/// The engine drives the world's robot, so its robot model is that robot's spec with the
/// joint signs and leg limits of the model the world simulates.
engine::EngineConfig engine_for(const World& world, const engine::EngineConfig& numerics) {
  if (!world.config().robot) throw std::invalid_argument("WalkController needs a world with a robot spec");
  return engine_config(*world.config().robot, world.joint_signs(), world.leg_limits(), numerics);
}

}  // namespace

int physics_steps_per_update(double physics_dt_s) {
  if (!(physics_dt_s > 0.0 && physics_dt_s <= kMaxTimeStep_s)) {
    std::ostringstream msg;
    msg << "physics time step must be in (0, " << kMaxTimeStep_s << "] s, got " << physics_dt_s;
    throw std::invalid_argument(msg.str());
  }
  return std::max(1, static_cast<int>(std::lround(engine::kUpdatePeriod_s / physics_dt_s)));
}

WalkController::WalkController(World& world, WalkControllerConfig config)
    : world_(world), config_(config), engine_(engine_for(world, config.engine)) {
  config_.engine = engine_.config();
  if (!(config_.residual_cutoff_hz >= 0.0)) {
    throw std::invalid_argument("residual_cutoff_hz must be >= 0");
  }
  if (config_.physics_steps_per_update < 0) {
    throw std::invalid_argument("physics_steps_per_update must be >= 0 (0: derived from the time step), got " +
                                std::to_string(config_.physics_steps_per_update));
  }
  if (config_.physics_steps_per_update == 0) {
    config_.physics_steps_per_update = physics_steps_per_update(world_.time_step_s());
  }
  // Checked here, not at the first step, so that a bad pairing fails where it is made.
  if (update_period_s() > engine::kMaxUpdatePeriod_s) {
    throw std::invalid_argument("physics_steps_per_update x time step = " + std::to_string(update_period_s()) +
                                " s exceeds the engine's longest update, " +
                                std::to_string(engine::kMaxUpdatePeriod_s) + " s");
  }
  imu_in_waist_ = Eigen::Quaterniond(world_.imu_in_base().linear());
  reset();
}

void WalkController::reset(engine::Foot first_support) {
  world_.reset_robot();
  engine_.reset(first_support);
  residuals_.fill(0.0);
  filtered_residuals_.fill(0.0);
  const Eigen::Vector3d start = world_.scenario().start_xy_yaw();
  plan_in_world_ = {start.x(), start.y(), start.z()};
  targets_ = engine_.output().joint_targets_rad;
  read_sensors();
}

void WalkController::read_sensors() {
  sensors_ = world_.sensors(config_.noisy_sensors);
  // The IMU is mounted on the waist: waist orientation = IMU orientation * (IMU in waist)^-1.
  const Eigen::Quaterniond waist = sensors_.imu_orientation * imu_in_waist_.conjugate();
  const Eigen::Vector3d gyro_waist = imu_in_waist_ * sensors_.imu_angular_velocity_rad_s;
  attitude_ = engine::attitude_from_waist(waist, gyro_waist);
}

void WalkController::set_joint_residuals(const engine::JointTargets& r) {
  for (double v : r) {
    if (!std::isfinite(v)) throw std::invalid_argument("joint residuals hold a non-finite value");
  }
  residuals_ = r;
}

int WalkController::step() {
  read_sensors();
  engine::EngineInput in;
  in.dt_s = update_period_s();
  in.attitude = attitude_;
  in.right_foot_force_n = sensors_.right_foot.force_world_n.z();
  in.left_foot_force_n = sensors_.left_foot.force_world_n.z();
  const engine::EngineOutput& out = engine_.update(in);
  const double alpha = config_.residual_cutoff_hz > 0.0
                           ? 1.0 - std::exp(-2.0 * M_PI * config_.residual_cutoff_hz * in.dt_s)
                           : 1.0;
  Eigen::VectorXd q(kJointCount);
  // The residuals are in role space (the policy's actions mirror as COMAN's joints do); the
  // engine's targets are already the robot's joints', so the residuals take the signs here.
  // For COMAN, 1.0 * r == r: its targets are bit for bit what they were before the signs.
  const engine::JointSigns& sign = engine_.config().robot.joint_sign;
  for (int j = 0; j < kNumJoints; ++j) {
    filtered_residuals_[j] += alpha * (residuals_[j] - filtered_residuals_[j]);
    targets_[j] = out.joint_targets_rad[j] + sign[j] * filtered_residuals_[j];
    q[j] = targets_[j];
  }
  world_.robot().set_targets(q, Eigen::VectorXd::Zero(kJointCount));
  return world_.step(config_.physics_steps_per_update);
}

}  // namespace cpgwalk::sim
