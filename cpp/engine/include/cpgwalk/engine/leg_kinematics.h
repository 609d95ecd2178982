// Analytic inverse and forward kinematics of a six-joint humanoid leg (COMAN's, iCub's), in
// the base (waist) frame, x forward, z up. Chain, from the waist: HipSag (y) at the
// hip-pitch offset, HipLat (x) further out, then the thigh with HipYaw (z) about its own
// axis, KneeSag (y), the shank, the two ankle joints on one point in the robot's order
// (COMAN: AnkLat (x) then AnkSag (y); iCub: AnkSag then AnkLat), and the sole below it. The
// hip-pitch and hip-roll axes meet at the hip centre, a fixed point of the waist frame
// (COMAN's lies on the waist's y axis; iCub's is 0.12 m below its base origin and 6 mm
// behind it). Angles are in role space: COMAN's joint directions, knee flexion positive.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>

#include "cpgwalk/engine/joint_layout.h"

namespace cpgwalk::engine {

/// Which ankle joint comes first down the leg chain (from the shank to the foot).
enum class AnkleOrder {
  kRollPitch,  // AnkLat then AnkSag: R_foot = R_shank Rx(roll) Ry(pitch) (COMAN)
  kPitchRoll,  // AnkSag then AnkLat: R_foot = R_shank Ry(pitch) Rx(roll) (iCub)
};

/// Link lengths (m) of one leg; `side` is +1 for the left leg, -1 for the right. The robot
/// declares them (robots/<name>.toml [legs.geometry]): NaN until set, so that a geometry
/// nobody filled in cannot pass for a robot's.
struct LegGeometry {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  double hip_centre_x_m = kUnset;        // Waist origin -> hip centre, along x (COMAN 0)
  double hip_centre_z_m = kUnset;        // Waist origin -> hip centre, along z (COMAN 0)
  double hip_pitch_offset_y_m = kUnset;  // Waist origin -> HipSag joint, along y
  double hip_roll_offset_y_m = kUnset;   // HipSag -> HipLat joint, along y
  double thigh_upper_m = kUnset;         // HipLat -> HipYaw joint, along -z
  double thigh_lower_m = kUnset;         // HipYaw -> KneeSag joint, along -z
  double shank_m = kUnset;               // KneeSag -> ankle joints, along -z
  double ankle_to_sole_m = kUnset;       // ankle joints -> sole frame, along -z
  /// Not a length, so it cannot be NaN: every robot file states it ([legs] ankle_order).
  AnkleOrder ankle_order = AnkleOrder::kRollPitch;
  double thigh_m() const { return thigh_upper_m + thigh_lower_m; }
  /// Hip centre (the HipSag and HipLat axes' meeting point, fixed in the waist frame) of
  /// the leg on `side`.
  Eigen::Vector3d hip_centre(int side) const;
  /// Every length is a finite number (what WalkEngine requires of its robot).
  bool is_set() const;
};

/// Joint angles (rad) of one leg in IK order: HipSag, HipLat, HipYaw, KneeSag, AnkLat, AnkSag.
using LegAngles = std::array<double, kLegJointCount>;

/// Joint limits (rad) of one leg, role space, IK order. The robot's URDF declares them (the
/// simulator reads them through the joint signs: sim::derive_leg_limits); NaN until set, so
/// that limits nobody filled in cannot pass for a robot's.
struct LegLimits {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  LegAngles lower{kUnset, kUnset, kUnset, kUnset, kUnset, kUnset};
  LegAngles upper{kUnset, kUnset, kUnset, kUnset, kUnset, kUnset};
  /// No bound is NaN and none is above its upper bound (infinite bounds are accepted: a
  /// continuous joint's).
  bool is_set() const;
};

/// Both legs' limits: they differ between the sides (HipLat abducts each leg with its own sign).
struct LegLimitsPair {
  LegLimits right, left;
  /// The limits of the leg on `side` (+1 left, -1 right, as LegGeometry's).
  const LegLimits& of_side(int side) const { return side > 0 ? left : right; }
};

struct IkResult {
  bool ok = false;
  LegAngles angles{};
  std::string failure;  // why not, when !ok (e.g. "out of reach: 0.452 m > 0.427 m")
};

/// Sole pose (position m, orientation) in the waist frame -> joint angles. Fails, without
/// producing angles, if the ankle is beyond the leg's reach (or too close to the hip), or
/// if a solution needs a joint outside `limits` (the failure names the joint, its angle and
/// the bound; limits not set check nothing, which WalkEngine refuses). With a pitch-then-roll
/// ankle it takes the solution with the hip above the ankle in the rolled foot frame, the
/// only one a standing or walking leg meets (the other needs the knee folded past 1.8 rad
/// with the ankle pitched to its limit).
IkResult solve_leg_ik(const Eigen::Isometry3d& sole_in_waist, int side, const LegGeometry& g,
                      const LegLimits& limits);

/// Joint angles -> sole pose in the waist frame.
Eigen::Isometry3d leg_fk(const LegAngles& q, int side, const LegGeometry& g);

}  // namespace cpgwalk::engine
