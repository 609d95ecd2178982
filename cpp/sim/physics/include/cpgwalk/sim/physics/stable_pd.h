// Joint position servos as stable (implicit) PD control: the torque is computed from the
// state one step ahead, tau = kp (q* - q - dt qd') + kd (qd* - qd'), with qd' the joint
// rates the dynamics predict under that very torque. This is Tan, Liu & Turk's stable PD
// (2011) with the spring made implicit too (they keep q + dt qd, which is stable only
// for kd >= kp dt), so any gains are stable however light the link, where an explicit PD
// of the same gains would blow up on the feet.
//
// The contact points that pushed in the last step are predicted as not moving (3-D
// constraints each), so a stance leg is servoed against the whole body it carries rather
// than against its own light foot, and a foot resting on one edge may still roll about
// it; the physics engine's contact solver still decides what really happens.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "cpgwalk/sim/physics/tree_dynamics.h"

namespace cpgwalk::sim {

/// A point of a body (world coordinates) predicted to stay where it is.
struct ContactPoint {
  int body = 0;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();
};

struct ServoCommand {
  // Per tree joint (body b >= 1 is joint b - 1).
  Eigen::VectorXd q_rad, qd_rad_s, target_q_rad, target_qd_rad_s;
  Eigen::VectorXd kp_nm_per_rad, kd_nms_per_rad, effort_nm;
};

class StablePd {
 public:
  /// Torques (N m, per tree joint, clipped to the effort limits) for a step of `dt_s`.
  /// `dynamics` must be evaluated at the current state, about the point `o_m`; the
  /// `contacts` are predicted as not moving at the end of the step.
  const Eigen::VectorXd& torques(const TreeDynamics& dynamics, const Eigen::Vector3d& o_m,
                                 const ServoCommand& command,
                                 const std::vector<ContactPoint>& contacts, double dt_s);
  /// The generalized accelerations the last torques() predicted (base twist rate first).
  const Eigen::VectorXd& predicted_accelerations() const { return qdd_; }

 private:
  /// Fills jacobian_ and rhs_c_ with the contact constraints.
  void assemble_constraints(const TreeDynamics& dynamics, const Eigen::Vector3d& o_m,
                            const std::vector<ContactPoint>& contacts, double dt_s);

  Eigen::MatrixXd lhs_, jacobian_, body_jacobian_, a_inv_jt_, schur_;
  Eigen::VectorXd rhs_, rhs_c_, qdd_, tau_, explicit_, implicit_gain_, lambda_;
  std::vector<int> bodies_;
  std::vector<bool> held_whole_;
  std::vector<Eigen::Vector3d> points_;
  Eigen::LLT<Eigen::MatrixXd> lhs_llt_;
  Eigen::LDLT<Eigen::MatrixXd> schur_ldlt_;
};

}  // namespace cpgwalk::sim
