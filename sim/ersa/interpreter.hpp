// Executing an ERSA: choose a transition by delta, apply u, move the robot.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ersa/execution_state.hpp"
#include "ersa/fields.hpp"
#include "ersa/ports.hpp"
#include "ersa/program.hpp"

namespace ersa {

struct Selection {
  enum class Kind { Fire, Wait, Final };
  Kind kind = Kind::Wait;
  TransitionId transition = -1;
  std::optional<Eigen::Isometry3d> X_world_object;  // p_b of the matched detection (folded yaw)
  int detection = -1;                               // index of that detection
};

// True when q has a transition other than epsilon, i.e. choosing needs a perception result.
bool needs_perception(const Program& program, StateId q);

// delta: epsilon first; else the first sigma in Sigma order whose conditions all match distinct,
// non-partial detections; else s0 if defined; else wait. A state without transitions is final.
// `perception` may be null only when !needs_perception(program, q).
Selection select_transition(const Program& program, StateId q, const PerceptionResult* perception);

// Does sigma match? On success returns the index of the detection bound to its first condition.
std::optional<int> match_input(const BranchInput& sigma, const PerceptionResult& perception);

// Folds the object's yaw by its symmetry to the representative nearest reference_yaw (a full
// symmetry takes reference_yaw itself). Rotates about world z, so it assumes an upright object.
Eigen::Isometry3d fold_object_yaw(const Eigen::Isometry3d& X_world_object, double symmetry_angle,
                                  double reference_yaw);

enum class RunEnd { Final, Idle, Stuck, StepLimit, TimeLimit, ProgramError, MoveFailed, PhysicsFault };
std::string_view to_string(RunEnd e);

struct RunOptions {
  double idle_timeout = 30.0;      // s of waiting without any transition firing -> "idle"
  double perceive_interval = 0.5;  // s between re-perceptions while waiting
  int max_steps = 10000;
  double time_limit = std::numeric_limits<double>::infinity();  // s of robot time since start
  // RUN while programming: stop at the first state that has no transition for what is seen.
  bool stop_when_stuck = false;

  template <class V>
  void describe(V& v) {
    v("idle_timeout", idle_timeout, {.unit = "s", .min = 0, .min_open = true, .max = 1e6, .doc = "waiting this long without a transition firing ends the run as idle"});
    v("perceive_interval", perceive_interval, {.unit = "s", .min = 0.001, .max = 60, .doc = "time between re-perceptions while waiting"});
    v("max_steps", max_steps, {.min = 1, .max = 10000000, .doc = "transitions before the run ends (step_limit)"});
    v("time_limit", time_limit, {.unit = "s", .min = 0, .min_open = true, .infinite_ok = true, .doc = "robot time since the start before the run ends (time_limit)"});
    v("stop_when_stuck", stop_when_stuck, {.doc = "stop at the first state with no transition for what is seen"});
  }
};

struct StepRecord {
  int step = 0;
  double t = 0.0;  // robot time when the transition fired
  StateId from = -1;
  StateId to = -1;
  TransitionId transition = -1;
  Input input;
  UpdateKind update = UpdateKind::Relative;
  Pose target;                                      // pose after u (the robot's goal)
  std::optional<Eigen::Isometry3d> X_world_object;  // p_b
  bool moved = false;
  MoveOutcome outcome = MoveOutcome::Reached;
};

struct RunResult {
  RunEnd end = RunEnd::Final;
  std::string message;
  std::vector<StepRecord> trace;
};

// One transition: applies u to the execution state and moves the robot. Returns the record;
// an update error (restore of an unset variable) is returned as an Error.
Expected<StepRecord> fire_transition(const Program& program, ExecutionState& state, const Selection& selection,
                                     RobotPort& robot);

RunResult run(const Program& program, ExecutionState& state, RobotPort& robot, PerceptionPort& perception,
              const RunOptions& options = {}, const std::function<void(const StepRecord&)>& on_step = {});

}  // namespace ersa
