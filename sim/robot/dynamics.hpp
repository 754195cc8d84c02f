// Rigid-body dynamics of the arm (KDL::ChainDynParam, gravity -9.81 m/s^2 along base z).
// The fingers (at q = 0; their combined COM does not move since they move symmetrically) and the
// camera are lumped into the chain, so gravity torques include the whole tool. No payload.
#pragma once

#include "robot/robot_data.hpp"
#include "robot/robot_model.hpp"

namespace ersa::robot {

// Joint torques that hold the arm still against gravity (tau = dV/dq).
Vector7d gravity_torques(const RobotModel& model, RobotData& data, const Vector7d& q);
// Joint-space mass matrix M(q).
Matrix7d mass_matrix(const RobotModel& model, RobotData& data, const Vector7d& q);
// Coriolis and centrifugal torques C(q, qd) qd.
Vector7d coriolis_torques(const RobotModel& model, RobotData& data, const Vector7d& q, const Vector7d& qd);

}  // namespace ersa::robot
