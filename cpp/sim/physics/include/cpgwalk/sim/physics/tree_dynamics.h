// Joint-space dynamics of a tree of rigid bodies joined by revolute joints, on a fixed
// or floating base: the mass matrix (composite rigid bodies) and the bias forces (Newton-
// Euler with zero acceleration), plus body twists and Jacobians. Eigen only.
//
// Everything is expressed in world axes about one point `o` that is fixed in the world
// at the instant of evaluation (the caller picks it, e.g. the base COM), so spatial
// vectors of different bodies add without transforms. Spatial motion vectors are
// (angular, linear velocity of the body point at o); spatial forces are (moment about o,
// force).
//
// Generalized velocities: the base twist (6, floating base only) then one rate per
// revolute joint, in body order (body b >= 1 has joint index b - 1).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace cpgwalk::sim {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The cross-product matrix: skew(a) * b = a x b.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

/// One body's state in world axes at the instant of evaluation.
/// (The tree's structure is given once, to TreeDynamics::set_structure.)
struct TreeBody {
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();          // world
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();   // about the COM, world axes
  Eigen::Vector3d joint_axis = Eigen::Vector3d::UnitZ();    // unit, world (not for the base)
  Eigen::Vector3d joint_point_m = Eigen::Vector3d::Zero();  // a point on the axis, world
};

class TreeDynamics {
 public:
  /// `bodies[0]` is the base; parents precede children.
  void set_structure(const std::vector<int>& parents, bool floating_base);

  int num_dofs() const { return base_dofs_ + num_joints_; }
  int base_dofs() const { return base_dofs_; }

  /// Evaluates at the given state. `base_twist` is the base body's spatial velocity
  /// about `o` (ignored on a fixed base); `qd` the joint rates (rad/s); gravity in m/s^2
  /// (world). Afterwards mass_matrix(), bias() and the per-body quantities are valid.
  void evaluate(const std::vector<TreeBody>& bodies, const Eigen::Vector3d& o_m,
                const Vector6d& base_twist, const Eigen::VectorXd& qd,
                const Eigen::Vector3d& gravity_mps2);

  /// M (num_dofs x num_dofs), symmetric positive definite.
  const Eigen::MatrixXd& mass_matrix() const { return mass_; }
  /// C: generalized forces that give zero generalized acceleration (gravity, Coriolis
  /// and centrifugal terms), so that M qdd + C = tau.
  const Eigen::VectorXd& bias() const { return bias_; }
  /// Spatial velocity of a body about o.
  const Vector6d& body_twist(int body) const { return twist_[body]; }
  /// Spatial acceleration of a body at zero generalized acceleration, without gravity
  /// (the J-dot qd term of its Jacobian).
  const Vector6d& body_velocity_product_acceleration(int body) const { return accel_vp_[body]; }
  /// Writes the body's 6 x num_dofs Jacobian (twist = J * generalized velocity).
  void body_jacobian(int body, Eigen::Ref<Eigen::MatrixXd> jacobian_out) const;

 private:
  std::vector<int> parent_;
  int base_dofs_ = 6, num_joints_ = 0;
  std::vector<Vector6d> axis_;      // S per body (joint bodies only)
  std::vector<Matrix6d> inertia_;   // spatial inertia about o, per body
  std::vector<Matrix6d> composite_;
  std::vector<Vector6d> twist_, accel_vp_, accel_, force_;
  Eigen::MatrixXd mass_;
  Eigen::VectorXd bias_;
};

}  // namespace cpgwalk::sim
