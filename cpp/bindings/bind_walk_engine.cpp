// WalkEngine, what it outputs each control step, and the step plan whose oscillators can be
// replayed or plotted. Outputs and plans are returned as copies: a list of outputs collected
// in Python keeps its values after later updates.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "bind.h"
#include "checks.h"
#include "convert.h"
#include "cpgwalk/engine/velocity_command.h"
#include "cpgwalk/engine/walk_engine.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::engine;

namespace {

// Torso rates beyond a MEMS gyro's usual full scale (2000 deg/s) are not a reading.
constexpr double kMaxRate = 35.0;

void bind_config(py::module_& m) {
  py::class_<EngineConfig>(m, "EngineConfig", "Fixed facts about the robot (COMAN's) and the engine's numerics.")
      .def(py::init([] { return coman_engine_config(); }))
      .def_property(
          "com_above_waist_m", [](const EngineConfig& c) { return c.robot.com_above_waist_m; },
          [](EngineConfig& c, double v) { c.robot.com_above_waist_m = v; },
          "whole-body COM above the waist origin when standing (m), from the robot file")
      .def_readwrite("gravity_mps2", &EngineConfig::gravity_mps2)
      .def_readwrite("com_harmonics", &EngineConfig::com_harmonics, "N of the COM oscillators")
      .def_readwrite("fit_samples", &EngineConfig::fit_samples, "ZMP reference samples per step")
      .def_readwrite("idle_com_rate_per_s", &EngineConfig::idle_com_rate_per_s)
      .def_readwrite("command_filter_gain", &EngineConfig::command_filter_gain, "first-order lag, per step")
      .def_property(
          "limits", [](const EngineConfig& c) { return c.robot.command_limits; },
          [](EngineConfig& c, const CommandLimits& l) { c.robot.command_limits = l; },
          "the robot's command limits, from its robot file");
}

void bind_output(py::module_& m) {
  py::class_<FootReference>(m, "FootReference", "A sole reference: pose on the ground (plan frame) and height.")
      .def_readonly("pose", &FootReference::pose)
      .def_readonly("z_m", &FootReference::z_m, "sole height above the ground plane (m)");

  py::class_<StabilizerOutput>(m, "StabilizerOutput")
      .def_readonly("pitch_correction_rad", &StabilizerOutput::pitch_correction_rad)
      .def_readonly("roll_correction_rad", &StabilizerOutput::roll_correction_rad)
      .def_property_readonly("joint_offsets_rad", [](const StabilizerOutput& s) { return to_numpy(s.joint_offsets_rad); },
                             "added to the joint targets (23,), JOINT_NAMES order");

  py::class_<EngineOutput>(m, "EngineOutput", "What the engine produced in one control step.")
      .def_property_readonly("joint_targets_rad", [](const EngineOutput& o) { return to_numpy(o.joint_targets_rad); },
                             "(23,), JOINT_NAMES order")
      .def_readonly("state", &EngineOutput::state)
      .def_readonly("support_foot", &EngineOutput::support_foot)
      .def_readonly("phase", &EngineOutput::phase, "progress through the step, [0, 1)")
      .def_readonly("step_time_s", &EngineOutput::step_time_s, "time since the step began (s)")
      .def_readonly("steps", &EngineOutput::steps, "steps started since reset")
      .def_readonly("step_started", &EngineOutput::step_started, "this update latched a new command")
      .def_readonly("early_touchdown", &EngineOutput::early_touchdown)
      .def_readonly("com_m", &EngineOutput::com_m, "COM reference (2,), plan frame (m)")
      .def_readonly("com_velocity_mps", &EngineOutput::com_velocity_mps, "(2,), plan frame (m/s)")
      .def_readonly("zmp_m", &EngineOutput::zmp_m, "LIPM ZMP of the COM oscillators (2,), plan frame (m)")
      .def_readonly("waist_height_m", &EngineOutput::waist_height_m)
      .def_readonly("waist_yaw_rad", &EngineOutput::waist_yaw_rad)
      .def_readonly("right_foot", &EngineOutput::right_foot)
      .def_readonly("left_foot", &EngineOutput::left_foot)
      .def_readonly("stabilizer", &EngineOutput::stabilizer)
      .def_readonly("ik_ok", &EngineOutput::ik_ok, "both legs solved this update")
      .def_readonly("ik_failures", &EngineOutput::ik_failures, "updates with an unsolvable leg since reset")
      .def_readonly("last_ik_failure", &EngineOutput::last_ik_failure);
}

void bind_plan(py::module_& m) {
  py::class_<StepPlan>(m, "StepPlan",
                       "The trajectories of one step. COM/ZMP oscillators: support-foot frame, t in [0, duration_s]; "
                       "swing and arm oscillators: support-foot frame, tau = t - single_support_begin_s.")
      .def_readonly("support_foot", &StepPlan::support_foot)
      .def_readonly("support", &StepPlan::support, "support foot pose, plan frame")
      .def_readonly("swing_start", &StepPlan::swing_start, "swing foot at lift-off, plan frame")
      .def_readonly("swing_target", &StepPlan::swing_target, "planned footstep, plan frame")
      .def_readonly("command", &StepPlan::command, "the filtered command latched by this step")
      .def_readonly("duration_s", &StepPlan::duration_s)
      .def_readonly("single_support_begin_s", &StepPlan::single_support_begin_s)
      .def_readonly("single_support_end_s", &StepPlan::single_support_end_s)
      .def_readonly("omega0_rad_s", &StepPlan::omega0_rad_s)
      .def_readonly("com_x", &StepPlan::com_x)
      .def_readonly("com_y", &StepPlan::com_y)
      .def_readonly("zmp_x", &StepPlan::zmp_x)
      .def_readonly("zmp_y", &StepPlan::zmp_y)
      .def_readonly("swing_x", &StepPlan::swing_x)
      .def_readonly("swing_y", &StepPlan::swing_y)
      .def_readonly("swing_z", &StepPlan::swing_z)
      .def_readonly("swing_yaw", &StepPlan::swing_yaw)
      .def_readonly("arm", &StepPlan::arm, "shoulder pitch of the swing side (rad); the other side mirrors it")
      .def_readonly("waist_yaw_start_rad", &StepPlan::waist_yaw_start_rad)
      .def_readonly("waist_yaw_end_rad", &StepPlan::waist_yaw_end_rad)
      .def_readonly("fit_rms_zmp_error_m", &StepPlan::fit_rms_zmp_error_m)
      .def_readonly("fit_boundary_error_m", &StepPlan::fit_boundary_error_m)
      .def_readonly("fit_iterations", &StepPlan::fit_iterations, "LM iterations of both COM fits");
}

void bind_engine(py::module_& m) {
  py::class_<WalkEngine>(m, "WalkEngine",
                         "The CPG-ZMP walk engine: reads attitude and foot forces, writes joint targets. "
                         "Not thread-safe: use one engine per thread.")
      .def(py::init([](const std::optional<EngineConfig>& c) { return WalkEngine(c ? *c : coman_engine_config()); }),
           py::arg("config") = py::none(), "COMAN's engine unless a config is given.")
      .def("set_command",
           [](WalkEngine& e, const WalkCommand& c) {
             // The C++ filter clamps (the learning env's steering relies on it); a caller
             // asking for more than the limits is told, as cpgwalk-gait tells its user.
             const std::string why = command_limit_violation(c, e.config().robot.command_limits);
             if (!why.empty()) throw py::value_error("command: " + why + " (the engine's CommandLimits)");
             e.set_command(c);
           },
           py::arg("command"),
           "Target command; filtered and latched at each step start. ValueError if a component is not finite "
           "or outside config.limits.")
      .def_property_readonly("command_target", &WalkEngine::command_target)
      .def_property_readonly("command_filtered", &WalkEngine::command_filtered)
      .def("set_walking", &WalkEngine::set_walking, py::arg("walking"),
           "Keep stepping (True), or return to Idle at the end of the current step (False).")
      .def_property_readonly("walking", &WalkEngine::walking)
      .def_property_readonly("parameters", py::overload_cast<>(&WalkEngine::parameters),
                             py::return_value_policy::reference_internal,
                             "The live parameter set: engine.parameters['com_height'] = 0.5 takes effect at once.")
      .def_property_readonly("config", &WalkEngine::config)
      .def("reset", &WalkEngine::reset, py::arg("first_support") = Foot::kRight,
           "Idle, feet side by side at the plan-frame origin, command filter at zero; the first step stands on "
           "first_support.")
      .def("update",
           [](WalkEngine& e, double dt, double roll, double pitch, double roll_rate, double pitch_rate,
              double right_force, double left_force) {
             EngineInput in;
             in.dt_s = dt;  // the engine checks dt in (0, kMaxUpdatePeriod_s] itself
             in.attitude = {range_arg(roll, -kMaxAttitude_rad, kMaxAttitude_rad, "roll_rad", "rad"),
                            range_arg(pitch, -kMaxAttitude_rad, kMaxAttitude_rad, "pitch_rad", "rad"),
                            range_arg(roll_rate, -kMaxRate, kMaxRate, "roll_rate_rad_s", "rad/s"),
                            range_arg(pitch_rate, -kMaxRate, kMaxRate, "pitch_rate_rad_s", "rad/s")};
             in.right_foot_force_n = finite_arg(right_force, "right_force_n");
             in.left_foot_force_n = finite_arg(left_force, "left_force_n");
             return EngineOutput(e.update(in));
           },
           py::arg("dt_s"), py::arg("roll_rad") = 0.0, py::arg("pitch_rad") = 0.0, py::arg("roll_rate_rad_s") = 0.0,
           py::arg("pitch_rate_rad_s") = 0.0, py::arg("right_force_n") = 0.0, py::arg("left_force_n") = 0.0,
           "One control step of dt_s in (0, 0.05] s: torso roll/pitch in [-pi, pi] rad and rates in [-35, 35] "
           "rad/s, normal force on each sole (N). "
           "Returns a copy of the EngineOutput.")
      .def_property_readonly("output", [](const WalkEngine& e) { return EngineOutput(e.output()); })
      .def_property_readonly("step_plan",
                             [](const WalkEngine& e) -> std::optional<StepPlan> {
                               // A plan with no duration is the placeholder before the first step.
                               if (e.step_plan().duration_s <= 0.0) return std::nullopt;
                               return e.step_plan();
                             },
                             "A copy of the plan of the step in progress (or last taken); None before the first step.")
      .def_property_readonly("state", [](const WalkEngine& e) { return e.state_machine().state(); })
      .def_property_readonly("support_foot", [](const WalkEngine& e) { return e.state_machine().support_foot(); })
      .def_property_readonly("time_in_state_s", [](const WalkEngine& e) { return e.state_machine().time_in_state_s(); })
      .def_property_readonly("state_duration_s", [](const WalkEngine& e) { return e.state_machine().state_duration_s(); })
      .def_static("standing_pose",
                  [](const std::optional<WalkParameters>& p) {
                    const EngineConfig& c = coman_engine_config();
                    return to_numpy(p ? WalkEngine::standing_pose(c, *p) : WalkEngine::standing_pose(c));
                  },
                  py::arg("parameters") = py::none(),
                  "Joint targets (23,) of the standing pose; ValueError if the parameters make it unreachable.");
  m.def("upper_body_pose", [] { return to_numpy(coman_engine_config().robot.upper_body_pose); },
        "Waist, arm and elbow angles of COMAN's standing pose (23,), legs zero (robots/coman.toml).");
}

}  // namespace

void bind_walk_engine(py::module_& m) {
  bind_config(m);
  bind_output(m);
  bind_plan(m);
  bind_engine(m);
}

}  // namespace cpgwalk::bindings
