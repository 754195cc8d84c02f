#include "world/controllers/arm_controller.hpp"

#include <algorithm>

namespace world {

ArmController::ArmController(const ersa::robot::RobotModel& model, const ArmControllerConfig& cfg)
    : cfg_(cfg), tau_max_(model.effort_limits()) {
  q_des_.setZero();
  qd_des_.setZero();
  qdd_des_.setZero();
}

void ArmController::hold(const Vector7d& q, double t) {
  mode_ = ArmMode::Track;
  traj_ = JointTrajectory{q, q, t, 0.0};
}

void ArmController::follow(const JointTrajectory& trajectory) {
  mode_ = ArmMode::Track;
  traj_ = trajectory;
}

void ArmController::guiding() { mode_ = ArmMode::Guiding; }

void ArmController::compute(double t, const Vector7d& q, const Vector7d& qd, const ArmDynamics& dyn, double dt,
                            Vector7d& tau) {
  const Matrix7d& M = dyn.M();
  if (mode_ == ArmMode::Track) {
    traj_.eval(t, q_des_, qd_des_, qdd_des_);
    const double kp = cfg_.omega * cfg_.omega, kd = 2.0 * cfg_.zeta * cfg_.omega;
    const Vector7d a = qdd_des_ + kp * (q_des_ - q) + kd * (qd_des_ - qd);
    tau.noalias() = M * a;
    tau += dyn.g();
  } else {
    // Damping about M_ii / T, kept well inside the explicit-integration bound 2 / ((M^-1)_ii dt).
    const Matrix7d Minv = M.inverse();  // fixed size: no heap allocation
    for (int i = 0; i < 7; ++i) {
      const double d = std::min(M(i, i) / cfg_.guiding_time_constant, 0.5 * 2.0 / (Minv(i, i) * dt));
      tau[i] = dyn.g()[i] - d * qd[i];
    }
  }
  for (int i = 0; i < 7; ++i) tau[i] = std::clamp(tau[i], -tau_max_[i], tau_max_[i]);
}

}  // namespace world
