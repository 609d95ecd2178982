// The robot the engine-only tests drive, built by hand (they build without the simulator,
// which reads robots/coman.toml). It is COMAN's: RobotFile.TheEngineTestRobotIsComansFile
// checks that these values equal what the robot file gives the engine, bit for bit, so the
// engine tests exercise COMAN's numbers.
#pragma once

#include <memory>
#include <string_view>

#include "cpgwalk/engine/walk_engine.h"

namespace cpgwalk::test {

/// COMAN's [engine] rows: name, default, lower, upper.
struct RobotParamRow {
  std::string_view name;
  double default_value, lower, upper;
};
inline constexpr RobotParamRow kComanParamRows[] = {
    {"com_height", 0.52, 0.44, 0.55},     {"foot_separation", 0.1452, 0.12, 0.20},
    {"zmp_inset", 0.015, 0.0, 0.04},      {"arm_swing", 3.0, 0.0, 8.0},
    {"touchdown_force", 60.0, 5.0, 400.0},
};

/// COMAN's legs ([legs.geometry]): the IK's idealisation of assets/coman/coman.urdf.
inline engine::LegGeometry coman_test_legs() {
  engine::LegGeometry g;
  g.hip_centre_x_m = 0.0;
  g.hip_centre_z_m = 0.0;
  g.hip_pitch_offset_y_m = 0.023;
  g.hip_roll_offset_y_m = 0.0496;
  g.thigh_upper_m = 0.1024;
  g.thigh_lower_m = 0.1234;
  g.shank_m = 0.201;
  g.ankle_to_sole_m = 0.11;
  g.ankle_order = engine::AnkleOrder::kRollPitch;
  return g;
}

/// COMAN's leg joint limits in role space (its URDF's, its signs all +1): the values the IK
/// had compiled in before the limits came from the URDF.
inline engine::LegLimitsPair coman_test_leg_limits() {
  engine::LegLimitsPair l;
  l.right.lower = {-1.9199, -1.0472, -0.8727, -0.1745, -0.6109, -1.2217};
  l.right.upper = {0.7854, 0.4363, 0.8727, 1.9199, 0.6109, 1.2217};
  l.left = l.right;
  l.left.lower[1] = -0.4363;  // HipLat abducts the left leg with positive angles
  l.left.upper[1] = 1.0472;
  return l;
}

/// COMAN's [engine.command_limits].
inline engine::CommandLimits coman_test_command_limits() {
  engine::CommandLimits l;
  l.lower = {-0.06, -0.04, 0.0, -0.35, 0.2};
  l.upper = {0.08, 0.04, 0.08, 0.35, 0.5};
  return l;
}

inline engine::RobotModel coman_test_robot() {
  engine::RobotModel m;
  m.legs = coman_test_legs();
  m.leg_limits = coman_test_leg_limits();
  m.command_limits = coman_test_command_limits();
  m.com_above_waist_m = 0.0318;
  m.upper_body_pose[kRShLat] = -0.15;
  m.upper_body_pose[kLShLat] = 0.15;
  m.upper_body_pose[kRElbj] = -0.4;
  m.upper_body_pose[kLElbj] = -0.4;
  engine::ParamTable t = engine::param_table();
  for (const RobotParamRow& r : kComanParamRows) {
    engine::ParamInfo& row = t[static_cast<std::size_t>(engine::WalkParameters::from_name(r.name))];
    row.default_value = r.default_value;
    row.lower = r.lower;
    row.upper = r.upper;
  }
  m.params = std::make_shared<const engine::ParamTable>(t);
  return m;
}

inline engine::EngineConfig test_engine_config() {
  engine::EngineConfig c;
  c.robot = coman_test_robot();
  return c;
}

inline engine::WalkParameters test_parameters() { return engine::WalkParameters(coman_test_robot().params); }

}  // namespace cpgwalk::test
