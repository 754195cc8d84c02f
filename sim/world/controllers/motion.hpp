// Blocking motions in simulated time (the RobotPort's move_to): inverse kinematics to the
// target nearest the current configuration, a synchronised min-jerk joint motion within the
// velocity/acceleration limits, tracked by computed torque, then a check that the TCP arrived.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace world {

class World;

enum class MoveStatus { Reached, Unreachable, Collision, Timeout };
const char* to_string(MoveStatus s);

struct MoveOptions {
  double speed_fraction = 0.5;       // of each joint's velocity limit
  double max_tcp_speed = 0.0;        // m/s peak along the straight line; 0: no Cartesian limit
  double position_tolerance = 1e-3;  // m
  double orientation_tolerance = 0.5 * 3.14159265358979323846 / 180.0;  // rad
  double settle_timeout = 2.0;       // s after the planned end before giving up
  double collision_force = 2.0;      // N: contact with table/container, or a non-pad contact with an object
  bool stop_on_collision = true;
};

struct MoveResult {
  MoveStatus status = MoveStatus::Timeout;
  double position_error = 0.0, orientation_error = 0.0;  // at the end
  double duration = 0.0;                                  // simulated seconds spent
  std::string message;
};

MoveResult move_to(World& world, const Eigen::Isometry3d& X_world_tcp_target, const MoveOptions& options = {});

// Close or open the gripper and wait until the fingers stop (or `timeout`). Returns true when,
// closing, an object is held between the pads; opening, when fully open.
bool actuate_gripper(World& world, bool close, double timeout = 2.0);

}  // namespace world
