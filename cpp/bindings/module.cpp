// The pybind11 module cpgwalk._core: thin wrappers that check shapes, dtypes and ranges,
// release the GIL while stepping, and return numpy arrays. Logic stays in C++; each
// bind_*.cpp binds one part (see bind.h).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind.h"
#include "convert.h"
#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/control/walk_controller.h"
#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/model/package_urdf.h"
#include "cpgwalk/sim/model/robot_file.h"
#include "cpgwalk/sim/model/robot_lookup.h"
#include "cpgwalk/sim/terrain/scenario.h"
#include "cpgwalk/sim/world/world.h"

namespace py = pybind11;
using namespace cpgwalk;
using namespace cpgwalk::sim;

PYBIND11_MODULE(_core, m) {
  m.doc() = "cpgwalk core: the CPG-ZMP walk engine and the Bullet simulator (double precision)";
  py::register_exception<ModelError>(m, "ModelError", PyExc_ValueError);
  py::register_exception<RobotFileError>(m, "RobotFileError", PyExc_ValueError);

  std::vector<std::string> names(kJointNames.begin(), kJointNames.end());
  m.attr("JOINT_NAMES") = names;
  m.attr("SCENARIOS") = scenario_names();
  py::list registry;
  for (const ScenarioInfo& info : scenario_registry()) {
    py::dict d;
    d["letter"] = info.letter;
    d["name"] = info.name;
    d["gym_name"] = info.gym_name;
    d["doc"] = info.doc;
    registry.append(d);
  }
  m.attr("SCENARIO_REGISTRY") = registry;
  const PhysicsSettings defaults;
  m.attr("DEFAULT_TIME_STEP_S") = defaults.time_step_s;
  m.attr("DEFAULT_SOLVER_ITERATIONS") = defaults.solver_iterations;
  m.attr("MAX_TIME_STEP_S") = kMaxTimeStep_s;
  m.attr("ENGINE_UPDATE_PERIOD_S") = engine::kUpdatePeriod_s;
  m.attr("PHYSICS_PRESETS") = physics_preset_names();
  m.attr("DEFAULT_PHYSICS_PRESET") = kDefaultPhysicsPreset;
  m.def("physics_settings", [](const std::string& preset) { return bindings::physics_dict(physics_preset(preset)); },
        py::arg("preset") = kDefaultPhysicsPreset,
        "Every field of a physics preset (PHYSICS_PRESETS) as a dict; ValueError for an unknown name.");
  m.def("physics_steps_per_update", &physics_steps_per_update, py::arg("time_step_s"),
        "Physics steps per walk-engine update at this physics step: round(ENGINE_UPDATE_PERIOD_S / time_step_s), "
        "at least 1; ValueError for a time step outside (0, MAX_TIME_STEP_S].");
  m.def("find_robot_file", &find_robot_file, py::arg("name"), py::arg("directories"),
        "The robot file <name>.toml in the first of the directories holding one; ValueError naming the "
        "robot, the known robots and the directories otherwise.");
  m.def("known_robots", &known_robots, py::arg("directories"),
        "Every robot name (<name>.toml) in the directories, sorted.");
  m.def("resolve_robot_file", &resolve_robot_file, py::arg("name_or_path"), py::arg("directories"),
        "The robot file of a --robot value: a robot .toml path as it is, a name through find_robot_file; "
        "ValueError naming the value (and for a name the known robots) if there is none.");
  m.def("robot_info",
        [](const std::string& path) {
          const RobotSpec s = load_robot_file(path);
          py::dict d;
          d["file"] = path;
          d["name"] = s.name;
          d["gym_name"] = s.gym_name;
          // A package's URDF is found by Python through the package itself (cpgwalk.robots),
          // so that a robot file is read without the package installed.
          d["urdf_path"] = s.urdf_package.name.empty() ? py::object(py::str(s.resolved_urdf_path())) : py::object(py::none());
          d["urdf_package"] = s.urdf_package.name;
          d["urdf_model"] = s.urdf_model;
          d["urdf_python_module"] = s.urdf_package.python_module;
          d["urdf_python_getter"] = s.urdf_package.python_getter;
          d["urdf_install_command"] = s.urdf_package.name.empty() ? "" : package_install_command(s.urdf_package);
          d["num_joints"] = s.joints.size();
          return d;
        },
        py::arg("path"),
        "What Python needs of a robot file (name, gym_name, urdf_path: the URDF resolved against the file's "
        "folder, or None when [urdf] names a package; urdf_package, urdf_model, urdf_python_module, "
        "urdf_python_getter, urdf_install_command: that package, its model, how Python finds it and the pip "
        "command that installs it, else ''; "
        "num_joints), read and checked; RobotFileError (a ValueError) naming the file, line and field if it "
        "does not validate.");
  m.attr("NOMINAL_POSE_RAD") = Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(
      standing_pose_rad(coman_robot(), coman_joint_signs(), coman_leg_limits()).data(), kJointCount));

  bindings::bind_world(m);
  bindings::bind_engine_types(m);
  bindings::bind_pfs(m);
  bindings::bind_kinematics(m);
  bindings::bind_walk_engine(m);
  bindings::bind_controller(m);
  bindings::bind_env(m);
  bindings::bind_scene(m);
  bindings::bind_rollout(m);
  bindings::bind_bench(m);
}
