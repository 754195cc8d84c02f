// Replays a session log in the cell (`ersa program`): the arm tracks the recorded joint angles
// (computed-torque hold on each sample), buttons are pressed at their times, perception is the
// wrist camera's; the ProgrammingSession rebuilds the program from the joint stream alone.
#pragma once

#include <string>
#include <vector>

#include "ersa/expected.hpp"
#include "ersa/program.hpp"
#include "ersa/programmer.hpp"
#include "ersa/session_log.hpp"
#include "operator/session_settings.hpp"
#include "world/physics_faults.hpp"
#include "world/scenario.hpp"

namespace ersa::op {

struct ReplayResult {
  Program program;
  std::vector<FeedbackEvent> feedback;
  int samples = 0, buttons = 0, gestures = 0;
  double sim_time_s = 0;
  std::vector<world::PhysicsFaultEntry> physics_faults;  // of the replay's world
};

Expected<ReplayResult> replay_session(const session::SessionLog& log, const world::Scenario& scenario,
                                      const SessionSettings& settings = {});

// Writes program.json, program.dot and feedback.jsonl into dir (created if missing).
Expected<bool> write_program_outputs(const std::string& dir, const Program& program,
                                     const std::vector<FeedbackEvent>& feedback);

}  // namespace ersa::op
