// sim::WalkController: the walk engine driving a World's COMAN, plus joint residuals. The
// controller holds a C++ reference to its World, so the Python World is kept alive as long
// as the controller (py::keep_alive); step() releases the GIL like World.step.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>

#include "bind.h"
#include "checks.h"
#include "convert.h"
#include "cpgwalk/sim/control/walk_controller.h"

namespace cpgwalk::bindings {

using sim::WalkController;
using sim::WalkControllerConfig;
using sim::World;

void bind_controller(py::module_& m) {
  py::class_<WalkController>(m, "WalkController",
                             "The walk engine driving COMAN in a World: sensors -> engine -> + residuals -> servos -> "
                             "physics. Not thread-safe: one thread per controller and world.")
      .def(py::init([](World& world, std::optional<int> steps_per_update, bool noisy, double cutoff_hz,
                       const std::optional<engine::EngineConfig>& ec) {
             WalkControllerConfig c;
             if (steps_per_update) {
               if (*steps_per_update < 1) {
                 throw py::value_error("physics_steps_per_update must be >= 1, got " +
                                       std::to_string(*steps_per_update));
               }
               c.physics_steps_per_update = *steps_per_update;
             }  // else derived from the world's time step
             c.noisy_sensors = noisy;
             if (!(cutoff_hz >= 0.0) || !std::isfinite(cutoff_hz)) {
               throw py::value_error("residual_cutoff_hz must be finite and >= 0 (0: unfiltered)");
             }
             c.residual_cutoff_hz = cutoff_hz;
             if (ec) c.engine = *ec;
             return std::make_unique<WalkController>(world, c);
           }),
           py::arg("world"), py::arg("physics_steps_per_update") = py::none(),
           py::arg("noisy_sensors") = WalkControllerConfig{}.noisy_sensors,
           py::arg("residual_cutoff_hz") = WalkControllerConfig{}.residual_cutoff_hz,
           py::arg("engine_config") = py::none(),
           py::keep_alive<1, 2>(),
           "A controller for a COMAN world (ValueError for a test model); resets the robot to the scenario start.")
      .def_property_readonly("engine", py::overload_cast<>(&WalkController::engine),
                             py::return_value_policy::reference_internal,
                             "The live WalkEngine: set_command, set_walking, parameters.")
      .def_property_readonly("world", py::overload_cast<>(&WalkController::world), py::return_value_policy::reference,
                             "The World this controller drives (the same Python object).")
      .def_property_readonly("physics_steps_per_update",
                             [](const WalkController& c) { return c.config().physics_steps_per_update; })
      .def_property_readonly("noisy_sensors", [](const WalkController& c) { return c.config().noisy_sensors; })
      .def_property_readonly("residual_cutoff_hz", [](const WalkController& c) { return c.config().residual_cutoff_hz; },
                             "low-pass cut-off of the joint residuals (Hz), 0: unfiltered")
      .def_property_readonly("update_period_s", &WalkController::update_period_s, "engine control period (s)")
      .def("reset", &WalkController::reset, py::arg("first_support") = engine::Foot::kRight,
           "Robot at the scenario start, standing; engine Idle; residuals zero; the first step stands on "
           "first_support.")
      .def("step", &WalkController::step, py::call_guard<py::gil_scoped_release>(),
           "One engine update, then physics_steps_per_update physics steps (GIL released). Returns the physics "
           "steps taken (fewer if the world diverged).")
      .def("set_joint_residuals",
           [](WalkController& c, const py::object& r) {
             c.set_joint_residuals(array_arg<kJointCount>(r, "joint_residuals_rad"));
           },
           py::arg("joint_residuals_rad"),
           "Offsets (23,) added to the engine's joint targets after IK (rad), through the low-pass filter.")
      .def_property_readonly("joint_residuals_rad", [](const WalkController& c) { return to_numpy(c.joint_residuals()); })
      .def_property_readonly("filtered_residuals_rad",
                             [](const WalkController& c) { return to_numpy(c.filtered_residuals()); },
                             "the residuals after the low-pass filter, as last added to the targets (23,)")
      .def_property_readonly("last_output", [](const WalkController& c) { return engine::EngineOutput(c.last_output()); },
                             "A copy of the engine's output of the last step.")
      .def_property_readonly("last_targets_rad", [](const WalkController& c) { return to_numpy(c.last_targets()); },
                             "targets last sent to the servos (engine + filtered residuals), (23,)")
      .def_property_readonly("last_sensors", [](const WalkController& c) { return sensors_dict(c.last_sensors()); },
                             "the readings the engine saw at the last step (noisy if noisy_sensors)")
      .def_property_readonly("plan_in_world", &WalkController::plan_in_world,
                             "The engine's plan frame in the world: the robot's start pose on the ground.")
      .def("plan_to_world",
           [](const WalkController& c, const py::object& p) { return c.plan_to_world(vector_arg(p, 2, "point_m")); },
           py::arg("point_m"), "A plan-frame point (2,) in world coordinates (m).");
}

}  // namespace cpgwalk::bindings
