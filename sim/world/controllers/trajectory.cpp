#include "world/controllers/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace world {

JointTrajectory JointTrajectory::plan(const Vector7d& q0, const Vector7d& q1, const Vector7d& v_max,
                                      const Vector7d& a_max, double t0, double min_duration) {
  JointTrajectory tr;
  tr.q0 = q0;
  tr.q1 = q1;
  tr.t0 = t0;
  double T = min_duration;
  for (int i = 0; i < 7; ++i) {
    const double d = std::abs(q1[i] - q0[i]);
    T = std::max(T, 1.875 * d / v_max[i]);
    T = std::max(T, std::sqrt(5.7735 * d / a_max[i]));
  }
  tr.duration = T;
  return tr;
}

void JointTrajectory::eval(double t, Vector7d& q, Vector7d& qd, Vector7d& qdd) const {
  const double tau = duration > 0 ? std::clamp((t - t0) / duration, 0.0, 1.0) : 1.0;
  const double t2 = tau * tau, t3 = t2 * tau;
  const double s = t3 * (10 - 15 * tau + 6 * t2);
  const double sd = duration > 0 && tau < 1 ? 30 * t2 * (1 - tau) * (1 - tau) / duration : 0.0;
  const double sdd = duration > 0 && tau < 1 ? 60 * tau * (1 - tau) * (1 - 2 * tau) / (duration * duration) : 0.0;
  const Vector7d dq = q1 - q0;
  q = q0 + s * dq;
  qd = sd * dq;
  qdd = sdd * dq;
}

}  // namespace world
