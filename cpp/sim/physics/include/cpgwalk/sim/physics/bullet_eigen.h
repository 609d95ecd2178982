// Conversions between Eigen and Bullet (double precision build) types.
#pragma once

#include <Eigen/Geometry>
#include <LinearMath/btQuaternion.h>
#include <LinearMath/btTransform.h>
#include <LinearMath/btVector3.h>

namespace cpgwalk::sim {

inline btVector3 to_bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline btQuaternion to_bt(const Eigen::Quaterniond& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
inline btTransform to_bt(const Eigen::Isometry3d& t) {
  return btTransform(to_bt(Eigen::Quaterniond(t.linear()).normalized()), to_bt(Eigen::Vector3d(t.translation())));
}
inline Eigen::Vector3d to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Quaterniond to_eigen(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}
inline Eigen::Isometry3d to_eigen(const btTransform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = b[r][c];
  }
  out.translation() = to_eigen(t.getOrigin());
  return out;
}

}  // namespace cpgwalk::sim
