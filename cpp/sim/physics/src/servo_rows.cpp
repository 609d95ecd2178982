#include "servo_rows.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace cpgwalk::sim {

ServoRows::ServoRows(btMultiBody* body, const std::vector<int>& links)
    : btMultiBodyConstraint(body, nullptr, links.front(), -1,
                            static_cast<int>(links.size()), /*isUnilateral=*/false,
                            MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR) {
  for (int l : links) rows_.push_back({l});
  finalizeMultiDof();
}

void ServoRows::set_row(int row, double target_rate, double damping, double lower, double upper) {
  Row& r = rows_[row];
  r.target = target_rate;
  r.damping = damping;
  r.lower = lower;
  r.upper = upper;
}

void ServoRows::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  m_numDofsFinalized = m_jacSizeBoth;
  for (int i = 0; i < m_numRows; ++i) {
    btScalar* jac = jacobianA(i);
    for (int k = 0; k < m_jacSizeA; ++k) jac[k] = 0;
    jac[6 + m_bodyA->getLink(rows_[i].link).m_dofOffset] = 1;
  }
}

int ServoRows::getIslandIdA() const {
  if (m_bodyA->getBaseCollider()) return m_bodyA->getBaseCollider()->getIslandTag();
  for (int i = 0; i < m_bodyA->getNumLinks(); ++i) {
    if (m_bodyA->getLink(i).m_collider) return m_bodyA->getLink(i).m_collider->getIslandTag();
  }
  return -1;
}

int ServoRows::getIslandIdB() const { return -1; }

void ServoRows::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                     const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  const btScalar dt = info.m_timeStep;
  for (int i = 0; i < m_numRows; ++i) {
    const Row& r = rows_[i];
    if (!(r.damping > 0.0)) continue;
    btMultiBodySolverConstraint& c = rows.expandNonInitializing();
    c.m_solverBodyIdA = -1;
    c.m_solverBodyIdB = data.m_fixedBodyId;  // the other side is the world
    if (responses_) {
      fill_from_response(c, data, i);
    } else {
      btVector3 zero(0, 0, 0);
      fillMultiBodyConstraint(c, data, jacobianA(i), jacobianB(i), zero, zero, zero, zero, 0, info,
                              r.lower, r.upper, false, 1, false, 0);
    }
    c.m_orgConstraint = this;
    c.m_orgDofIndex = i;
    // The rate the solver starts from: after this step's forces, before any constraint.
    const btScalar rate = m_bodyA->getJointVel(r.link);
    const btScalar mobility = 1.0 / c.m_jacDiagABInv;  // J M^-1 J^T
    const btScalar cfm = 1.0 / (dt * r.damping);
    c.m_jacDiagABInv = 1.0 / (mobility + cfm);
    c.m_cfm = cfm * c.m_jacDiagABInv;
    c.m_rhs = (r.target - rate) * c.m_jacDiagABInv;
    c.m_rhsPenetration = 0;
    c.m_lowerLimit = r.lower;
    c.m_upperLimit = r.upper;
  }
}

void ServoRows::fill_from_response(btMultiBodySolverConstraint& c, btMultiBodyJacobianData& data,
                                   int row) {
  const int ndof = m_bodyA->getNumDofs() + 6;
  const int dof = 6 + m_bodyA->getLink(rows_[row].link).m_dofOffset;
  c.m_multiBodyA = m_bodyA;
  c.m_multiBodyB = nullptr;
  c.m_linkA = m_linkA;
  c.m_linkB = m_linkB;
  // The body's slice of the solver's velocity changes, shared by all its rows.
  c.m_deltaVelAindex = m_bodyA->getCompanionId();
  if (c.m_deltaVelAindex < 0) {
    c.m_deltaVelAindex = data.m_deltaVelocities.size();
    m_bodyA->setCompanionId(c.m_deltaVelAindex);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
  }
  c.m_jacAindex = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + ndof);
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
  const btScalar* jac = jacobianA(row);
  const double* response = responses_->col(row).data();
  for (int k = 0; k < ndof; ++k) {
    data.m_jacobians[c.m_jacAindex + k] = jac[k];
    data.m_deltaVelocitiesUnitImpulse[c.m_jacAindex + k] = response[k];
  }
  // A joint row has no contact geometry; the world side is the fixed body.
  const btVector3 zero(0, 0, 0);
  c.m_relpos1CrossNormal = zero;
  c.m_contactNormal1 = zero;
  c.m_angularComponentB = zero;
  c.m_relpos2CrossNormal = zero;
  c.m_contactNormal2 = zero;
  // J M^-1 J^T of a unit row is the response at its own joint; the inverse as Bullet
  // takes it (a row without mobility is disabled).
  const btScalar mobility = response[dof];
  c.m_jacDiagABInv = mobility > SIMD_EPSILON ? 1.0 / mobility : 0.0;
  c.m_friction = 0;
  c.m_appliedImpulse = 0;
  c.m_appliedPushImpulse = 0;
  c.m_rhs = -m_bodyA->getJointVel(rows_[row].link) * c.m_jacDiagABInv;
  c.m_rhsPenetration = 0;
  c.m_cfm = 0;
  c.m_lowerLimit = rows_[row].lower;
  c.m_upperLimit = rows_[row].upper;
}

}  // namespace cpgwalk::sim
