#include "cpgwalk/sim/model/engine_robot.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

namespace cpgwalk::sim {

engine::ParamTable robot_param_table(const RobotSpec& spec) {
  engine::ParamTable table = engine::param_table();
  for (const ParamOverride& o : spec.params) {
    engine::ParamInfo& row = table[static_cast<std::size_t>(engine::WalkParameters::from_name(o.name))];
    row.default_value = o.default_value;
    row.lower = o.lower;
    row.upper = o.upper;
  }
  for (std::size_t i = 0; i < engine::kParamCount; ++i) {
    if (engine::robot_sets(static_cast<engine::Param>(i)) && std::isnan(table[i].default_value)) {
      throw std::invalid_argument(spec.source + ": [engine] " + std::string(table[i].name) + " is not set");
    }
  }
  return table;
}

engine::RobotModel engine_robot_model(const RobotSpec& spec, const engine::JointSigns& joint_sign,
                                      const engine::LegLimitsPair& leg_limits) {
  engine::RobotModel m;
  m.legs = spec.leg_geometry;
  m.leg_limits = leg_limits;
  m.joint_sign = joint_sign;
  m.com_above_waist_m = spec.com_above_base_m;
  m.upper_body_pose = spec.upper_body_pose_rad;
  m.params = std::make_shared<const engine::ParamTable>(robot_param_table(spec));
  m.command_limits = spec.command_limits;
  return m;
}

engine::EngineConfig engine_config(const RobotSpec& spec, const engine::JointSigns& joint_sign,
                                   const engine::LegLimitsPair& leg_limits, engine::EngineConfig numerics) {
  numerics.robot = engine_robot_model(spec, joint_sign, leg_limits);
  return numerics;
}

engine::JointTargets standing_pose_rad(const RobotSpec& spec, const engine::JointSigns& joint_sign,
                                       const engine::LegLimitsPair& leg_limits) {
  return engine::WalkEngine::standing_pose(engine_config(spec, joint_sign, leg_limits));
}

}  // namespace cpgwalk::sim
