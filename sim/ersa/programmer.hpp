// The programming system: applies the operator's commands (gestures and buttons) to a growing
// ERSA (docs/programming.md). The program under construction is plain data (ProgramSpec); an
// immutable Program is produced on demand. The robot and its camera are reached only through
// the engine's ports, so the same programmer could sit on a real robot.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "ersa/feedback.hpp"
#include "ersa/interpreter.hpp"
#include "ersa/loop_roll.hpp"
#include "ersa/ports.hpp"
#include "ersa/program.hpp"

namespace ersa {

struct Command {
  CommandKind kind = CommandKind::AbsoluteMove;
  // Moves: the TCP pose to record, i.e. the pose at the standstill before the gesture (the
  // gesture itself moves the arm). Empty: robot.current_pose().
  std::optional<Eigen::Isometry3d> X_world_tcp;
  // Link: centre of the drawn circle. Empty: the current TCP position.
  std::optional<Eigen::Vector3d> p_world_circle_center;
  // Name of the new state (Branch: of a new input sigma). Empty: automatic (s1, s2, ... / sigma1, ...).
  std::string label;
  // When the gesture or button happened. Empty: robot.now().
  std::optional<double> t;
  // Object-relative move given by pointing: the pending branch's object must lie on the tool's
  // approach axis (its z axis) at X_world_tcp, within ProgrammerConfig::point_max_miss_m.
  bool pointed = false;

  static Command make(CommandKind k, std::string label = {}) {
    Command c;
    c.kind = k;
    c.label = std::move(label);
    return c;
  }
  static Command at(CommandKind k, const Eigen::Isometry3d& X_world_tcp, std::string label = {}) {
    Command c = make(k, std::move(label));
    c.X_world_tcp = X_world_tcp;
    return c;
  }
  static Command link(const Eigen::Vector3d& p_world_circle_center) {
    Command c = make(CommandKind::Link);
    c.p_world_circle_center = p_world_circle_center;
    return c;
  }
};

struct CommandResult {
  bool applied = false;
  std::vector<FeedbackEvent> events;
  std::optional<RunResult> run;  // for Run
};

struct ProgrammerConfig {
  std::string program_name = "program";
  std::string initial_state_name = "start";
  std::string state_prefix = "s";      // automatic names s1, s2, ...
  std::string input_prefix = "sigma";  // automatic names sigma1, sigma2, ...
  // A new sigma: a cone around the bearing at which the object was seen, and a band of ranges
  // around its distance. 15 deg, not 20: from the observation pose it still covers the
  // whole arrival rectangle (corners at ~11 deg), and from the cross-check height the wrist camera
  // needs (TCP 0.24 m, below that the cube is cut by the image border) the neighbouring cross lies at
  // 19.9 deg, so 20 deg would catch it. See docs/semantics.md.
  double cone_half_angle_rad = ConeRegion{}.half_angle;
  // BRANCH considers only objects within this angle of the tool's approach axis (apex at the TCP):
  // the arrival rectangle's corners are ~12 deg off it from the observation pose, the neighbouring
  // cross ~24 deg from the cross-check pose.
  double branch_max_angle_rad = 18.0 * 3.14159265358979323846 / 180.0;
  double range_min_factor = 0.65;
  double range_max_factor = 1.4;
  // Link: states within this of the nearest one (to the circle's centre) are a tie and the lowest
  // state index wins. A hand cannot circle more precisely, and states taught by hand "at the same
  // place" (observe and dip_home) lie a few mm apart.
  double link_tie_tolerance_m = 0.015;
  // Save/Gripper/Branch record the pose the state was reached with, not the arm's; warn when the
  // arm has been guided further than this since (the motion is not in the program).
  double unrecorded_motion_m = 0.005;
  double unrecorded_motion_rad = 0.05;
  // RUN (stop_when_stuck is always set).
  RunOptions run = [] {
    RunOptions o;
    o.max_steps = 1000;
    o.time_limit = 300.0;  // s: nobody watches a test run loop for longer (a wrong link can make one endless)
    o.stop_when_stuck = true;
    return o;
  }();
  // UNDO of a GRIPPER command puts the robot back where the command was given (the program's state
  // is that pose). The operator may have guided the arm far away since; > 0: the robot goes up to
  // this height above the higher of the two poses, across, and down, instead of straight through
  // the cell holding what it holds (world z up). 0 (default for now): straight back. Not the default
  // yet because the virtual operator's repair rewind relies on the straight move (docs/programming.md).
  double undo_clearance_m = 0.0;
  // OBJECT by pointing (system.interface.object: point): how far the pending branch's object may
  // lie from the tool's approach axis. A hand aims a gripper 10 cm above a cube to a few mm; a
  // neighbouring object in the arrival rectangle lies at least a cube's width (4 cm) away.
  double point_max_miss_m = 0.03;
  // Restore-before-save warning: RESTORE of a pose variable that no path from the start saves.
  bool warn_restore_before_save = true;
  // Loops rolled from two demonstrated iterations (loop_roll.hpp): when they correspond.
  LoopRollConfig loop_roll;

  template <class V>
  void describe(V& v) {
    v("program_name", program_name, {.doc = "name written into the taught program"});
    v("initial_state_name", initial_state_name, {.doc = "name of the state created at the first sample"});
    v("state_prefix", state_prefix, {.doc = "automatic state names: prefix + number"});
    v("input_prefix", input_prefix, {.doc = "automatic input names: prefix + number"});
    v("cone_half_angle_rad", cone_half_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .max = 1.5, .doc = "half-angle of a new sigma's cone around the bearing the object was seen at"});
    v("branch_max_angle_rad", branch_max_angle_rad, {.unit = "rad", .min = 0, .min_open = true, .max = 1.5, .doc = "BRANCH considers only objects within this angle of the tool's approach axis"});
    v("range_min_factor", range_min_factor, {.min = 0, .max = 1, .doc = "a new sigma's range band starts at this times the seen distance"});
    v("range_max_factor", range_max_factor, {.min = 1, .max = 100, .doc = "... and ends at this times the seen distance"});
    v("link_tie_tolerance_m", link_tie_tolerance_m, {.unit = "m", .min = 0, .max = 0.5, .doc = "states this close to the nearest one (to a circle's centre) tie; the lowest index wins"});
    v("unrecorded_motion_m", unrecorded_motion_m, {.unit = "m", .min = 0, .doc = "warn when the arm was guided further than this since the state's pose was recorded"});
    v("unrecorded_motion_rad", unrecorded_motion_rad, {.unit = "rad", .min = 0, .doc = "... or turned further than this"});
    v("undo_clearance_m", undo_clearance_m, {.unit = "m", .min = 0, .max = 2, .doc = "UNDO of a GRIPPER moves the robot back over this height above the higher of the two poses (0: straight back)"});
    v("point_max_miss_m", point_max_miss_m, {.unit = "m", .min = 0, .min_open = true, .max = 1, .doc = "OBJECT by pointing: the pending branch's object lies at most this far from the tool's approach axis"});
    v("warn_restore_before_save", warn_restore_before_save, {.doc = "warn when a RESTORE uses a pose variable no path from the start has saved"});
    v("run", run, {.doc = "RUN while programming (stops at the first state with no transition for what is seen)"});
    v("loop_roll", loop_roll, {.doc = "loops rolled from two demonstrated iterations: when the last transitions taught repeat the ones before them (docs/programming.md)"});
  }
};

// The input a pending BRANCH gives the next transition, with what was seen.
struct PendingBranch {
  Input input;                               // a sigma or s0
  std::optional<Eigen::Isometry3d> X_world_object;  // p_b (folded to the sigma's reference yaw); empty for s0
  std::string object_class;
};

class Programmer {
 public:
  // Creates the initial state (config.initial_state_name) at the robot's current pose.
  Programmer(RobotPort& robot, PerceptionPort& perception, ProgrammerConfig config = {});

  CommandResult apply(const Command& command);
  CommandResult apply(CommandKind kind, std::string label = {}) { return apply(Command::make(kind, std::move(label))); }

  Program program() const { return Program(spec_); }
  const ProgramSpec& spec() const { return spec_; }
  StateId current_state() const { return current_; }
  // p_prev: the pose the current state was reached with (what relative moves are taught against).
  const Pose& state_pose() const { return p_prev_; }
  int active_variable() const { return k_; }   // k
  int variables() const { return spec_.variables; }  // n
  // The pose variables as they are while programming (set by Save, by a RUN's execution).
  const PoseVariables& variable_values() const { return d_; }
  const std::optional<PendingBranch>& pending() const { return pending_; }
  // The transitions taught one after the other since the last RUN, link or roll (each starting
  // where the one before ended): what loops are detected in.
  std::vector<TransitionId> demonstrated() const;
  // The loop the last transition completed (offered with loop_detected), which LOOP rolls.
  const std::optional<LoopCandidate>& loop_candidate() const { return loop_; }
  std::size_t undo_depth() const { return undo_.size(); }
  // Every event emitted so far, in order (undo does not remove events).
  const std::vector<FeedbackEvent>& feedback() const { return feedback_; }
  const ProgrammerConfig& config() const { return config_; }

  // Emits an event that did not come from a command (e.g. a recognized gesture).
  void emit(FeedbackEvent e) { feedback_.push_back(std::move(e)); }

 private:
  // One transition of the demonstration, with the tool state where it started (the rolled loop's
  // link carries the tool state of the state it leaves).
  struct DemoStep {
    TransitionId transition = -1;
    ToolState tool_at_from = ToolState::Open;
  };
  struct Snapshot {
    ProgramSpec spec;
    StateId current = 0;
    Pose p_prev;
    PoseVariables d;
    std::optional<PendingBranch> pending;
    int k = 1;
    std::vector<DemoStep> demo;
    std::optional<LoopCandidate> loop;
    std::set<std::vector<TransitionId>> offered;
  };
  struct UndoEntry {
    CommandKind kind;
    Snapshot before;
    Pose robot_before;  // to reverse what the robot did by itself (restore, gripper)
    std::string what;   // for the undo message
  };
  struct Ctx;

  Snapshot snapshot() const { return {spec_, current_, p_prev_, d_, pending_, k_, demo_, loop_, offered_}; }
  void restore_snapshot(const Snapshot& s);

  void move_command(Ctx& c);
  void save_command(Ctx& c);
  void restore_command(Ctx& c);
  void gripper_command(Ctx& c);
  void link_command(Ctx& c);
  void branch_command(Ctx& c);
  void variable_command(Ctx& c);
  void undo_command(Ctx& c);
  // Moves the robot back to `target` for an undo: over the clearance height when it is elsewhere.
  MoveOutcome move_back(Ctx& c, const Pose& target);
  void run_command(Ctx& c);
  void roll_loop_command(Ctx& c);

  // After a command that added one transition continuing the demonstration: look for a loop.
  void note_transition(Ctx& c, ToolState tool_at_from);

  // The input the next transition takes, or a refusal when it would make `current_` non-deterministic.
  bool check_determinism(Ctx& c, const Input& in);
  // Appends the transition (and, unless `to` is given, a new state); returns the state reached.
  StateId add_transition(Ctx& c, const Update& u, std::optional<StateId> to);
  std::string new_state_name(Ctx& c);
  void warn_unrecorded_motion(Ctx& c, const Pose& state_pose, StateId q, const Pose& robot_pose, const char* what);
  void warn_new_restore_diagnostics(Ctx& c, const Program& before);
  std::string state_name(StateId q) const;
  std::string input_name(const Input& in) const;

  RobotPort& robot_;
  PerceptionPort& perception_;
  ProgrammerConfig config_;

  ProgramSpec spec_;
  StateId current_ = 0;
  Pose p_prev_;
  PoseVariables d_;
  std::optional<PendingBranch> pending_;
  int k_ = 1;
  std::vector<DemoStep> demo_;
  std::optional<LoopCandidate> loop_;
  std::set<std::vector<TransitionId>> offered_;  // candidates already offered (first then second ids)

  std::vector<UndoEntry> undo_;
  std::vector<FeedbackEvent> feedback_;
};

}  // namespace ersa
