#include "cpgwalk/sim/physics/stable_pd.h"

#include <algorithm>
#include <stdexcept>

namespace cpgwalk::sim {

namespace {

/// True if no point lies more than 1 cm off the line through the first point and the one
/// farthest from it (or all points coincide).
bool collinear(const std::vector<Eigen::Vector3d>& p) {
  size_t far = 0;
  for (size_t i = 1; i < p.size(); ++i) {
    if ((p[i] - p[0]).squaredNorm() > (p[far] - p[0]).squaredNorm()) far = i;
  }
  const Eigen::Vector3d axis = p[far] - p[0];
  if (axis.norm() < 1e-2) return true;
  const Eigen::Vector3d u = axis.normalized();
  for (const Eigen::Vector3d& q : p) {
    if ((q - p[0]).cross(u).norm() > 1e-2) return false;
  }
  return true;
}

}  // namespace

void StablePd::assemble_constraints(const TreeDynamics& dyn, const Eigen::Vector3d& o,
                                    const std::vector<ContactPoint>& contacts, double dt) {
  const int nd = dyn.num_dofs();
  // A body held at three or more points off one line is held entirely: one 6-row
  // constraint replaces 3 rows per point (the same constraint, half the work and no
  // redundant rows). Otherwise each point is held, and the body may turn about them.
  bodies_.clear();
  for (const ContactPoint& c : contacts) {
    if (std::find(bodies_.begin(), bodies_.end(), c.body) == bodies_.end()) bodies_.push_back(c.body);
  }
  int rows = 0;
  held_whole_.assign(bodies_.size(), false);
  for (size_t k = 0; k < bodies_.size(); ++k) {
    points_.clear();
    for (const ContactPoint& c : contacts) {
      if (c.body == bodies_[k]) points_.push_back(c.point_m);
    }
    held_whole_[k] = points_.size() >= 3 && !collinear(points_);
    rows += held_whole_[k] ? 6 : 3 * static_cast<int>(points_.size());
  }
  jacobian_.resize(rows, nd);
  rhs_c_.resize(rows);
  body_jacobian_.resize(6, nd);
  Eigen::Matrix<double, 3, 6> to_point;
  int row = 0;
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const int b = bodies_[k];
    dyn.body_jacobian(b, body_jacobian_);
    const Vector6d& twist = dyn.body_twist(b);
    const Vector6d& accel = dyn.body_velocity_product_acceleration(b);
    if (held_whole_[k]) {
      jacobian_.middleRows(row, 6) = body_jacobian_;
      rhs_c_.segment<6>(row) = -twist / dt - accel;
      row += 6;
      continue;
    }
    for (const ContactPoint& c : contacts) {
      if (c.body != b) continue;
      // Point velocity from the body twist (w, v_o): v_p = v_o + w x r.
      to_point << -skew(c.point_m - o), Eigen::Matrix3d::Identity();
      jacobian_.middleRows(row, 3) = to_point * body_jacobian_;
      const Eigen::Vector3d v_point = to_point * twist;
      // Classical point acceleration at zero qdd: a_o + alpha x r + w x v_p.
      const Eigen::Vector3d a_point = to_point * accel + twist.head<3>().cross(v_point);
      rhs_c_.segment<3>(row) = -v_point / dt - a_point;
      row += 3;
    }
  }
}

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
    assemble_constraints(dyn, o, contacts, dt);
    // Schur complement on the constraint forces; a small ridge keeps a stretched or
    // redundant support solvable.
    a_inv_jt_ = jacobian_.transpose();
    lhs_llt_.solveInPlace(a_inv_jt_);
    schur_.noalias() = jacobian_ * a_inv_jt_;
    schur_.diagonal().array() += 1e-9 * (1.0 + schur_.diagonal().cwiseAbs().maxCoeff());
    schur_ldlt_.compute(schur_);
    rhs_c_.noalias() -= jacobian_ * qdd_;
    lambda_ = schur_ldlt_.solve(rhs_c_);
    qdd_.noalias() += a_inv_jt_ * lambda_;
  }
  tau_ = explicit_ - implicit_gain_.cwiseProduct(qdd_.tail(nj));
  tau_ = tau_.cwiseMax(-c.effort_nm).cwiseMin(c.effort_nm);
  return tau_;
}

}  // namespace cpgwalk::sim
