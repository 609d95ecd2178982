// World: one simulated scenario with COMAN (or a test model). Checks shapes, dtypes and
// ranges of every joint-space input; releases the GIL while stepping.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind.h"
#include "checks.h"
#include "convert.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::sim;

void bind_world(py::module_& m) {
  py::class_<World>(m, "World", "One simulated world: COMAN (or a test model) in a scenario.")
      .def(py::init([](const std::string& scenario, std::uint64_t seed, const std::string& model_path,
                       const std::string& physics_preset, std::optional<double> time_step_s, std::optional<int> solver_iterations,
                       double observation_noise, bool coman, bool fixed_base,
                       std::optional<Eigen::Vector3d> base_position, std::optional<double> gravity) {
             return std::make_unique<World>(make_config(scenario, seed, model_path, physics_preset, time_step_s,
                                                        solver_iterations, observation_noise, coman,
                                                        fixed_base, base_position, gravity));
           }),
           py::arg("scenario") = "a", py::arg("seed") = 0, py::kw_only(), py::arg("model_path"),
           py::arg("physics_preset") = kDefaultPhysicsPreset, py::arg("time_step_s") = py::none(), py::arg("solver_iterations") = py::none(),
           py::arg("observation_noise") = 0.0, py::arg("coman") = true,
           py::arg("fixed_base") = false, py::arg("base_position") = py::none(),
           py::arg("gravity_mps2") = py::none())
      .def_property_readonly("scenario", [](const World& w) { return scenario_letter(w.scenario().id()); })
      .def_property_readonly("seed", [](const World& w) { return w.config().seed; })
      .def_property_readonly("time_s", &World::time_s)
      .def_property_readonly("time_step_s", &World::time_step_s)
      .def_property_readonly("solver_iterations", [](const World& w) { return w.config().physics.solver_iterations; })
      .def_property_readonly("step_count", &World::step_count)
      .def_property_readonly("diverged", &World::diverged)
      .def_property_readonly("num_joints", [](const World& w) { return w.robot().num_joints(); })
      .def_property_readonly("joint_names", [](const World& w) { return w.robot().joint_names(); })
      .def_property_readonly("lower_limits", [](const World& w) { return w.robot().lower_limits(); })
      .def_property_readonly("upper_limits", [](const World& w) { return w.robot().upper_limits(); })
      .def_property_readonly("urdf_effort_limits", [](const World& w) { return w.robot().effort_limits_urdf(); })
      .def_property_readonly("total_mass_kg", [](const World& w) { return w.robot().model().total_mass_kg(); })
      .def_property_readonly("body_masses_kg", [](const World& w) {
        py::dict d;
        for (const auto& b : w.robot().model().bodies) d[py::str(b.name)] = b.mass_kg;
        return d;
      })
      .def("step", &World::step, py::arg("n") = 1, py::call_guard<py::gil_scoped_release>(),
           "Advances n physics steps (GIL released); returns the steps taken.")
      .def("reset", &World::reset_robot, "Robot back to the start pose; clock to zero.")
      .def("set_joint_targets",
           [](World& w, const py::object& q, const py::object& qd) {
             const int n = w.robot().num_joints();
             const Eigen::VectorXd target = vector_arg(q, n, "targets");
             const Eigen::VectorXd vel = qd.is_none() ? Eigen::VectorXd::Zero(n)
                                                      : vector_arg(qd, n, "velocity_targets");
             w.robot().set_targets(target, vel);
           },
           py::arg("targets"), py::arg("velocity_targets") = py::none(),
           "Joint position targets (rad), clamped to the limits; optional velocity targets (rad/s).")
      .def("set_joint_gains",
           [](World& w, const py::object& kp, const py::object& kd) {
             const int n = w.robot().num_joints();
             const Eigen::VectorXd p = vector_arg(kp, n, "kp"), d = vector_arg(kd, n, "kd");
             check_range(p, 0.0, 1e5, "kp (N m/rad)");
             check_range(d, 0.0, 1e4, "kd (N m s/rad)");
             w.robot().set_gains(p, d);
           },
           py::arg("kp"), py::arg("kd"),
           "Stable-PD servo gains: stiffness kp in [0, 1e5] N m/rad, damping kd in [0, 1e4] N m s/rad.")
      .def("set_effort_limits",
           [](World& w, const py::object& effort) {
             const Eigen::VectorXd e = vector_arg(effort, w.robot().num_joints(), "effort_limits");
             check_range(e, 0.0, 1000.0, "effort_limits (N m)");
             w.robot().set_effort_limits(e);
           },
           py::arg("effort_limits"))
      .def_property_readonly("joint_positions", [](const World& w) { return w.robot().joint_positions(); })
      .def_property_readonly("joint_velocities", [](const World& w) { return w.robot().joint_velocities(); })
      .def_property_readonly("joint_torques", [](const World& w) { return w.robot().joint_torques(); })
      .def_property_readonly("joint_targets", [](const World& w) { return w.robot().target_positions(); })
      .def("push",
           [](World& w, const py::object& force, double duration_s, const py::object& point) {
             const Eigen::Vector3d f = vector_arg(force, 3, "force_world_n");
             const Eigen::Vector3d p = point.is_none() ? Eigen::Vector3d::Zero()
                                                       : Eigen::Vector3d(vector_arg(point, 3, "point_in_torso_m"));
             w.push(f, duration_s, p);
           },
           py::arg("force_world_n"), py::arg("duration_s"), py::arg("point_in_torso_m") = py::none(),
           "A force (N, world frame) on the torso for duration_s, re-applied every physics step.")
      .def_property_readonly("push_active", &World::push_active)
      .def("sensors", [](World& w, bool noisy) { return sensors_dict(w.sensors(noisy)); },
           py::arg("noisy") = false,
           "Every sensor; with noisy=True, multiplicative noise U[1-n, 1+n] from the world's RNG.")
      .def("base_state",
           [](const World& w) {
             const BaseState b = w.base_state();
             py::dict d;
             d["position_m"] = b.position_m;
             d["orientation_xyzw"] = quat_xyzw(b.orientation);
             d["linear_velocity_mps"] = b.linear_velocity_mps;
             d["angular_velocity_rad_s"] = b.angular_velocity_rad_s;
             return d;
           },
           "Ground truth of the base frame (world), for rewards and tests.")
      .def("com_position", [](const World& w) { return w.robot().com_position(); })
      .def("linear_momentum", [](const World& w) { return w.robot().linear_momentum(); })
      .def("touching_water", &World::touching_water)
      .def("non_foot_contact", &World::non_foot_contact)
      .def("contact_counts", [](const World& w) { return bindings::contact_counts_dict(w.contact_counts()); },
           "The contact points of the last step's manifolds by kind (foot, other robot body, self, "
           "environment): each point is three rows of Bullet's solver. A diagnostic for physics studies.")
      .def("terrain_height", &World::terrain_height, py::arg("x"), py::arg("y"))
      .def("support_pose",
           [](const World& w) { return Eigen::Matrix4d(w.scenario().support_pose().matrix()); })
      .def("objective_regions", [](const World& w) {
        std::vector<std::tuple<double, double, double, double>> out;
        for (const Rect& r : w.scenario().objective_regions()) {
          out.emplace_back(r.x_min, r.x_max, r.y_min, r.y_max);
        }
        return out;
      }, "Rectangles (x_min, x_max, y_min, y_max) in metres where objectives may be placed.");

}

}  // namespace cpgwalk::bindings
