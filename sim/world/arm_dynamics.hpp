// Preallocated KDL evaluation of the arm's model terms for the controllers: M(q), g(q), TCP pose
// and Jacobian, on the robot model's chain (base -> TCP, tool inertia lumped). No allocation in update().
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

  // Mass matrix and gravity torques at q; update_gravity: the gravity torques alone (M kept).
  void update_dynamics(const Vector7d& q);
  void update_gravity(const Vector7d& q);
  const Matrix7d& M() const { return M_; }
  const Vector7d& g() const { return g_; }

  // The last q's pose is kept: the TCP pose is asked for several times per step (arrivals, the
  // operator, the recognizer) at the same q, and the same q gives the same pose bit for bit.
  Eigen::Isometry3d X_base_tcp(const Vector7d& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Matrix7d M_ = Matrix7d::Identity();
  Vector7d g_ = Vector7d::Zero();
  mutable Vector7d q_fk_ = Vector7d::Constant(std::numeric_limits<double>::quiet_NaN());  // NaN: never equal
  mutable Eigen::Isometry3d X_base_tcp_ = Eigen::Isometry3d::Identity();
};

}  // namespace world
