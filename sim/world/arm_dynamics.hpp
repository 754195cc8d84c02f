// Preallocated KDL evaluation of the arm's model terms for the controllers: inverse dynamics at
// rest, tau = M(q) qdd + g(q), and the TCP pose, on the robot model's chain (base -> TCP, tool
// inertia lumped). No allocation per call.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <memory>

#include "robot/robot_model.hpp"

namespace world {

using ersa::robot::Matrix7d;
using ersa::robot::Vector7d;

class ArmDynamics {
 public:
  ArmDynamics(const ersa::robot::RobotModel& model, const Eigen::Vector3d& gravity_base);
  ~ArmDynamics();
  ArmDynamics(const ArmDynamics&) = delete;
  ArmDynamics& operator=(const ArmDynamics&) = delete;

  // tau = M(q) qdd + g(q): one recursive Newton-Euler pass with qd = 0 (so no Coriolis terms).
  // The controllers need M(q) only times an acceleration, so the mass matrix is never formed.
  void inverse_dynamics(const Vector7d& q, const Vector7d& qdd, Vector7d& tau) const;

  // The last q's pose is kept: the TCP pose is asked for several times per step (arrivals, the
  // operator, the recognizer) at the same q, and the same q gives the same pose bit for bit.
  Eigen::Isometry3d X_base_tcp(const Vector7d& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable Vector7d q_fk_ = Vector7d::Constant(std::numeric_limits<double>::quiet_NaN());  // NaN: never equal
  mutable Eigen::Isometry3d X_base_tcp_ = Eigen::Isometry3d::Identity();
};

}  // namespace world
