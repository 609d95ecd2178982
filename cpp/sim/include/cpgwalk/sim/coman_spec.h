// What the simulator needs to know about COMAN beyond its URDF: which frames are the
// soles, the IMU and the push point, the nominal standing pose and the servo defaults.
#pragma once

#include <array>
#include <string>

#include "cpgwalk/engine/joint_layout.h"

namespace cpgwalk::sim {

using JointArray = std::array<double, kJointCount>;

struct ComanSpec {
  std::string right_sole_frame = "r_sole";  // bottom face of the foot box
  std::string left_sole_frame = "l_sole";
  std::string imu_frame = "imu_link";        // on the Waist (the floating base)
  std::string torso_frame = "torso";         // pushes are applied relative to it
  /// Standing pose (rad), knees bent so the engine has room to lower the COM.
  JointArray nominal_pose_rad{};
  /// Position servo rate (1/s): the joint velocity target is kp (q* - q) + qd*.
  JointArray default_kp_per_s{};
  /// Fraction of the joint velocity error removed per step, in [0, 1].
  JointArray default_kd{};
};

/// The one COMAN specification used by worlds, tests and the engine.
const ComanSpec& coman_spec();

}  // namespace cpgwalk::sim
