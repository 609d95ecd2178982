// The walk engine's vocabulary: the walking command and its limits, body velocities, the
// state machine's enums, ground-plane poses, and the parameter table with get/set by name.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "bind.h"
#include "checks.h"
#include "convert.h"
#include "cpgwalk/engine/footstep_planner.h"
#include "cpgwalk/engine/velocity_command.h"
#include "cpgwalk/engine/walk_command.h"
#include "cpgwalk/engine/walk_parameters.h"
#include "cpgwalk/engine/walk_state_machine.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::engine;

namespace {

std::string command_repr(const WalkCommand& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "WalkCommand(step_length_m=%g, step_width_m=%g, step_height_m=%g, rotation_rad=%g, duration_s=%g)",
                c.step_length_m, c.step_width_m, c.step_height_m, c.rotation_rad, c.duration_s);
  return buf;
}

std::string pose_repr(const Pose2& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "Pose2(x_m=%g, y_m=%g, yaw_rad=%g)", p.x_m, p.y_m, p.yaw_rad);
  return buf;
}

py::dict param_dict(const ParamInfo& p) {
  py::dict d;
  d["name"] = std::string(p.name);
  d["unit"] = std::string(p.unit);
  d["default"] = p.default_value;
  d["lower"] = p.lower;
  d["upper"] = p.upper;
  d["doc"] = std::string(p.doc);
  return d;
}

py::dict parameters_dict(const WalkParameters& w) {
  py::dict d;
  for (std::size_t i = 0; i < kParamCount; ++i) d[py::str(std::string(param_table()[i].name))] = w.values()[i];
  return d;
}

bool is_param_name(const std::string& name) {
  for (const ParamInfo& p : param_table()) {
    if (p.name == name) return true;
  }
  return false;
}

void bind_command(py::module_& m) {
  const WalkCommand d;
  py::class_<WalkCommand>(m, "WalkCommand",
                          "One stride W = [w_x, w_y, w_z, w_theta, w_t] in the frame of the support foot.")
      .def(py::init([](double length, double width, double height, double rotation, double duration) {
             return WalkCommand{length, width, height, rotation, duration};
           }),
           py::arg("step_length_m") = d.step_length_m, py::arg("step_width_m") = d.step_width_m,
           py::arg("step_height_m") = d.step_height_m, py::arg("rotation_rad") = d.rotation_rad,
           py::arg("duration_s") = d.duration_s)
      .def_readwrite("step_length_m", &WalkCommand::step_length_m, "w_x: forward (+) per step (m)")
      .def_readwrite("step_width_m", &WalkCommand::step_width_m, "w_y: left (+), taken every second step (m)")
      .def_readwrite("step_height_m", &WalkCommand::step_height_m, "w_z: swing-foot apex (m)")
      .def_readwrite("rotation_rad", &WalkCommand::rotation_rad, "w_theta: counter-clockwise (+), every second step (rad)")
      .def_readwrite("duration_s", &WalkCommand::duration_s, "w_t: one step, single plus double support (s)")
      .def("velocity",
           [](const WalkCommand& c) {
             const BodyVelocity v = velocity_of_command(c);
             py::dict out;
             out["vx_mps"] = v.vx_mps;
             out["vy_mps"] = v.vy_mps;
             out["vtheta_rad_s"] = v.vtheta_rad_s;
             return out;
           },
           "The steady body velocity this command walks at: dict vx_mps, vy_mps, vtheta_rad_s.")
      .def("__repr__", &command_repr);

  // COMAN's limits (its robot file's [engine.command_limits]) are the default everywhere here.
  const CommandLimits& coman = coman_engine_config().robot.command_limits;
  py::class_<CommandLimits>(m, "CommandLimits", "Inclusive bounds of every command component (COMAN's by default).")
      .def(py::init([coman] { return coman; }))
      .def_readwrite("lower", &CommandLimits::lower)
      .def_readwrite("upper", &CommandLimits::upper)
      .def("__repr__", [](const CommandLimits& l) {
        return "CommandLimits(lower=" + command_repr(l.lower) + ", upper=" + command_repr(l.upper) + ")";
      });

  m.def("command_from_velocity", &command_from_velocity, py::arg("vx_mps"), py::arg("vy_mps"),
        py::arg("vtheta_rad_s"), py::arg("duration_s") = d.duration_s, py::arg("step_height_m") = d.step_height_m,
        "The per-step command walking at (vx, vy, vtheta): step_length = vx T, step_width = vy 2T, "
        "rotation = vtheta 2T (width and rotation are taken every second step). Not clamped.");
  m.def("velocity_limits",
        [](const CommandLimits& l, double duration_s) {
          const VelocityLimits v = velocity_limits(l, duration_s);
          py::dict out;
          out["vx_mps"] = py::make_tuple(v.vx_mps.lower, v.vx_mps.upper);
          out["vy_mps"] = py::make_tuple(v.vy_mps.lower, v.vy_mps.upper);
          out["vtheta_rad_s"] = py::make_tuple(v.vtheta_rad_s.lower, v.vtheta_rad_s.upper);
          return out;
        },
        py::arg("limits") = coman, py::arg("duration_s") = d.duration_s,
        "Body velocities the command limits allow at a step duration: dict of (lower, upper).");
  m.def("command_limit_violation",
        [](const WalkCommand& c, const CommandLimits& l) -> std::optional<std::string> {
          std::string s = command_limit_violation(c, l);
          if (s.empty()) return std::nullopt;
          return s;
        },
        py::arg("command"), py::arg("limits") = coman,
        "None if the command lies within the limits, else a message naming the first component out of range.");
}

void bind_enums(py::module_& m) {
  py::enum_<WalkState>(m, "WalkState", "The five states of the walking state machine.")
      .value("IDLE", WalkState::kIdle)
      .value("INIT_SINGLE_SUPPORT", WalkState::kInitSingleSupport)
      .value("SINGLE_SUPPORT", WalkState::kSingleSupport)
      .value("INIT_DOUBLE_SUPPORT", WalkState::kInitDoubleSupport)
      .value("DOUBLE_SUPPORT", WalkState::kDoubleSupport)
      .def_property_readonly("label", [](WalkState s) { return std::string(to_string(s)); },
                             "The state's name as the paper writes it.");
  py::enum_<Foot>(m, "Foot").value("RIGHT", Foot::kRight).value("LEFT", Foot::kLeft);
}

void bind_pose(py::module_& m) {
  py::class_<Pose2>(m, "Pose2", "A pose on the ground plane: position (m) and heading (rad, counter-clockwise).")
      .def(py::init([](double x, double y, double yaw) {
             return Pose2{finite_arg(x, "x_m"), finite_arg(y, "y_m"), finite_arg(yaw, "yaw_rad")};
           }),
           py::arg("x_m") = 0.0, py::arg("y_m") = 0.0, py::arg("yaw_rad") = 0.0)
      .def_readwrite("x_m", &Pose2::x_m)
      .def_readwrite("y_m", &Pose2::y_m)
      .def_readwrite("yaw_rad", &Pose2::yaw_rad)
      .def("compose", &Pose2::compose, py::arg("other"), "self * other: `other` given in this frame, in the parent frame.")
      .def("inverse", &Pose2::inverse)
      .def("position", &Pose2::position, "(x, y) in metres")
      .def("transform", [](const Pose2& p, const py::object& xy) { return p.transform(vector_arg(xy, 2, "point_m")); },
           py::arg("point_m"), "A point (2,) of this frame in the parent frame.")
      .def("rotate", [](const Pose2& p, const py::object& v) { return p.rotate(vector_arg(v, 2, "vector")); },
           py::arg("vector"), "A vector (2,) of this frame rotated into the parent frame.")
      .def("__repr__", &pose_repr);
  m.def("midpoint", &midpoint, py::arg("a"), py::arg("b"), "The pose halfway between two feet.");
  m.def("plan_footstep", &plan_footstep, py::arg("support"), py::arg("support_foot"), py::arg("command"),
        py::arg("foot_separation_m"), "Where the swing foot lands (plan frame), from the support foot and the command.");
}

void bind_parameters(py::module_& m) {
  // COMAN's table: the engine's shared rows with robots/coman.toml's [engine] rows.
  py::list table, names;
  for (const ParamInfo& p : *coman_engine_config().robot.params) {
    table.append(param_dict(p));
    names.append(std::string(p.name));
  }
  m.attr("PARAMETERS") = table;
  m.attr("PARAMETER_NAMES") = names;

  // Every error from C++ (unknown name, out of bounds, NaN) is std::invalid_argument,
  // which pybind11 turns into ValueError with the message naming the parameter.
  py::class_<WalkParameters>(m, "WalkParameters",
                             "A full set of walk-engine parameters (see PARAMETERS), starting at COMAN's defaults.")
      .def(py::init([](const std::optional<py::dict>& values) {
             WalkParameters w(coman_engine_config().robot.params);
             if (values) {
               for (auto item : *values) {
                 const std::string name = py::cast<std::string>(item.first);
                 w.set(WalkParameters::from_name(name), real_arg(item.second, name.c_str()));
               }
             }
             return w;
           }),
           py::arg("values") = py::none(), "Defaults, overridden by a dict name -> value (checked like set).")
      .def("get", [](const WalkParameters& w, const std::string& name) { return w[WalkParameters::from_name(name)]; },
           py::arg("name"))
      .def("set",
           [](WalkParameters& w, const std::string& name, const py::object& v) {
             w.set(WalkParameters::from_name(name), real_arg(v, name.c_str()));
           },
           py::arg("name"), py::arg("value"), "Raises ValueError naming the parameter if out of bounds or not finite.")
      .def("set_clamped",
           [](WalkParameters& w, const std::string& name, const py::object& v) {
             w.set_clamped(WalkParameters::from_name(name), real_arg(v, name.c_str()));  // NaN raises in C++
           },
           py::arg("name"), py::arg("value"), "Clamps into the bounds instead (NaN still raises).")
      .def("__getitem__", [](const WalkParameters& w, const std::string& name) { return w[WalkParameters::from_name(name)]; })
      .def("__setitem__", [](WalkParameters& w, const std::string& name, const py::object& v) {
        w.set(WalkParameters::from_name(name), real_arg(v, name.c_str()));
      })
      .def("__contains__", [](const WalkParameters&, const std::string& name) { return is_param_name(name); })
      .def("__len__", [](const WalkParameters&) { return kParamCount; })
      .def("__iter__", [](const WalkParameters&) {
        py::list out;  // built per call: a captured Python object would outlive the interpreter
        for (const ParamInfo& p : param_table()) out.append(std::string(p.name));
        return py::iter(out);
      })
      .def("to_dict", &parameters_dict, "name -> value, in table order")
      .def_property_readonly("values", [](const WalkParameters& w) { return to_numpy(w.values()); },
                             "All values (numpy, table order)")
      .def("__repr__", [](const WalkParameters& w) {
        return "WalkParameters(" + std::string(py::str(parameters_dict(w))) + ")";
      });
}

}  // namespace

void bind_engine_types(py::module_& m) {
  bind_command(m);
  bind_enums(m);
  bind_pose(m);
  bind_parameters(m);
}

}  // namespace cpgwalk::bindings
