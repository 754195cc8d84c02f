// Joint-space point-to-point motion: a minimum-jerk (quintic) profile, synchronised over the
// joints, with the duration chosen so no joint exceeds its velocity or acceleration limit.
#pragma once

#include "robot/robot_model.hpp"

namespace world {

using ersa::robot::Vector7d;

struct JointTrajectory {
  Vector7d q0 = Vector7d::Zero(), q1 = Vector7d::Zero();
  double t0 = 0.0, duration = 0.0;

  // Peak speed of the min-jerk profile is 1.875 dq/T and peak acceleration 5.7735 dq/T^2.
  static JointTrajectory plan(const Vector7d& q0, const Vector7d& q1, const Vector7d& v_max,
                              const Vector7d& a_max, double t0, double min_duration = 0.05);
  // Desired position, velocity and acceleration at time t (held at the ends).
  void eval(double t, Vector7d& q, Vector7d& qd, Vector7d& qdd) const;
  double t_end() const { return t0 + duration; }
};

}  // namespace world
