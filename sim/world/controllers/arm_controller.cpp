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
  if (mode_ == ArmMode::Track) {
    traj_.eval(t, q_des_, qd_des_, qdd_des_);
    const double kp = cfg_.omega * cfg_.omega, kd = 2.0 * cfg_.zeta * cfg_.omega;
    a_ = qdd_des_ + kp * (q_des_ - q) + kd * (qd_des_ - qd);
  } else {
    // Damping M(q) qd / T: every velocity mode of the arm decays with the same time constant T,
    // whatever the posture. (Per-joint damping M_ii / T, used before, is strongly anisotropic near
    // the shoulder singularity of the high observation pose: there a 5 cm circle drawn by hand
    // needed 130 N and came out tilted by 14 deg; now 76 N and 4 deg.) Explicit integration of
    // qdd = -qd / T is stable for dt < 2 T.
    const double T = std::max(cfg_.guiding_time_constant, 0.5 * dt + 1e-12);
    a_ = qd * (-1.0 / T);
  }
  dyn.inverse_dynamics(q, a_, tau);  // M(q) a + g(q)
  for (int i = 0; i < 7; ++i) tau[i] = std::clamp(tau[i], -tau_max_[i], tau_max_[i]);
}

}  // namespace world
