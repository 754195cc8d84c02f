// The only way the engine touches a robot and its sensors. sim/ implements these for the Bullet
// cell; a real robot driver could implement them too.
#pragma once

#include <string>
#include <string_view>

#include "ersa/detection.hpp"
#include "ersa/pose.hpp"

namespace ersa {

enum class MoveOutcome { Reached, Unreachable, Collision, Timeout };
std::string_view to_string(MoveOutcome m);

class RobotPort {
 public:
  virtual ~RobotPort() = default;
  virtual Pose current_pose() const = 0;
  // Moves the TCP to target.X_world_tcp, then sets the tool to target.tool (waiting for the
  // gripper). Blocks in the robot's (simulated) time.
  virtual MoveOutcome move_to(const Pose& target) = 0;
  virtual double now() const = 0;                // s
  virtual void wait(double seconds) = 0;         // let time pass (objects may arrive)
  // Non-empty when the robot (or its simulation) cannot go on: a physics fault in the cell, an
  // emergency stop on a real robot. The run then ends as physics_fault with this message.
  virtual std::string fault() const { return {}; }
};

class PerceptionPort {
 public:
  virtual ~PerceptionPort() = default;
  virtual PerceptionResult perceive() = 0;
};

}  // namespace ersa
