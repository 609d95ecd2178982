#include "cpgwalk/sim/model/joint_signs.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/urdf_model.h"

namespace cpgwalk::sim {

extern const std::string_view kComanUrdfText;  // coman_urdf_text.cpp, generated

namespace {

std::string vec_text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

/// The model COMAN's roles are read from: the compiled-in URDF with COMAN's (empty) options.
const ArticulatedModel& coman_model() {
  static const ArticulatedModel m = build_articulated_model(
      parse_urdf_string(std::string(kComanUrdfText), "assets/coman/coman.urdf (compiled in)"), coman_robot().model);
  return m;
}

/// The model body that the joint of `role` moves, or a ModelError naming the role, the file
/// and `why` the role is needed.
int body_of_role(const RobotSpec& spec, const ArticulatedModel& model, int role, const char* why) {
  const int j = spec.joint_with_role(role);
  if (j < 0) {
    throw ModelError(spec.source + ": [[joints]]: no joint has the role " + std::string(kJointNames[role]) + " (" +
                     why + ")");
  }
  const std::string& name = spec.joints[static_cast<std::size_t>(j)].name;
  const int b = model.body_of_joint(name);
  if (b < 1) throw ModelError(model.source + ": joint '" + name + "' (role " + std::string(kJointNames[role]) + ") does not move in the model");
  return b;
}

}  // namespace

RoleAxes role_axes_in_base(const RobotSpec& spec, const ArticulatedModel& model) {
  // Body poses in the base frame at q = 0 (parents precede children).
  std::vector<Eigen::Isometry3d> pose(model.bodies.size(), Eigen::Isometry3d::Identity());
  for (std::size_t b = 1; b < model.bodies.size(); ++b) {
    pose[b] = pose[static_cast<std::size_t>(model.bodies[b].parent)] * model.bodies[b].joint_origin;
  }
  RoleAxes axes;
  for (int role = 0; role < kNumJoints; ++role) {
    const int b = body_of_role(spec, model, role, "the engine drives every role; its sign cannot be derived");
    axes[static_cast<std::size_t>(role)] = (pose[static_cast<std::size_t>(b)].linear() * model.bodies[b].axis_in_body).normalized();
  }
  return axes;
}

const RoleAxes& coman_role_axes() {
  static const RoleAxes axes = role_axes_in_base(coman_robot(), coman_model());
  return axes;
}

engine::JointSigns derive_joint_signs(const RobotSpec& spec, const ArticulatedModel& model) {
  const RoleAxes axes = role_axes_in_base(spec, model);
  const RoleAxes& coman = coman_role_axes();
  engine::JointSigns sign;
  for (std::size_t role = 0; role < kJointCount; ++role) {
    const double c = axes[role].dot(coman[role]);
    if (std::fabs(c) < kMinAxisCosine) {
      const std::string& name = spec.joints[static_cast<std::size_t>(spec.joint_with_role(static_cast<int>(role)))].name;
      std::ostringstream msg;
      msg << model.source << ": joint '" << name << "' (role " << kJointNames[role] << ") turns about "
          << vec_text(axes[role]) << " in the base frame at the zero pose, " << std::fixed;
      msg.precision(1);
      msg << std::acos(std::fmin(1.0, std::fabs(c))) * 180.0 / M_PI << " degrees from its role's axis "
          << vec_text(coman[role]) << " or its opposite (at most "
          << std::acos(kMinAxisCosine) * 180.0 / M_PI << " accepted; check the joint's role in " << spec.source
          << " and the [base] rotation)";
      throw ModelError(msg.str());
    }
    sign[role] = c > 0.0 ? 1.0 : -1.0;
  }
  return sign;
}

const engine::JointSigns& coman_joint_signs() {
  static const engine::JointSigns signs = derive_joint_signs(coman_robot(), coman_model());
  return signs;
}

engine::LegLimitsPair derive_leg_limits(const RobotSpec& spec, const ArticulatedModel& model,
                                        const engine::JointSigns& signs) {
  engine::LegLimitsPair limits;
  for (int side : {-1, 1}) {
    engine::LegLimits& l = side < 0 ? limits.right : limits.left;
    const int first = side < 0 ? kRightLegFirst : kLeftLegFirst;
    for (int i = 0; i < kLegJointCount; ++i) {
      const int role = first + i;
      const int b = body_of_role(spec, model, role, "the IK needs its limits");
      const RigidBody& body = model.bodies[static_cast<std::size_t>(b)];
      const double lower = body.continuous ? -INFINITY : body.lower_rad;
      const double upper = body.continuous ? INFINITY : body.upper_rad;
      // x * 1.0 and -x are exact: the role-space bounds are the URDF's numbers.
      if (signs[static_cast<std::size_t>(role)] > 0) {
        l.lower[i] = lower;
        l.upper[i] = upper;
      } else {
        l.lower[i] = -upper;
        l.upper[i] = -lower;
      }
    }
  }
  return limits;
}

const engine::LegLimitsPair& coman_leg_limits() {
  static const engine::LegLimitsPair limits = derive_leg_limits(coman_robot(), coman_model(), coman_joint_signs());
  return limits;
}

}  // namespace cpgwalk::sim
