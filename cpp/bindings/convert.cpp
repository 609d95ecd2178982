#include "convert.h"

#include <pybind11/eigen.h>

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
  c.coman = coman;
  c.fixed_base = fixed_base;
  if (base_position) c.base_position_m = *base_position;
  return c;
}

}  // namespace cpgwalk::bindings
