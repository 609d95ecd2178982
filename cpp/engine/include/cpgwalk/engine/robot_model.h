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

struct RobotModel {
  LegGeometry legs;
  /// Whole-body COM above the base (waist) origin when standing (m): places the waist for
  /// a COM height. NaN until set.
  double com_above_waist_m = std::numeric_limits<double>::quiet_NaN();
  /// Joint angles held outside the legs (rad, `Joint` order; the leg entries are unused).
  std::array<double, kJointCount> upper_body_pose{};
  /// The robot's parameter table: param_table() with the robot_sets() rows filled.
  std::shared_ptr<const ParamTable> params;
  /// Bounds of the step commands its legs can take (NaN until set).
  CommandLimits command_limits;
};

}  // namespace cpgwalk::engine
