// The walking stabilizer: PD controllers on torso roll and pitch, from the IMU, whose
// correction is shared out over ankles, hips, waist and shoulders.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "cpgwalk/engine/joint_layout.h"
#include "cpgwalk/engine/walk_parameters.h"

namespace cpgwalk::engine {

/// Torso attitude without its heading. Roll and pitch are the ZYX Euler angles of the
/// waist in the world (pitch > 0: leaning forward; roll > 0: left side up); rates are
/// the waist-frame angular velocity about x and y.
struct TorsoAttitude {
  double roll_rad = 0.0, pitch_rad = 0.0;
  double roll_rate_rad_s = 0.0, pitch_rate_rad_s = 0.0;
};

/// From the orientation of the waist in the world and its angular velocity (waist frame).
TorsoAttitude attitude_from_waist(const Eigen::Quaterniond& waist_in_world,
                                  const Eigen::Vector3d& angular_velocity_waist_rad_s);

struct StabilizerOutput {
  double pitch_correction_rad = 0.0;  // kp e + kd e', e = pitch - desired pitch
  double roll_correction_rad = 0.0;
  std::array<double, kJointCount> joint_offsets_rad{};  // to add to the joint targets
};

/// The paper's Phi' - Phi'_d = -K (Phi - Phi_d): the correction is proportional to the
/// attitude error and its rate. Joint signs (why, per joint): with a foot on the ground,
/// raising HipSag or AnkSag turns the waist about -y (backwards), and raising HipLat or
/// AnkLat turns it about -x (left side down), so both cancel a positive error; the waist
/// and shoulder joints carry the upper body the opposite way, back over the feet.
StabilizerOutput stabilize(const TorsoAttitude& attitude, const WalkParameters& params);

}  // namespace cpgwalk::engine
