// COMAN's leg inverse and forward kinematics: sole poses as numpy 4x4 homogeneous
// transforms in the Waist frame, joint angles as numpy (6,) in IK order.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind.h"
#include "checks.h"
#include "convert.h"
#include "cpgwalk/engine/leg_kinematics.h"
#include "cpgwalk/engine/walk_state_machine.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::engine;

namespace {

int side_of(Foot f) { return f == Foot::kLeft ? 1 : -1; }

py::dict geometry_dict(const LegGeometry& g) {
  py::dict d;
  d["hip_centre_x_m"] = g.hip_centre_x_m;
  d["hip_centre_z_m"] = g.hip_centre_z_m;
  d["hip_pitch_offset_y_m"] = g.hip_pitch_offset_y_m;
  d["hip_roll_offset_y_m"] = g.hip_roll_offset_y_m;
  d["thigh_upper_m"] = g.thigh_upper_m;
  d["thigh_lower_m"] = g.thigh_lower_m;
  d["shank_m"] = g.shank_m;
  d["ankle_to_sole_m"] = g.ankle_to_sole_m;
  d["ankle_order"] = g.ankle_order == AnkleOrder::kRollPitch ? "roll_pitch" : "pitch_roll";
  return d;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  m.attr("LEG_JOINT_ORDER") = py::make_tuple("HipSag", "HipLat", "HipYaw", "KneeSag", "AnkLat", "AnkSag");
  // COMAN's, from its robot file: leg_ik and leg_fk below work on COMAN's legs.
  const LegGeometry& coman = coman_engine_config().robot.legs;
  const LegLimitsPair& coman_limits = coman_engine_config().robot.leg_limits;
  m.attr("LEG_GEOMETRY") = geometry_dict(coman);

  py::class_<IkResult>(m, "IkResult", "Result of leg_ik: ok, angles_rad (6,) in LEG_JOINT_ORDER, failure.")
      .def_readonly("ok", &IkResult::ok)
      .def_property_readonly("angles_rad", [](const IkResult& r) { return to_numpy(r.angles); },
                             "joint angles (rad), LEG_JOINT_ORDER; zeros unless ok")
      .def_readonly("failure", &IkResult::failure, "why not, when not ok (e.g. 'out of reach: ...')")
      .def("__bool__", [](const IkResult& r) { return r.ok; })
      .def("__repr__", [](const IkResult& r) {
        return r.ok ? std::string("IkResult(ok=True)") : "IkResult(ok=False, failure='" + r.failure + "')";
      });

  m.def("leg_ik",
        [coman, coman_limits](const py::object& sole, Foot side) {
          return solve_leg_ik(rigid_transform_arg(sole, "sole_in_waist"), side_of(side), coman,
                              coman_limits.of_side(side_of(side)));
        },
        py::arg("sole_in_waist"), py::arg("side"),
        "Sole pose (4x4, Waist frame, m) -> IkResult. Unreachable poses and joint-limit violations give "
        "ok=False with the reason; bad matrices raise ValueError.");
  m.def("leg_fk",
        [coman](const py::object& q, Foot side) {
          return Eigen::Matrix4d(leg_fk(array_arg<kLegJointCount>(q, "angles_rad"), side_of(side), coman).matrix());
        },
        py::arg("angles_rad"), py::arg("side"), "Joint angles (6,), LEG_JOINT_ORDER -> sole pose (4x4, Waist frame).");
}

}  // namespace cpgwalk::bindings
