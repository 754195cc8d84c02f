#include "world/arm_dynamics.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

namespace world {

struct ArmDynamics::Impl {
  KDL::Chain chain;
  KDL::ChainDynParam dyn;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::JntArray q{7}, g{7};
  KDL::JntSpaceInertiaMatrix M{7};
  Impl(const KDL::Chain& c, const Eigen::Vector3d& grav)
      : chain(c), dyn(chain, KDL::Vector(grav.x(), grav.y(), grav.z())), fk(chain) {}
};

ArmDynamics::ArmDynamics(const ersa::robot::RobotModel& model, const Eigen::Vector3d& gravity_base)
    : impl_(std::make_unique<Impl>(model.chain(), gravity_base)) {}
ArmDynamics::~ArmDynamics() = default;

void ArmDynamics::update_dynamics(const Vector7d& q) {
  update_gravity(q);  // sets impl_->q
  impl_->dyn.JntToMass(impl_->q, impl_->M);
  M_ = impl_->M.data;
}

void ArmDynamics::update_gravity(const Vector7d& q) {
  for (int i = 0; i < 7; ++i) impl_->q(i) = q[i];
  impl_->dyn.JntToGravity(impl_->q, impl_->g);
  g_ = impl_->g.data;
}

Eigen::Isometry3d ArmDynamics::X_base_tcp(const Vector7d& q) const {
  if ((q.array() == q_fk_.array()).all()) return X_base_tcp_;
  for (int i = 0; i < 7; ++i) impl_->q(i) = q[i];  // scratch: no allocation
  KDL::Frame f;
  impl_->fk.JntToCart(impl_->q, f);
  for (int r = 0; r < 3; ++r) {
    X_base_tcp_.translation()[r] = f.p[r];
    for (int c = 0; c < 3; ++c) X_base_tcp_.linear()(r, c) = f.M(r, c);
  }
  q_fk_ = q;
  return X_base_tcp_;
}

}  // namespace world
