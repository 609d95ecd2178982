#include "cpgwalk/sim/physics/tree_dynamics.h"

#include <stdexcept>
#include <string>

namespace cpgwalk::sim {
namespace {

/// Motion cross product V x m.
Vector6d cross_motion(const Vector6d& v, const Vector6d& m) {
  Vector6d out;
  out.head<3>() = v.head<3>().cross(m.head<3>());
  out.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return out;
}

/// Force cross product V x* f.
Vector6d cross_force(const Vector6d& v, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = v.head<3>().cross(f.tail<3>());
  return out;
}

Matrix6d spatial_inertia(const TreeBody& b, const Eigen::Vector3d& o) {
  const Eigen::Matrix3d c = skew(b.com_m - o);
  Matrix6d i;
  i.topLeftCorner<3, 3>() = b.inertia_kgm2 - b.mass_kg * c * c;
  i.topRightCorner<3, 3>() = b.mass_kg * c;
  i.bottomLeftCorner<3, 3>() = -b.mass_kg * c;
  i.bottomRightCorner<3, 3>() = b.mass_kg * Eigen::Matrix3d::Identity();
  return i;
}

}  // namespace

void TreeDynamics::set_structure(const std::vector<int>& parents, bool floating_base) {
  if (parents.empty() || parents[0] != -1) {
    throw std::invalid_argument("tree dynamics: body 0 must be the base (parent -1)");
  }
  for (size_t b = 1; b < parents.size(); ++b) {
    if (parents[b] < 0 || parents[b] >= static_cast<int>(b)) {
      throw std::invalid_argument("tree dynamics: body " + std::to_string(b) +
                                  " must have a parent listed before it");
    }
  }
  parent_ = parents;
  base_dofs_ = floating_base ? 6 : 0;
  num_joints_ = static_cast<int>(parents.size()) - 1;
  const size_t n = parents.size();
  axis_.assign(n, Vector6d::Zero());
  inertia_.assign(n, Matrix6d::Zero());
  composite_.assign(n, Matrix6d::Zero());
  twist_.assign(n, Vector6d::Zero());
  accel_vp_.assign(n, Vector6d::Zero());
  accel_.assign(n, Vector6d::Zero());
  force_.assign(n, Vector6d::Zero());
  mass_ = Eigen::MatrixXd::Zero(num_dofs(), num_dofs());
  bias_ = Eigen::VectorXd::Zero(num_dofs());
}

void TreeDynamics::evaluate(const std::vector<TreeBody>& bodies, const Eigen::Vector3d& o,
                            const Vector6d& base_twist, const Eigen::VectorXd& qd,
                            const Eigen::Vector3d& gravity) {
  const int n = static_cast<int>(parent_.size());
  if (static_cast<int>(bodies.size()) != n || qd.size() != num_joints_) {
    throw std::invalid_argument("tree dynamics: state does not match the structure");
  }
  // Forward pass: twists and accelerations at zero generalized acceleration. Gravity
  // enters as an upward acceleration of the base (it moves every body alike).
  Vector6d gravity_accel = Vector6d::Zero();
  gravity_accel.tail<3>() = -gravity;
  for (int b = 0; b < n; ++b) {
    inertia_[b] = spatial_inertia(bodies[b], o);
    if (b == 0) {
      twist_[0] = base_dofs_ ? base_twist : Vector6d::Zero();
      accel_vp_[0].setZero();
    } else {
      const TreeBody& body = bodies[b];
      axis_[b].head<3>() = body.joint_axis;
      axis_[b].tail<3>() = (body.joint_point_m - o).cross(body.joint_axis);
      const Vector6d joint_twist = axis_[b] * qd[b - 1];
      twist_[b] = twist_[parent_[b]] + joint_twist;
      accel_vp_[b] = accel_vp_[parent_[b]] + cross_motion(twist_[b], joint_twist);
    }
    accel_[b] = accel_vp_[b] + gravity_accel;
    force_[b] = inertia_[b] * accel_[b] + cross_force(twist_[b], inertia_[b] * twist_[b]);
    composite_[b] = inertia_[b];
  }
  // Backward pass: bias forces and composite inertias.
  for (int b = n - 1; b >= 1; --b) {
    bias_[base_dofs_ + b - 1] = axis_[b].dot(force_[b]);
    force_[parent_[b]] += force_[b];
    composite_[parent_[b]] += composite_[b];
  }
  if (base_dofs_) {
    bias_.head<6>() = force_[0];
    mass_.topLeftCorner<6, 6>() = composite_[0];
  }
  // Mass matrix: joint b couples with each joint on its path to the base through the
  // composite inertia of everything it carries.
  for (int b = 1; b < n; ++b) {
    const Vector6d f = composite_[b] * axis_[b];
    const int jb = base_dofs_ + b - 1;
    mass_(jb, jb) = axis_[b].dot(f);
    for (int k = parent_[b]; k >= 1; k = parent_[k]) {
      const int jk = base_dofs_ + k - 1;
      mass_(jk, jb) = mass_(jb, jk) = axis_[k].dot(f);
    }
    if (base_dofs_) {
      mass_.block<6, 1>(0, jb) = f;
      mass_.block<1, 6>(jb, 0) = f.transpose();
    }
  }
}

void TreeDynamics::body_jacobian(int body, Eigen::Ref<Eigen::MatrixXd> j) const {
  j.setZero();
  if (base_dofs_) j.leftCols<6>().setIdentity();
  for (int k = body; k >= 1; k = parent_[k]) j.col(base_dofs_ + k - 1) = axis_[k];
}

}  // namespace cpgwalk::sim
