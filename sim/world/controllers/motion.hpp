// Blocking motions in simulated time (the RobotPort's move_to): inverse kinematics to the
// target nearest the current configuration, a synchronised min-jerk joint motion within the
// velocity/acceleration limits, tracked by computed torque, then a check that the TCP arrived.
#pragma once

#include "ersa/fields.hpp"
#include <Eigen/Geometry>
#include <functional>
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
  // Called after every physics step of the motion (observers such as the study's task checker).
  std::function<void(const World&)> on_step;
  // move_linear only: peak angular TCP speed (rad/s) and waypoint spacing of the IK path.
  double max_tcp_angular_speed = 0.5;
  double linear_waypoint_spacing = 0.002;  // m (and 0.01 rad)

  template <class V>
  void describe(V& v) {
    v("speed_fraction", speed_fraction, {.min = 0, .min_open = true, .max = 1, .doc = "of each joint's velocity limit"});
    v("max_tcp_speed", max_tcp_speed, {.unit = "m/s", .min = 0, .max = 2, .doc = "peak speed along a straight line; 0: no Cartesian limit"});
    v("position_tolerance", position_tolerance, {.unit = "m", .min = 0, .min_open = true, .max = 0.1, .doc = "a move has reached its target within this"});
    v("orientation_tolerance", orientation_tolerance, {.unit = "rad", .min = 0, .min_open = true, .max = 0.5, .doc = "... and within this angle"});
    v("settle_timeout", settle_timeout, {.unit = "s", .min = 0, .max = 60, .doc = "time after the planned end before giving up (timeout)"});
    v("collision_force", collision_force, {.unit = "N", .min = 0, .min_open = true, .doc = "contact with table/container, or a non-pad contact with an object, above this is a collision"});
    v("stop_on_collision", stop_on_collision, {.doc = "a collision ends the move"});
    v("max_tcp_angular_speed", max_tcp_angular_speed, {.unit = "rad/s", .min = 0, .min_open = true, .max = 10, .doc = "straight lines: peak angular TCP speed"});
    v("linear_waypoint_spacing", linear_waypoint_spacing, {.unit = "m", .min = 1e-4, .max = 0.1, .doc = "straight lines: IK waypoint spacing"});
  }
};

struct MoveResult {
  MoveStatus status = MoveStatus::Timeout;
  double position_error = 0.0, orientation_error = 0.0;  // at the end
  double duration = 0.0;                                  // simulated seconds spent
  std::string message;
};

MoveResult move_to(World& world, const Eigen::Isometry3d& X_world_tcp_target, const MoveOptions& options = {});

// Cartesian straight line from the current TCP pose to the target (position linear, orientation
// slerp), with a min-jerk timing along the line; max_tcp_speed is its peak speed (0: 0.1 m/s).
// The line is solved by IK at waypoints (each seeded by the previous one) before the arm moves:
// unreachable when a waypoint has no solution or the joint path jumps (no motion then). The
// controller holds the moving setpoint, so the TCP lags a little behind along the line.
MoveResult move_linear(World& world, const Eigen::Isometry3d& X_world_tcp_target, const MoveOptions& options = {});

// Close or open the gripper and wait until the fingers stop (or `timeout`). Returns true when,
// closing, an object is held between the pads; opening, when fully open.
bool actuate_gripper(World& world, bool close, double timeout = 2.0);
bool actuate_gripper(World& world, bool close, double timeout, const std::function<void(const World&)>& on_step);

}  // namespace world
