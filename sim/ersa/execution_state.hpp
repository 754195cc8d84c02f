// What changes while a Program runs (the Program itself never does).
#pragma once

#include "ersa/program.hpp"

namespace ersa {

struct ExecutionState {
  StateId state = 0;
  // p_a: the pose the program last commanded (not the measured one), so relative loops do not
  // accumulate controller error. Starts as the robot's measured pose.
  Pose pose;
  PoseVariables variables;  // d_1..d_n; empty optional = not set
};

inline ExecutionState make_execution_state(const Program& program, const Pose& start_pose) {
  ExecutionState s;
  s.state = program.initial_state();
  s.pose = start_pose;
  s.variables.assign(static_cast<size_t>(std::max(0, program.variables())), std::nullopt);
  return s;
}

}  // namespace ersa
