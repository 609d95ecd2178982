// The walk engine's view of a robot, filled from its spec: the engine stays free of robot
// files, and every number it uses about the robot has its one declaration in the file.
#pragma once

#include "cpgwalk/engine/robot_model.h"
#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/model/robot_spec.h"

namespace cpgwalk::sim {

/// The engine's shared parameter table with the spec's [engine] rows put in (defaults and
/// bounds). Throws std::invalid_argument if a row the robot must set is still unset.
engine::ParamTable robot_param_table(const RobotSpec& spec);

/// Leg geometry, COM above the base, upper-body pose and parameter table of `spec`.
engine::RobotModel engine_robot_model(const RobotSpec& spec);

/// The engine config that drives `spec`'s robot: `numerics` (gravity, fit sizes, limits)
/// with its robot model replaced by engine_robot_model(spec).
engine::EngineConfig engine_config(const RobotSpec& spec, engine::EngineConfig numerics = {});

/// The robot's standing pose (rad, vector order): the walk engine's Idle pose at the robot's
/// default parameters (knees bent to the default COM height, feet flat, apart by the default
/// separation), so that a world's reset starts where its engine starts.
engine::JointTargets standing_pose_rad(const RobotSpec& spec);

}  // namespace cpgwalk::sim
