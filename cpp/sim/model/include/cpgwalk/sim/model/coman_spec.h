// COMAN's frames and nominal standing pose, for callers that know they hold COMAN
// (benchmarks, the bindings' NOMINAL_POSE_RAD). Both come from robots/coman.toml; a World
// reads its robot's own spec (WorldConfig::robot).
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
