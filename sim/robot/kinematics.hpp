// Forward kinematics and the TCP Jacobian (free functions over RobotModel + RobotData).
// Frames are relative to the robot base link (lwr_base); compose with X_world_base yourself.
#pragma once

#include "robot/robot_data.hpp"
#include "robot/robot_model.hpp"

namespace ersa::robot {

Eigen::Isometry3d X_base_flange(const RobotModel& model, RobotData& data, const Vector7d& q);
Eigen::Isometry3d X_base_tcp(const RobotModel& model, RobotData& data, const Vector7d& q);
Eigen::Isometry3d X_base_camera(const RobotModel& model, RobotData& data, const Vector7d& q);

// Geometric Jacobian at the TCP origin, in base axes: rows 0-2 linear velocity, 3-5 angular.
void tcp_jacobian(const RobotModel& model, RobotData& data, const Vector7d& q, Matrix67d& J_base_tcp);

// X_base_link for every link (data.X_base_link, indexed like model.links()), with the arm at q
// and each finger joint at `finger` (m, per finger; mimic joints follow their leader).
// Pure Eigen tree walk, independent of KDL.
void link_poses(const RobotModel& model, RobotData& data, const Vector7d& q, double finger);

// Pose error of X relative to X_target: translation (m) and rotation angle (rad).
struct PoseError {
  double position = 0.0;
  double orientation = 0.0;
};
PoseError pose_error(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_target);

}  // namespace ersa::robot
