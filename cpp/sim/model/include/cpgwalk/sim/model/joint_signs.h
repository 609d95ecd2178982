// Each robot joint's sign against its role, derived from the URDF axes. The engine computes
// in role space, whose directions are COMAN's joints' (the IK's knee flexion positive, the
// stabilizer's and the arm swing's signs); a robot whose joint turns the other way about the
// same axis (iCub's right hip roll, its knees, ...) gets -1 for it. COMAN's role directions
// are read from COMAN's own URDF (compiled in), so COMAN's signs are +1 by construction.
#pragma once

#include <Eigen/Core>
#include <array>

#include "cpgwalk/engine/robot_model.h"
#include "cpgwalk/sim/model/articulated_model.h"
#include "cpgwalk/sim/model/robot_spec.h"

namespace cpgwalk::sim {

/// Unit axes by role (`Joint` order).
using RoleAxes = std::array<Eigen::Vector3d, kJointCount>;

/// A joint's axis parallel to its role's within this cosine (25.8 degrees) is +1, anti-
/// parallel -1; in between it is neither, and refused. iCub's shoulders are tilted 15
/// degrees from COMAN's (cos 0.966), its torso roll 20 (COMAN's WaistLat is tilted, 0.940).
inline constexpr double kMinAxisCosine = 0.9;

/// Each role's joint axis in `model`'s base frame at the zero pose (every actuated joint at
/// 0, locked ones at their angles). Throws ModelError naming the role if no joint of `spec`
/// has it, or the joint if `model` does not move it.
RoleAxes role_axes_in_base(const RobotSpec& spec, const ArticulatedModel& model);

/// COMAN's role axes: role_axes_in_base of coman_robot() and its compiled-in URDF.
const RoleAxes& coman_role_axes();

/// +1 where the joint with a role turns about its role's COMAN axis, -1 where about the
/// opposite axis. Throws ModelError naming the joint, its role, both axes and the angle
/// between them when it is neither (|cosine| < kMinAxisCosine).
engine::JointSigns derive_joint_signs(const RobotSpec& spec, const ArticulatedModel& model);

/// COMAN's signs (all +1: derived, not assumed), for the engines built without a world.
const engine::JointSigns& coman_joint_signs();

/// Each leg joint's range in `model` (its URDF's <limit lower upper>) in role space, IK
/// order: a joint with sign -1 turns against its role, so its range [lower, upper] is
/// [-upper, -lower] for the engine (iCub's knees: [-0.07, 2.16] from [-2.16, 0.07]); a
/// continuous joint is unbounded. The URDF parser has refused lower > upper already.
engine::LegLimitsPair derive_leg_limits(const RobotSpec& spec, const ArticulatedModel& model,
                                        const engine::JointSigns& signs);

/// COMAN's leg limits, from its compiled-in URDF (its signs are +1, so they are its URDF's
/// numbers bit for bit), for the engines built without a world.
const engine::LegLimitsPair& coman_leg_limits();

}  // namespace cpgwalk::sim
