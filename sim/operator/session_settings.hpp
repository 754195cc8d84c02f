// The settings of the system a participant programs (the `system:` section of the run
// configuration as far as a programming session uses it): recognizer and programmer, how the
// cell's robot port moves, and the wrist-camera perception. The virtual operator makes its
// gestures against the same recognizer settings (gesture_motion.hpp, GestureLimits).
#pragma once

#include "cell/cell_perception.hpp"
#include "operator/programming_session.hpp"
#include "world/cell_robot_port.hpp"

namespace ersa::op {

struct SessionSettings {
  ProgrammingSessionConfig session;
  world::CellRobotPortConfig motion;
  cell::CellPerceptionConfig perception;  // its seed is set per session
};

}  // namespace ersa::op
