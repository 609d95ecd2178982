#include "cpgwalk/sim/stable_pd.h"

#include <stdexcept>

namespace cpgwalk::sim {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

}  // namespace

const Eigen::VectorXd& StablePd::torques(const TreeDynamics& dyn, const Eigen::Vector3d& o,
                                         const ServoCommand& c,
                                         const std::vector<ContactPoint>& contacts, double dt) {
  const int nd = dyn.num_dofs(), nb = dyn.base_dofs(), nj = nd - nb;
  if (c.q_rad.size() != nj || c.kp_nm_per_rad.size() != nj || c.effort_nm.size() != nj) {
    throw std::invalid_argument("stable PD: command size does not match the tree");
  }
  // With qd' = qd + dt qdd: tau = explicit_ - (dt kd + dt^2 kp) qdd.
  explicit_ = c.kp_nm_per_rad.cwiseProduct(c.target_q_rad - c.q_rad - dt * c.qd_rad_s) +
              c.kd_nms_per_rad.cwiseProduct(c.target_qd_rad_s - c.qd_rad_s);
  implicit_gain_ = dt * c.kd_nms_per_rad + dt * dt * c.kp_nm_per_rad;
  // (M + diag(implicit_gain_)) qdd = explicit_ - C + J^T lambda,
  // J qdd = -(J qd) / dt - Jdot qd, J stacking the contact points' velocity Jacobians.
  lhs_ = dyn.mass_matrix();
  lhs_.diagonal().tail(nj) += implicit_gain_;
  rhs_ = -dyn.bias();
  rhs_.tail(nj) += explicit_;
  lhs_llt_.compute(lhs_);
  if (lhs_llt_.info() != Eigen::Success) throw std::runtime_error("stable PD: mass matrix is not positive definite");
  qdd_ = lhs_llt_.solve(rhs_);
  if (!contacts.empty()) {
    const int nc = 3 * static_cast<int>(contacts.size());
    jacobian_.resize(nc, nd);
    rhs_c_.resize(nc);
    body_jacobian_.resize(6, nd);
    Eigen::Matrix<double, 3, 6> to_point;
    for (size_t i = 0; i < contacts.size(); ++i) {
      const int b = contacts[i].body;
      const Eigen::Vector3d r = contacts[i].point_m - o;
      // Point velocity from the body twist (w, v_o): v_p = v_o + w x r.
      to_point << -skew(r), Eigen::Matrix3d::Identity();
      dyn.body_jacobian(b, body_jacobian_);
      jacobian_.middleRows(3 * i, 3) = to_point * body_jacobian_;
      const Vector6d& twist = dyn.body_twist(b);
      const Vector6d& accel = dyn.body_velocity_product_acceleration(b);
      const Eigen::Vector3d v_point = to_point * twist;
      // Classical point acceleration at zero qdd: a_o + alpha x r + w x v_p.
      const Eigen::Vector3d a_point = to_point * accel + twist.head<3>().cross(v_point);
      rhs_c_.segment<3>(3 * i) = -v_point / dt - a_point;
    }
    // Schur complement on the constraint forces; a small ridge keeps a stretched or
    // redundant support solvable.
    a_inv_jt_ = lhs_llt_.solve(jacobian_.transpose());
    schur_ = jacobian_ * a_inv_jt_;
    schur_.diagonal().array() += 1e-9 * (1.0 + schur_.diagonal().cwiseAbs().maxCoeff());
    schur_ldlt_.compute(schur_);
    const Eigen::VectorXd lambda = schur_ldlt_.solve(rhs_c_ - jacobian_ * qdd_);
    qdd_ += a_inv_jt_ * lambda;
  }
  tau_ = explicit_ - implicit_gain_.cwiseProduct(qdd_.tail(nj));
  tau_ = tau_.cwiseMax(-c.effort_nm).cwiseMin(c.effort_nm);
  return tau_;
}

}  // namespace cpgwalk::sim
