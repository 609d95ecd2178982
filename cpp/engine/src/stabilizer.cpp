#include "cpgwalk/engine/stabilizer.h"

#include <cmath>

namespace cpgwalk::engine {

TorsoAttitude attitude_from_waist(const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  TorsoAttitude a;
  a.pitch_rad = std::asin(std::fmax(-1.0, std::fmin(1.0, -r(2, 0))));
  a.roll_rad = std::atan2(r(2, 1), r(2, 2));
  a.roll_rate_rad_s = w.x();
  a.pitch_rate_rad_s = w.y();
  return a;
}

StabilizerOutput stabilize(const TorsoAttitude& att, const WalkParameters& p) {
  StabilizerOutput out;
  const double pitch_error = att.pitch_rad - p[Param::kTorsoPitch];
  out.pitch_correction_rad = p[Param::kPitchKp] * pitch_error + p[Param::kPitchKd] * att.pitch_rate_rad_s;
  out.roll_correction_rad = p[Param::kRollKp] * att.roll_rad + p[Param::kRollKd] * att.roll_rate_rad_s;
  auto& j = out.joint_offsets_rad;
  const double up = out.pitch_correction_rad, ur = out.roll_correction_rad;
  for (int first : {kRightLegFirst, kLeftLegFirst}) {
    j[first + 0] += p[Param::kHipShare] * up;    // HipSag
    j[first + 1] += p[Param::kHipShare] * ur;    // HipLat
    j[first + 4] += p[Param::kAnkleShare] * ur;  // AnkLat
    j[first + 5] += p[Param::kAnkleShare] * up;  // AnkSag
  }
  j[kWaistSag] -= p[Param::kWaistShare] * up;
  j[kWaistLat] -= p[Param::kWaistShare] * ur;
  // Shoulders: swing both arms forward (ShSag < 0) against a forward lean; raise the arm
  // on the high side (right ShLat more negative lifts the right arm out) against a roll.
  j[kRShSag] -= p[Param::kArmShare] * up;
  j[kLShSag] -= p[Param::kArmShare] * up;
  j[kRShLat] += p[Param::kArmShare] * ur;
  j[kLShLat] += p[Param::kArmShare] * ur;
  return out;
}

}  // namespace cpgwalk::engine
