// The stable-PD servo's implicit part as soft rows of Bullet's constraint solver.
//
// StablePd computes each joint's torque from a prediction of the step's end under the
// contacts that pushed in the last step: tau0 = e - D (qd'_pred - qd), D = kd + dt kp.
// When the real contacts differ (a foot touching down), Bullet moves the joint under the
// fixed torque tau0, as if the servo were limp within the step. One soft row per joint
// restores the servo law for the velocities the solver actually reaches:
// tau = tau0 + D (qd'_pred - qd'), i.e. an extra impulse dt D (qd'_pred - qd'): a row with
// target velocity qd'_pred and constraint-force mixing 1 / (dt D), clamped so that the
// total torque stays within the effort limit. When the prediction holds it applies nothing.
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include <Eigen/Core>
#include <vector>

namespace cpgwalk::sim {

class ServoRows : public btMultiBodyConstraint {
 public:
  /// One row per Bullet link (joint) in `links`.
  ServoRows(btMultiBody* body, const std::vector<int>& links);

  /// Per row: target joint rate (rad/s), damping D (N m s/rad), impulse bounds (N m s).
  void set_row(int row, double target_rate, double damping, double lower, double upper);
  /// The rows' velocity responses to a unit impulse for the coming step, one column per
  /// row in Bullet's velocity order (base angular then linear velocity, world axes; then
  /// the joints): M^-1 times the row's unit Jacobian, i.e. the mass matrix's inverse
  /// column of its joint. Given, the rows are filled from them; nullptr (the default):
  /// Bullet fills each row with an articulated-body pass of its own. The caller keeps
  /// them alive and current (the same state the step starts from).
  void set_responses(const Eigen::MatrixXd* responses) { responses_ = responses; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(btIDebugDraw*) override {}

 private:
  struct Row {
    int link = 0;
    double target = 0.0, damping = 0.0, lower = 0.0, upper = 0.0;
  };
  /// What fillMultiBodyConstraint sets for a unit joint row against the world, with the
  /// velocity response taken from responses_ instead of an articulated-body pass.
  void fill_from_response(btMultiBodySolverConstraint& c, btMultiBodyJacobianData& data, int row);

  std::vector<Row> rows_;
  const Eigen::MatrixXd* responses_ = nullptr;
};

}  // namespace cpgwalk::sim
