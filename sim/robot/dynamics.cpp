#include "robot/dynamics.hpp"

namespace ersa::robot {

namespace {
void load(KDL::JntArray& out, const Vector7d& q) {
  for (int k = 0; k < 7; ++k) out(k) = q[k];
}
}  // namespace

Vector7d gravity_torques(const RobotModel&, RobotData& data, const Vector7d& q) {
  load(data.q, q);
  data.dynamics.JntToGravity(data.q, data.tau);
  return data.tau.data;
}

Matrix7d mass_matrix(const RobotModel&, RobotData& data, const Vector7d& q) {
  load(data.q, q);
  data.dynamics.JntToMass(data.q, data.M);
  return data.M.data;
}

Vector7d coriolis_torques(const RobotModel&, RobotData& data, const Vector7d& q, const Vector7d& qd) {
  load(data.q, q);
  load(data.qd, qd);
  data.dynamics.JntToCoriolis(data.q, data.qd, data.tau);
  return data.tau.data;
}

}  // namespace ersa::robot
