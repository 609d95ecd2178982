// The walk engine's view of a robot, filled from its spec: the engine stays free of robot
// files, and every number it uses about the robot has its one declaration in the file.
#pragma once

#include "cpgwalk/engine/robot_model.h"
#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/model/joint_signs.h"  // the signs every caller passes
#include "cpgwalk/sim/model/robot_spec.h"

namespace cpgwalk::sim {

/// The engine's shared parameter table with the spec's [engine] rows put in (defaults and
/// bounds). Throws std::invalid_argument if a row the robot must set is still unset.
engine::ParamTable robot_param_table(const RobotSpec& spec);

/// Leg geometry, COM above the base, upper-body pose and parameter table of `spec`, with
/// the joint signs and leg limits derived from the model the robot is simulated from
/// (derive_joint_signs, derive_leg_limits, World::joint_signs(), World::leg_limits();
/// COMAN's: coman_joint_signs(), coman_leg_limits()). They are arguments, not read from
/// the spec, because the spec alone has no URDF: passing them keeps iCub from being driven
/// with COMAN's directions and ranges by default.
engine::RobotModel engine_robot_model(const RobotSpec& spec, const engine::JointSigns& joint_sign,
                                      const engine::LegLimitsPair& leg_limits);

/// The engine config that drives `spec`'s robot: `numerics` (gravity, fit sizes, limits)
/// with its robot model replaced by engine_robot_model(spec, joint_sign, leg_limits).
engine::EngineConfig engine_config(const RobotSpec& spec, const engine::JointSigns& joint_sign,
                                   const engine::LegLimitsPair& leg_limits, engine::EngineConfig numerics = {});

/// The robot's standing pose (rad, vector order, the robot's joint directions): the walk
/// engine's Idle pose at the robot's default parameters (knees bent to the default COM
/// height, feet flat, apart by the default separation), so that a world's reset starts
/// where its engine starts.
engine::JointTargets standing_pose_rad(const RobotSpec& spec, const engine::JointSigns& joint_sign,
                                       const engine::LegLimitsPair& leg_limits);

}  // namespace cpgwalk::sim
