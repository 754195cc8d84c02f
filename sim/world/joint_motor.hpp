// A one-joint velocity motor for the arm's joint friction and the gripper's fingers: Bullet's
// btMultiBodyJointMotor with its solver row on side A only. Tested against Bullet's own motor,
// step for step and bit for bit (tests/world/test_joint_motor.cpp).
#pragma once

#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>

#include <algorithm>

namespace world {

// A one-joint velocity motor (the joint-friction motors, the finger motors) whose solver row
// holds the arm's multibody on side A only. Bullet's btMultiBodyJointMotor puts the same
// multibody on both sides, with an all-zero Jacobian on side B: that side adds exactly zero to
// the row's effective mass, its velocity and its impulses, but the solver still computes the
// multibody's response to it (one articulated-body pass per row per step) and carries it
// through every iteration. Side B here is the solver's fixed body, so the row's numbers are
// the same and that work is gone (world_bench and session_bench, docs/performance.md).
// Also: a motor whose impulse cap is zero (the friction motors outside guiding mode) adds no
// row at all: a row bounded to [0, 0] only ever carries zero impulse.
class JointMotor : public btMultiBodyJointMotor {
 public:
  JointMotor(btMultiBody* body, int link) : btMultiBodyJointMotor(body, link, 0.0, 0.0) {
    m_bodyB = nullptr;
    m_linkB = -1;
  }
  int getIslandIdB() const override { return getIslandIdA(); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (getMaxAppliedImpulse() == 0.0) return;
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    // As btMultiBodyJointMotor computes its target (3.24): the position term is off (kp 0).
    const btScalar q = m_bodyA->getJointPosMultiDof(m_linkA)[0];
    const btScalar qd = m_bodyA->getJointVelMultiDof(m_linkA)[0];
    const btScalar position_term = m_erp * (m_desiredPosition - q) / info.m_timeStep;
    btScalar rhs = m_kp * position_term + qd + m_kd * (m_desiredVelocity - qd);
    rhs = std::clamp(rhs, -m_rhsClamp, m_rhsClamp);
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row.m_relpos1CrossNormal.setZero();
    row.m_contactNormal1.setZero();
    row.m_relpos2CrossNormal.setZero();
    row.m_contactNormal2.setZero();
    row.m_angularComponentA.setZero();
    row.m_angularComponentB.setZero();
    row.m_solverBodyIdA = data.m_fixedBodyId;
    row.m_solverBodyIdB = data.m_fixedBodyId;
    const btVector3 zero(0, 0, 0);
    fillMultiBodyConstraint(row, data, jacobianA(0), nullptr, zero, zero, zero, zero, 0.0, info, -m_maxAppliedImpulse,
                            m_maxAppliedImpulse, false, 1, false, rhs);
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
  }
};

}  // namespace world
