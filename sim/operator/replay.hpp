// Replays a session log in the cell (`ersa program`): the arm tracks the recorded joint angles
// (computed-torque hold on each sample), buttons are pressed at their times, perception is the
// wrist camera's; the ProgrammingSession rebuilds the program from the joint stream alone.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ersa/expected.hpp"
#include "ersa/program.hpp"
#include "ersa/program_history.hpp"
#include "ersa/programmer.hpp"
#include "ersa/session_log.hpp"
#include "operator/session_settings.hpp"
#include "world/physics_faults.hpp"
#include "task/scenario.hpp"

namespace ersa::op {

struct ReplayResult {
  Program program;
  std::vector<FeedbackEvent> feedback;
  std::vector<ProgramVersion> program_versions;
  int samples = 0, buttons = 0, gestures = 0;
  double sim_time_s = 0;
  std::vector<world::PhysicsFaultEntry> physics_faults;  // of the replay's world
};

struct ReplayOptions {
  // > 0: record the replayed cell (joint trajectory, object poses) to motion_path at this rate
  // (docs/formats/motion.md), so `ersa replay DIR` can show the replay.
  double motion_rate_hz = 0.0;
  std::string motion_path;
  // Called after each sample with the sample's time and the log's last time (progress output).
  std::function<void(double t, double t_end)> progress;
};

Expected<ReplayResult> replay_session(const session::SessionLog& log, const task::Scenario& scenario,
                                      const SessionSettings& settings = {}, const ReplayOptions& options = {});

// Writes program.json, program.dot, feedback.jsonl and (when given) programs.jsonl into dir
// (created if missing).
Expected<bool> write_program_outputs(const std::string& dir, const Program& program,
                                     const std::vector<FeedbackEvent>& feedback,
                                     const std::vector<ProgramVersion>& versions = {});

}  // namespace ersa::op
