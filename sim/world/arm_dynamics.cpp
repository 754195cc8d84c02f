#include "world/arm_dynamics.hpp"

#include <stdexcept>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

namespace world {

struct ArmDynamics::Impl {
  KDL::Chain chain;
  KDL::ChainIdSolver_RNE id;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::JntArray q{7}, qd{7}, qdd{7}, tau{7};  // qd stays zero
  KDL::Wrenches f_ext;                         // stays zero
  Impl(const KDL::Chain& c, const Eigen::Vector3d& grav)
      : chain(c), id(chain, KDL::Vector(grav.x(), grav.y(), grav.z())), fk(chain),
        f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero()) {}
};

ArmDynamics::ArmDynamics(const ersa::robot::RobotModel& model, const Eigen::Vector3d& gravity_base)
    : impl_(std::make_unique<Impl>(model.chain(), gravity_base)) {}
ArmDynamics::~ArmDynamics() = default;

void ArmDynamics::inverse_dynamics(const Vector7d& q, const Vector7d& qdd, Vector7d& tau) const {
  for (int i = 0; i < 7; ++i) {
    impl_->q(i) = q[i];
    impl_->qdd(i) = qdd[i];
  }
  if (impl_->id.CartToJnt(impl_->q, impl_->qd, impl_->qdd, impl_->f_ext, impl_->tau) < 0)
    throw std::runtime_error("KDL inverse dynamics failed");
  tau = impl_->tau.data;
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
