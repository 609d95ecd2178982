// What the simulator needs to know about COMAN beyond its URDF: which frames are the
// soles, the IMU and the push point, and the nominal standing pose. (The servo gains are
// physics settings: PhysicsSettings::servo.)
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
};

/// The one COMAN specification used by worlds, tests and the engine.
const ComanSpec& coman_spec();

}  // namespace cpgwalk::sim
