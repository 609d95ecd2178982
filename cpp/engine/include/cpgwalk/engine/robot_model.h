// What the walk engine knows about the robot it drives, as plain data: no parsing here.
// The simulator fills it from the robot's file (sim::engine_robot_model); a test or a real
// robot's controller may build one by hand.
#pragma once

#include <array>
#include <limits>
#include <memory>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/leg_kinematics.h"
#include "cpgwalk/engine/walk_command.h"
#include "cpgwalk/engine/walk_parameters.h"

namespace cpgwalk::engine {

/// One +1 or -1 per role (`Joint` order): how the robot's joint with that role turns
/// against the role's direction (COMAN's joint's).
using JointSigns = std::array<double, kJointCount>;

/// +1 for every role: a robot whose joints all turn the way COMAN's do.
inline JointSigns same_signs() {
  JointSigns s;
  s.fill(1.0);
  return s;
}

struct RobotModel {
  LegGeometry legs;
  /// The legs' joint limits the IK keeps to (role space: a joint with sign -1 has its URDF
  /// range [lower, upper] as [-upper, -lower]). NaN until set.
  LegLimitsPair leg_limits;
  /// The engine computes in role space (COMAN's joint directions: the IK, the stabilizer,
  /// the arm swing); the robot's joint with role j turns by joint_sign[j] times the role's
  /// angle (+1 or -1, `Joint` order), applied once to the targets. COMAN's are all +1, and
  /// x * 1.0 == x, so its targets are the role angles bit for bit. iCub's come from its URDF
  /// axes (13 of its 23 joints are -1; sim::derive_joint_signs). A joint vector read back
  /// from the robot (sensors) is in role space once multiplied by the same signs.
  JointSigns joint_sign = same_signs();
  /// Whole-body COM above the base (waist) origin when standing (m): places the waist for
  /// a COM height. NaN until set.
  double com_above_waist_m = std::numeric_limits<double>::quiet_NaN();
  /// Joint angles held outside the legs (rad, role space, `Joint` order; the leg entries are unused).
  std::array<double, kJointCount> upper_body_pose{};
  /// The robot's parameter table: param_table() with the robot_sets() rows filled.
  std::shared_ptr<const ParamTable> params;
  /// Bounds of the step commands its legs can take (NaN until set).
  CommandLimits command_limits;
};

/// Throws std::invalid_argument naming the role if a joint_sign is not exactly +1 or -1.
void check_joint_signs(const RobotModel& robot);

/// Throws std::invalid_argument naming the leg and joint if a leg limit is unset (NaN) or
/// its lower bound is above its upper one.
void check_leg_limits(const RobotModel& robot);

}  // namespace cpgwalk::engine
