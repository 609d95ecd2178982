#include "cpgwalk/engine/leg_kinematics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cpgwalk::engine {
namespace {

Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

std::string fmt(const char* f, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

}  // namespace

Eigen::Vector3d LegGeometry::hip_centre(int side) const {
  return Eigen::Vector3d(hip_centre_x_m, side * (hip_pitch_offset_y_m + hip_roll_offset_y_m), hip_centre_z_m);
}

bool LegGeometry::is_set() const {
  for (double v : {hip_centre_x_m, hip_centre_z_m, hip_pitch_offset_y_m, hip_roll_offset_y_m, thigh_upper_m,
                   thigh_lower_m, shank_m, ankle_to_sole_m}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool LegLimits::is_set() const {
  for (int i = 0; i < kLegJointCount; ++i) {
    if (!(lower[i] <= upper[i])) return false;  // false for a NaN bound too
  }
  return true;
}

Eigen::Isometry3d leg_fk(const LegAngles& q, int side, const LegGeometry& g) {
  const Eigen::Matrix3d r_hip = rot_y(q[0]) * rot_x(q[1]);
  const Eigen::Matrix3d r_thigh = r_hip * rot_z(q[2]);
  const Eigen::Matrix3d r_shank = r_thigh * rot_y(q[3]);
  // q[4] is AnkLat (roll), q[5] AnkSag (pitch) whatever their order down the chain.
  const Eigen::Matrix3d r_foot = g.ankle_order == AnkleOrder::kRollPitch ? Eigen::Matrix3d(r_shank * rot_x(q[4]) * rot_y(q[5]))
                                                                         : Eigen::Matrix3d(r_shank * rot_y(q[5]) * rot_x(q[4]));
  const Eigen::Vector3d knee = g.hip_centre(side) + r_thigh * Eigen::Vector3d(0, 0, -g.thigh_m());
  const Eigen::Vector3d ankle = knee + r_shank * Eigen::Vector3d(0, 0, -g.shank_m);
  Eigen::Isometry3d sole = Eigen::Isometry3d::Identity();
  sole.linear() = r_foot;
  sole.translation() = ankle + r_foot * Eigen::Vector3d(0, 0, -g.ankle_to_sole_m);
  return sole;
}

IkResult solve_leg_ik(const Eigen::Isometry3d& sole_in_waist, int side, const LegGeometry& g,
                      const LegLimits& lim) {
  IkResult out;
  const Eigen::Matrix3d r_foot = sole_in_waist.linear();
  const Eigen::Vector3d ankle = sole_in_waist.translation() + r_foot * Eigen::Vector3d(0, 0, g.ankle_to_sole_m);
  const Eigen::Vector3d hip = g.hip_centre(side);
  const double a = g.thigh_m(), c = g.shank_m;
  const double d = (hip - ankle).norm();
  if (!std::isfinite(d)) {
    out.failure = "non-finite sole target";
    return out;
  }
  // The tolerance lets the fully stretched leg (FK of zero angles) back in: its distance
  // comes out a rounding error above a + c. The knee's cosine is clamped below.
  if (d > a + c + 1e-9) {
    out.failure = fmt("out of reach: hip-ankle distance %.4f m > %.4f m", d, a + c);
    return out;
  }
  if (d < std::fabs(a - c) + 1e-9) {
    out.failure = fmt("ankle too close to the hip: %.4f m < %.4f m", d, std::fabs(a - c));
    return out;
  }
  // Knee: law of cosines, flexion positive (the only bending direction COMAN allows).
  const double cos_knee = std::clamp((d * d - a * a - c * c) / (2 * a * c), -1.0, 1.0);
  const double knee = std::acos(cos_knee);
  // Ankle: the ankle->hip vector seen from the foot, r = R_ankle^T v_shank, with
  // v_shank = (-a sin knee, 0, c + a cos knee) in the shank frame.
  const Eigen::Vector3d r = r_foot.transpose() * (hip - ankle);
  const double vx = -a * std::sin(knee);
  const bool roll_pitch = g.ankle_order == AnkleOrder::kRollPitch;
  double ank_lat = 0.0, ank_sag = 0.0;
  if (roll_pitch) {
    // r = Ry(pitch)^T Rx(roll)^T v_shank: the roll tilts v_shank's y = 0 plane, so r_y
    // fixes it against the length left in the x-z plane.
    const double w = std::sqrt(std::max(0.0, r.x() * r.x() + r.z() * r.z() - vx * vx));
    ank_lat = std::atan2(r.y(), w);
    // Rotating by Ry(pitch) adds pitch to atan2(x, z): bring (r_x, r_z) onto (v_x, w).
    ank_sag = std::remainder(std::atan2(vx, w) - std::atan2(r.x(), r.z()), 2 * M_PI);
  } else {
    // r = Rx(roll)^T Ry(pitch)^T v_shank: Ry(pitch)^T v_shank = (u_x, 0, u_z), which the
    // roll turns about x to (u_x, u_z sin roll, u_z cos roll). u_z > 0 (hip above the
    // ankle) picks the branch.
    ank_lat = std::atan2(r.y(), r.z());
    const double w = std::hypot(r.y(), r.z());  // u_z
    ank_sag = std::remainder(std::atan2(vx, c + a * std::cos(knee)) - std::atan2(r.x(), w), 2 * M_PI);
  }
  // Hip: Ry(q1) Rx(q2) Rz(q3) = R_foot R_ankle^T Ry(-knee).
  const Eigen::Matrix3d m = roll_pitch ? Eigen::Matrix3d(r_foot * rot_y(-ank_sag) * rot_x(-ank_lat) * rot_y(-knee))
                                       : Eigen::Matrix3d(r_foot * rot_x(-ank_lat) * rot_y(-ank_sag) * rot_y(-knee));
  const double hip_lat = std::asin(std::clamp(-m(1, 2), -1.0, 1.0));
  const double hip_yaw = std::atan2(m(1, 0), m(1, 1));
  const double hip_sag = std::atan2(m(0, 2), m(2, 2));
  out.angles = {hip_sag, hip_lat, hip_yaw, knee, ank_lat, ank_sag};
  static const char* names[] = {"HipSag", "HipLat", "HipYaw", "KneeSag", "AnkLat", "AnkSag"};
  for (int i = 0; i < kLegJointCount; ++i) {
    if (out.angles[i] < lim.lower[i] - 1e-9 || out.angles[i] > lim.upper[i] + 1e-9) {
      out.failure = std::string(names[i]) +
                    fmt(" %.4f rad outside its limit (bound %.4f rad)", out.angles[i],
                        out.angles[i] < lim.lower[i] ? lim.lower[i] : lim.upper[i]);
      return out;
    }
  }
  out.ok = true;
  return out;
}

}  // namespace cpgwalk::engine
