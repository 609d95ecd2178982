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
    btVector3 zero(0, 0, 0);
    fillMultiBodyConstraint(c, data, jacobianA(i), jacobianB(i), zero, zero, zero, zero, 0, info,
                            r.lower, r.upper, false, 1, false, 0);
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

}  // namespace cpgwalk::sim
