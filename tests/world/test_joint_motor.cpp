// world::JointMotor against Bullet's own btMultiBodyJointMotor (the oracle): the same chain, the
// same torques, the same motor settings; every joint position and velocity equal bit for bit after
// every step. JointMotor writes its row with the arm on side A only and recomputes the motor's
// target as Bullet 3.24 does, so a Bullet whose motor row differs fails here, not in a session.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <memory>
#include <vector>

#include "world/joint_motor.hpp"

namespace world {
namespace {

// A fixed-base chain of three revolute links and a prismatic one (like an arm and a finger),
// with one motor per joint, stock or JointMotor.
struct Chain {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btMultiBody> mb;
  btSphereShape sphere{0.01};
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // islands need them: without, no motor row is solved
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;

  explicit Chain(bool ours) {
    world.setGravity(btVector3(0, 0, -9.81));
    mb = std::make_unique<btMultiBody>(4, 0.0, btVector3(0, 0, 0), true, false);
    const btVector3 axes[3] = {btVector3(0, 0, 1), btVector3(0, 1, 0), btVector3(1, 0, 0)};
    for (int i = 0; i < 3; ++i)
      mb->setupRevolute(i, 1.0 + 0.3 * i, btVector3(0.02, 0.01 * i, 0.03), i - 1, btQuaternion::getIdentity(), axes[i],
                        btVector3(0, 0, 0.2), btVector3(0, 0, 0.1), true);
    mb->setupPrismatic(3, 0.1, btVector3(1e-4, 1e-4, 1e-4), 2, btQuaternion::getIdentity(), btVector3(0, 1, 0),
                       btVector3(0, 0, 0.1), btVector3(0, 0, 0.02), true);
    mb->finalizeMultiDof();
    mb->setHasSelfCollision(false);
    world.addMultiBody(mb.get());
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    mb->forwardKinematics(scratch_q, scratch_m);
    for (int i = 0; i < 4; ++i) {
      auto c = std::make_unique<btMultiBodyLinkCollider>(mb.get(), i);
      c->setCollisionShape(&sphere);
      btTransform X;
      X.setIdentity();
      X.setOrigin(mb->localPosToWorld(i, btVector3(0, 0, 0)));
      c->setWorldTransform(X);
      world.addCollisionObject(c.get(), btBroadphaseProxy::DefaultFilter, 0);  // collides with nothing
      mb->getLink(i).m_collider = c.get();
      colliders.push_back(std::move(c));
    }
    for (int i = 0; i < 4; ++i) {
      std::unique_ptr<btMultiBodyJointMotor> m;
      if (ours) m = std::make_unique<JointMotor>(mb.get(), i);
      else m = std::make_unique<btMultiBodyJointMotor>(mb.get(), i, 0.0, 0.0);
      world.addMultiBodyConstraint(m.get());
      motors.push_back(std::move(m));
    }
  }
  ~Chain() {
    for (auto& m : motors) world.removeMultiBodyConstraint(m.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    world.removeMultiBody(mb.get());
  }
};

}  // namespace

// Friction-like motors (target 0, small caps: they saturate while the joints swing), a
// finger-like one driven at a speed, caps changed on the way, one cap zero (no row in ours):
// the two chains stay equal to the last bit.
TEST(JointMotor, MovesTheChainExactlyAsBulletsMotorDoes) {
  Chain stock(false), ours(true);
  const double dt = 1e-3;
  for (int step = 0; step < 3000; ++step) {
    const double t = step * dt;
    for (Chain* c : {&stock, &ours}) {
      for (int i = 0; i < 3; ++i) {
        c->mb->addJointTorque(i, 2.0 * std::sin(3.0 * t + i));
        const double cap = (step / 500) % 3 == 2 && i == 1 ? 0.0 : (0.4 + 0.3 * i) * dt;  // 0: no friction
        c->motors[std::size_t(i)]->setMaxAppliedImpulse(cap);
        c->motors[std::size_t(i)]->setVelocityTarget(0.0);
      }
      c->motors[3]->setMaxAppliedImpulse(5.0 * dt);
      c->motors[3]->setVelocityTarget(step < 1500 ? 0.05 : -0.05);
      c->world.stepSimulation(dt, 0, dt);
    }
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(stock.mb->getJointPos(i), ours.mb->getJointPos(i)) << "joint " << i << " at step " << step;
      ASSERT_EQ(stock.mb->getJointVel(i), ours.mb->getJointVel(i)) << "joint " << i << " at step " << step;
    }
  }
  // The joints swung, and the motors mattered: without them (every cap zero) the chain ends elsewhere.
  EXPECT_GT(std::abs(stock.mb->getJointPos(0)), 1e-3);
  Chain free(false);
  for (int step = 0; step < 3000; ++step) {
    for (int i = 0; i < 3; ++i) free.mb->addJointTorque(i, 2.0 * std::sin(3.0 * step * dt + i));
    for (auto& m : free.motors) m->setMaxAppliedImpulse(0.0);
    free.world.stepSimulation(dt, 0, dt);
  }
  EXPECT_GT(std::abs(free.mb->getJointPos(0) - ours.mb->getJointPos(0)), 1e-3);
}

}  // namespace world
