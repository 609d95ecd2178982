#include "convert.h"

#include <pybind11/eigen.h>

#include "cpgwalk/sim/model/engine_robot.h"

namespace cpgwalk::bindings {
namespace py = pybind11;
namespace {

py::dict foot_dict(const sim::FootContact& f) {
  py::dict d;
  d["in_contact"] = f.in_contact;
  d["force_world_n"] = f.force_world_n;
  d["cop_world_m"] = f.cop_world_m;
  return d;
}

}  // namespace

Eigen::Vector4d quat_xyzw(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

py::dict sensors_dict(const sim::SensorReadings& s) {
  py::dict d;
  d["time_s"] = s.time_s;
  d["joint_pos_rad"] = s.joint_pos_rad;
  d["joint_vel_rad_s"] = s.joint_vel_rad_s;
  d["joint_torque_nm"] = s.joint_torque_nm;
  d["imu_orientation_xyzw"] = quat_xyzw(s.imu_orientation);
  d["imu_angular_velocity_rad_s"] = s.imu_angular_velocity_rad_s;
  d["imu_linear_acceleration_mps2"] = s.imu_linear_acceleration_mps2;
  d["right_foot"] = foot_dict(s.right_foot);
  d["left_foot"] = foot_dict(s.left_foot);
  return d;
}

pybind11::dict contact_counts_dict(const sim::ContactCounts& c) {
  py::dict d;
  d["manifolds"] = c.manifolds;
  d["foot_points"] = c.foot_points;
  d["other_robot_points"] = c.other_robot_points;
  d["self_points"] = c.self_points;
  d["environment_points"] = c.environment_points;
  return d;
}

const engine::EngineConfig& coman_engine_config() {
  static const engine::EngineConfig config = sim::engine_config(sim::coman_robot(), sim::coman_joint_signs(), sim::coman_leg_limits());
  return config;
}

pybind11::dict physics_dict(const sim::PhysicsSettings& p) {
  py::dict d;
  d["time_step_s"] = p.time_step_s;
  d["solver_iterations"] = p.solver_iterations;
  d["warmstarting_factor"] = p.warmstarting_factor;
  d["erp"] = p.erp;
  d["friction_erp"] = p.friction_erp;
  d["linear_slop_m"] = p.linear_slop_m;
  d["residual_threshold"] = p.residual_threshold;
  d["minimum_solver_batch_size"] = p.minimum_solver_batch_size;
  d["pyramid_friction"] = p.pyramid_friction;
  d["gravity_mps2"] = p.gravity_mps2;
  d["foot_friction"] = p.foot_friction;
  d["ground_friction"] = p.ground_friction;
  d["body_friction"] = p.body_friction;
  d["collision_margin_m"] = p.collision_margin_m;
  d["friction_anchor"] = p.friction_anchor;
  d["articulated_warmstarting_factor"] = p.articulated_warmstarting_factor;
  d["global_cfm"] = p.global_cfm;
  d["servo_rows_on_legs"] = p.servo_rows_on_legs;
  d["servo_rows_from_mass_matrix"] = p.servo_rows_from_mass_matrix;
  d["self_collision_below_knees_only"] = p.self_collision_below_knees_only;
  d["robot_ignores_floor_under_terrain"] = p.robot_ignores_floor_under_terrain;
  return d;
}

sim::WorldConfig make_config(const std::string& scenario, std::uint64_t seed, const std::string& model,
                             const std::string& physics_preset,
                             std::optional<double> dt, std::optional<int> iterations, double noise,
                             bool coman, bool fixed_base, std::optional<Eigen::Vector3d> base_position,
                             std::optional<double> gravity) {
  sim::WorldConfig c;
  c.scenario = scenario;
  c.seed = seed;
  c.model_path = model;
  c.physics = sim::physics_preset(physics_preset);  // explicit fields below override it
  if (dt) c.physics.time_step_s = *dt;
  if (iterations) c.physics.solver_iterations = *iterations;
  if (gravity) c.physics.gravity_mps2 = *gravity;
  c.observation_noise = noise;
  c.robot = coman ? &sim::coman_robot() : nullptr;
  c.fixed_base = fixed_base;
  if (base_position) c.base_position_m = *base_position;
  return c;
}

}  // namespace cpgwalk::bindings
