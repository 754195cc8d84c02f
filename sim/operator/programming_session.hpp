// The programming-session pipeline (docs/operator.md): joint-state samples and button presses
// in, recognizer -> Programmer, feedback events out. The same code serves the live virtual
// operator and `ersa program` replay of a session log, so a replay rebuilds the same program.
//
// The engine sees only what a real robot gives it: joint angles (TCP by forward kinematics) and
// buttons. The robot port and perception port are the cell's; commands that make the robot move
// by itself (restore, gripper, run, undo of those) break the joint stream's continuity, so the
// recognizer restarts after them (the next gesture needs a standstill first, as always).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ersa/interface.hpp"
#include "ersa/program_history.hpp"
#include "ersa/programmer.hpp"
#include "ersa/recognizer.hpp"
#include "ersa/session_log.hpp"
#include "robot/robot_data.hpp"
#include "robot/robot_model.hpp"

namespace ersa::op {

struct ProgrammingSessionConfig {
  RecognizerConfig recognizer;
  ProgrammerConfig programmer;
  Interface interface;  // which gestures and buttons give the commands (the paper's by default)
};

class ProgrammingSession {
 public:
  // `robot` and `perception` must outlive the session. The Programmer (and its initial state)
  // is created at the first sample, at that sample's pose.
  ProgrammingSession(RobotPort& robot, PerceptionPort& perception, const robot::RobotModel& model,
                     const Eigen::Isometry3d& X_world_base, ProgrammingSessionConfig config = {});
  ~ProgrammingSession();

  // Feeds one joint-state sample; returns the feedback events it caused (recognized gestures
  // and the commands they applied).
  std::vector<FeedbackEvent> on_sample(const session::Sample& s);
  // A keypad button at time t (after the samples up to t): by its session-log name (an unknown
  // name gives an unknown_button warning, a button whose command the interface gives by gesture
  // a button_not_in_interface warning), or by the command it gives.
  std::vector<FeedbackEvent> on_button(const std::string& button, double t);
  std::vector<FeedbackEvent> on_button(CommandKind command, double t);
  // End of the stream (a motion still running is plain guiding).
  std::vector<FeedbackEvent> finish();

  bool started() const { return programmer_ != nullptr; }
  Programmer& programmer() { return *programmer_; }
  const Programmer& programmer() const { return *programmer_; }
  const std::vector<GestureEvent>& gestures() const { return gestures_; }  // every recognizer event
  const GestureRecognizer& recognizer() const { return recognizer_; }
  // Every feedback event so far (the programmer's, in order).
  const std::vector<FeedbackEvent>& feedback() const;
  // The program after each command that changed it (the first: the initial state at the first
  // sample), for DIR/programs.jsonl and a replay's diagram at time t.
  const std::vector<ProgramVersion>& program_versions() const { return versions_; }

 private:
  class SampledRobot;
  std::vector<FeedbackEvent> take_new();
  void after_command(const Command& c, const CommandResult& r);

  RobotPort& robot_;
  PerceptionPort& perception_;
  const robot::RobotModel& model_;
  robot::RobotData data_;
  Eigen::Isometry3d X_world_base_;
  ProgrammingSessionConfig config_;
  std::unique_ptr<SampledRobot> sampled_;
  GestureRecognizer recognizer_;
  std::unique_ptr<Programmer> programmer_;
  std::vector<GestureEvent> gestures_;
  std::vector<ProgramVersion> versions_;
  std::size_t feedback_seen_ = 0;
  static const std::vector<FeedbackEvent> kEmpty;
};

}  // namespace ersa::op
