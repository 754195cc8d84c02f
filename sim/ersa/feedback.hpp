// The programmer's command kinds and the feedback events it gives (docs/programming.md). One
// table names every command (feedback codes, session-log buttons, messages); every event carries
// one declared payload struct, chosen by its kind and code, so feedback.jsonl, the training page
// and every reader (virtual operator, training session, tutorial) see the same typed fields.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "ersa/expected.hpp"
#include "ersa/fields.hpp"
#include "ersa/interpreter.hpp"
#include "ersa/ports.hpp"
#include "ersa/pose.hpp"
#include "ersa/recognizer.hpp"
#include "ersa/update.hpp"

namespace ersa {

enum class CommandKind {
  AbsoluteMove,        // pin down
  RelativeMove,        // pin up
  ObjectRelativeMove,  // button OBJECT
  Save,                // twist clockwise and back
  Restore,             // twist counter-clockwise and back
  Gripper,             // button GRIPPER
  Link,                // circle in a horizontal plane
  Branch,              // button BRANCH
  Variable,            // button VARIABLE
  Undo,                // button UNDO
  Run,                 // button RUN
  RollLoop,            // button LOOP: roll the loop detected in the last two iterations taught
};

// Every command's names: in JSON and feedback codes, on the keypad (session logs, the training
// page; none for the gesture commands), and in the paper's words for messages.
struct CommandNames {
  CommandKind kind;
  const char* name;
  const char* button;  // "" when a gesture gives the command
  const char* spoken;
};
inline constexpr CommandNames kCommands[] = {
    {CommandKind::AbsoluteMove, "absolute_move", "", "absolute move"},
    {CommandKind::RelativeMove, "relative_move", "", "relative move"},
    {CommandKind::ObjectRelativeMove, "object_relative_move", "OBJECT", "move relative to the object"},
    {CommandKind::Save, "save", "", "save"},
    {CommandKind::Restore, "restore", "", "restore"},
    {CommandKind::Gripper, "gripper", "GRIPPER", "gripper"},
    {CommandKind::Link, "link", "", "link"},
    {CommandKind::Branch, "branch", "BRANCH", "branch"},
    {CommandKind::Variable, "variable", "VARIABLE", "variable"},
    {CommandKind::Undo, "undo", "UNDO", "undo"},
    {CommandKind::Run, "run", "RUN", "run"},
    {CommandKind::RollLoop, "roll_loop", "LOOP", "roll loop"},
};

constexpr auto enum_table(CommandKind) {
  std::array<std::pair<CommandKind, const char*>, std::size(kCommands)> t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = {kCommands[i].kind, kCommands[i].name};
  return t;
}
std::string_view to_string(CommandKind k);  // absolute_move, relative_move, object_relative_move, ...
std::optional<CommandKind> command_kind_from_string(std::string_view s);
std::string_view button_name(CommandKind k);  // OBJECT, GRIPPER, ...; empty for a gesture's command
std::optional<CommandKind> command_kind_from_button(std::string_view button);
// The keypad's buttons in the table's order: OBJECT, GRIPPER, BRANCH, VARIABLE, UNDO, RUN, LOOP.
const std::vector<std::string>& button_names();

enum class FeedbackKind {
  Applied,  // a command changed the program or the programming state
  Warning,  // applied, but something is probably wrong
  Refused,  // not applied; nothing changed
  Run,      // a RUN finished (data: end, steps)
  Gesture,  // a gesture was recognized or nearly made (see programmer_gestures.hpp)
  Offer,    // the system proposes something the operator may confirm (loop_detected: press LOOP)
};
constexpr auto enum_table(FeedbackKind) {
  return std::array{std::pair{FeedbackKind::Applied, "applied"}, std::pair{FeedbackKind::Warning, "warning"},
                    std::pair{FeedbackKind::Refused, "refused"}, std::pair{FeedbackKind::Run, "run"},
                    std::pair{FeedbackKind::Gesture, "gesture"}, std::pair{FeedbackKind::Offer, "offer"}};
}
std::string_view to_string(FeedbackKind k);  // applied, warning, refused, run, gesture, offer

// The engine's other enums in payload fields, named by their own to_string.
namespace detail {
template <auto... values>
auto names_by_to_string() {
  return std::array{std::pair{values, to_string(values).data()}...};
}
}  // namespace detail
inline auto enum_table(UpdateKind) {
  return detail::names_by_to_string<UpdateKind::Absolute, UpdateKind::Relative, UpdateKind::RelativeToObject,
                                    UpdateKind::Save, UpdateKind::Restore>();
}
inline auto enum_table(ToolState) { return detail::names_by_to_string<ToolState::Open, ToolState::Closed>(); }
inline auto enum_table(MoveOutcome) {
  return detail::names_by_to_string<MoveOutcome::Reached, MoveOutcome::Unreachable, MoveOutcome::Collision,
                                    MoveOutcome::Timeout>();
}
inline auto enum_table(RunEnd) {
  return detail::names_by_to_string<RunEnd::Final, RunEnd::Idle, RunEnd::Stuck, RunEnd::StepLimit, RunEnd::TimeLimit,
                                    RunEnd::ProgramError, RunEnd::MoveFailed, RunEnd::PhysicsFault>();
}
inline auto enum_table(GestureKind) {
  return detail::names_by_to_string<GestureKind::Guiding, GestureKind::PinDown, GestureKind::PinUp,
                                    GestureKind::TwistCw, GestureKind::TwistCcw, GestureKind::Circle,
                                    GestureKind::Point, GestureKind::LiftTwice, GestureKind::TapTwice,
                                    GestureKind::Wiggle>();
}
inline auto enum_table(SegmentVerdict) {
  return detail::names_by_to_string<SegmentVerdict::Gesture, SegmentVerdict::Rejected, SegmentVerdict::Guiding>();
}

// Stable codes of warnings and refusals (documented in docs/programming.md).
namespace feedback {
// warnings
inline constexpr const char* kRestoreNotSaved = "restore_before_save";
inline constexpr const char* kVariableNotSet = "variable_not_set";
inline constexpr const char* kUnrecordedMotion = "unrecorded_motion";
inline constexpr const char* kPartialIgnored = "partial_detection_ignored";
inline constexpr const char* kBranchWillConflict = "branch_will_conflict";
inline constexpr const char* kPendingDropped = "pending_branch_dropped";
inline constexpr const char* kRunError = "run_error";
inline constexpr const char* kUnknownButton = "unknown_button";
inline constexpr const char* kButtonNotInInterface = "button_not_in_interface";  // its command is a gesture here
// offers
inline constexpr const char* kLoopDetected = "loop_detected";
// refusals
inline constexpr const char* kNoObjectBranch = "no_object_branch";
inline constexpr const char* kNotPointedAt = "not_pointed_at";  // OBJECT by pointing: the object is off the approach axis
inline constexpr const char* kEpsilonBesideInput = "nondeterministic_epsilon";
inline constexpr const char* kDuplicateInput = "nondeterministic_duplicate_input";
inline constexpr const char* kNoLinkTarget = "no_link_target";
inline constexpr const char* kNothingToUndo = "nothing_to_undo";
inline constexpr const char* kMoveFailed = "move_failed";
inline constexpr const char* kDuplicateName = "duplicate_name";
inline constexpr const char* kNoLoopCandidate = "no_loop_candidate";
}  // namespace feedback

// ---------------------------------------------------------------------------------------------
// Payloads: the event's `data`. State and input names are the program's (`epsilon`, `s0`, a
// sigma's name); positions are world-frame metres.

// A warning or refusal that says nothing beyond its code and message.
struct CommandNote {
  CommandKind command = CommandKind::AbsoluteMove;
  bool operator==(const CommandNote&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "the command that gave the event"});
  }
};

// Applied: a transition taught (absolute, relative and object-relative moves, save, restore,
// gripper, link).
struct TransitionTaught {
  CommandKind command = CommandKind::AbsoluteMove;
  std::string from{}, to{}, input{};
  UpdateKind update = UpdateKind::Absolute;
  int transition = -1;
  std::optional<int> variable{};  // save, restore
  std::optional<bool> moved{};  // restore
  std::optional<ToolState> tool{};  // gripper
  std::optional<double> distance_m{};  // link
  std::optional<std::array<double, 3>> position{};  // moves
  std::optional<std::array<double, 3>> circle_center{};  // link
  bool operator==(const TransitionTaught&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "the command that taught the transition"});
    v("from", from, {.doc = "state it leaves"});
    v("to", to, {.doc = "state it reaches (new, or the link's target)"});
    v("input", input, {.doc = "input it requires"});
    v("update", update, {.doc = "kind of its update"});
    v("transition", transition, {.min = 0, .doc = "its index in the program"});
    v("variable", variable, {.min = 1, .doc = "save, restore: the pose variable"});
    v("moved", moved, {.doc = "restore: the robot moved to the variable's pose"});
    v("tool", tool, {.doc = "gripper: the tool state it sets"});
    v("distance_m", distance_m, {.unit = "m", .min = 0, .doc = "link: the target state from the circle's centre"});
    v("position", position, {.unit = "m", .doc = "moves: the TCP position recorded"});
    v("circle_center", circle_center, {.unit = "m", .doc = "link: the circle's centre"});
  }
};

// Applied: BRANCH took an input for the next transition.
struct BranchTaken {
  CommandKind command = CommandKind::Branch;
  std::string state{};
  int detections = 0;
  int ignored_off_axis = 0;
  std::string input{};
  bool new_input = false;
  std::optional<std::string> object_class{};  // an object was seen
  std::optional<std::array<double, 3>> object_position{};  // an object was seen
  std::optional<double> range_m{};  // a new input
  std::optional<std::array<double, 3>> bearing_camera{};  // a new input
  bool operator==(const BranchTaken&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "branch"});
    v("state", state, {.doc = "state the branch is pending in"});
    v("detections", detections, {.min = 0, .doc = "objects the wrist camera reported"});
    v("ignored_off_axis", ignored_off_axis, {.min = 0, .doc = "of them, farther off the approach axis than branch_max_angle_rad"});
    v("input", input, {.doc = "input the next transition requires"});
    v("new_input", new_input, {.doc = "the input was created by this branch"});
    v("object_class", object_class, {.doc = "class of the object branched on"});
    v("object_position", object_position, {.unit = "m", .doc = "where it was seen"});
    v("range_m", range_m, {.unit = "m", .min = 0, .doc = "new input: distance from the camera it was seen at"});
    v("bearing_camera", bearing_camera, {.doc = "new input: unit bearing in the camera frame"});
  }
};

// Applied: VARIABLE selected the active pose variable.
struct VariableSelected {
  CommandKind command = CommandKind::Variable;
  int variable = 1;
  int variables = 0;
  bool operator==(const VariableSelected&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "variable"});
    v("variable", variable, {.min = 1, .doc = "the active pose variable k"});
    v("variables", variables, {.min = 0, .doc = "pose variables the program has (n)"});
  }
};

// Applied: UNDO took the last command back.
struct UndoDone {
  CommandKind command = CommandKind::Undo;
  CommandKind undone = CommandKind::AbsoluteMove;
  std::string state{}, was{};
  int removed_states = 0;
  int removed_transitions = 0;
  bool robot_moved = false;
  bool operator==(const UndoDone&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "undo"});
    v("undone", undone, {.doc = "the command taken back"});
    v("state", state, {.doc = "state programming continues in"});
    v("was", was, {.doc = "state before the undo"});
    v("removed_states", removed_states, {.min = 0, .doc = "states removed"});
    v("removed_transitions", removed_transitions, {.min = 0, .doc = "transitions removed"});
    v("robot_moved", robot_moved, {.doc = "the robot moved back by itself"});
  }
};

// Applied: LOOP rolled the two demonstrated iterations into a loop.
struct LoopRolled {
  CommandKind command = CommandKind::RollLoop;
  std::string from{}, to{};
  int k = 1;
  std::vector<std::string> removed_states{};
  int removed_inputs = 0;
  int transition = -1;
  std::string was{};
  UpdateKind update = UpdateKind::Relative;
  bool operator==(const LoopRolled&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "roll_loop"});
    v("from", from, {.doc = "state the new link leaves (the first iteration's end)"});
    v("to", to, {.doc = "state it links back to (the loop's start)"});
    v("k", k, {.min = 1, .doc = "transitions in the loop body"});
    v("removed_states", removed_states, {.doc = "the second iteration's states, removed"});
    v("removed_inputs", removed_inputs, {.min = 0, .doc = "inputs removed"});
    v("transition", transition, {.min = 0, .doc = "index of the link"});
    v("was", was, {.doc = "state before the roll"});
    v("update", update, {.doc = "kind of the link's update"});
  }
};

// One transition a RUN fired.
struct RunStepNote {
  double t = 0.0;
  std::string from{}, to{};
  int transition = -1;
  std::string input{};
  UpdateKind update = UpdateKind::Relative;
  bool moved = false;
  MoveOutcome outcome = MoveOutcome::Reached;
  bool operator==(const RunStepNote&) const = default;
  template <class V>
  void describe(V& v) {
    v("t", t, {.unit = "s", .doc = "robot time when it fired"});
    v("from", from, {.doc = "state it left"});
    v("to", to, {.doc = "state it reached"});
    v("transition", transition, {.doc = "its index"});
    v("input", input, {.doc = "input it took"});
    v("update", update, {.doc = "kind of its update"});
    v("moved", moved, {.doc = "the robot moved"});
    v("outcome", outcome, {.doc = "how the move ended"});
  }
};

// Run: a RUN finished.
struct RunFinished {
  CommandKind command = CommandKind::Run;
  RunEnd end = RunEnd::Final;
  std::string message{};
  std::vector<RunStepNote> steps{};
  std::string state{}, was{};
  bool operator==(const RunFinished&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "run"});
    v("end", end, {.doc = "why the run ended"});
    v("message", message, {.doc = "the interpreter's words for it"});
    v("steps", steps, {.doc = "the transitions fired"});
    v("state", state, {.doc = "state programming continues in"});
    v("was", was, {.doc = "state before the run"});
  }
};

// Offer (loop_detected): the last transition completed a loop body taught twice.
struct LoopOffered {
  CommandKind command = CommandKind::AbsoluteMove;
  int k = 1;
  std::string loop_start{};
  std::vector<std::string> first_states{}, second_states{};
  std::vector<int> first_transitions{}, second_transitions{};
  std::vector<std::string> removed_states{};
  bool operator==(const LoopOffered&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "the command that completed the second iteration"});
    v("k", k, {.min = 1, .doc = "transitions in the loop body"});
    v("loop_start", loop_start, {.doc = "state the loop would link back to"});
    v("first_states", first_states, {.doc = "the first iteration's k + 1 states"});
    v("second_states", second_states, {.doc = "the second's (it begins where the first ended)"});
    v("first_transitions", first_transitions, {.doc = "the first iteration's transition indices"});
    v("second_transitions", second_transitions, {.doc = "the second's"});
    v("removed_states", removed_states, {.doc = "states LOOP would remove"});
  }
};

// Warning unrecorded_motion.
struct UnrecordedMotion {
  CommandKind command = CommandKind::Save;
  double translation_m = 0.0;
  double rotation_rad = 0.0;
  bool operator==(const UnrecordedMotion&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "the command warned about"});
    v("translation_m", translation_m, {.unit = "m", .min = 0, .doc = "arm's distance from the state's pose"});
    v("rotation_rad", rotation_rad, {.unit = "rad", .min = 0, .doc = "arm's rotation from it"});
  }
};

// Warning restore_before_save.
struct RestoreNotSaved {
  CommandKind command = CommandKind::Restore;
  int variable = 1;
  int transition = -1;
  std::string state{};
  std::string diagnostic{};
  bool operator==(const RestoreNotSaved&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "the command warned about"});
    v("variable", variable, {.min = 1, .doc = "the pose variable restored"});
    v("transition", transition, {.min = 0, .doc = "the restore's transition"});
    v("state", state, {.doc = "state it leaves"});
    v("diagnostic", diagnostic, {.doc = "the validator's message"});
  }
};

// Warning variable_not_set.
struct VariableNotSet {
  CommandKind command = CommandKind::Restore;
  int variable = 1;
  bool operator==(const VariableNotSet&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "restore"});
    v("variable", variable, {.min = 1, .doc = "the pose variable without a value"});
  }
};

// Warning run_error.
struct RunFailed {
  CommandKind command = CommandKind::Run;
  RunEnd end = RunEnd::ProgramError;
  bool operator==(const RunFailed&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "run"});
    v("end", end, {.doc = "why the run ended"});
  }
};

// Refused nondeterministic_epsilon / nondeterministic_duplicate_input.
struct Nondeterminism {
  CommandKind command = CommandKind::AbsoluteMove;
  std::string state{};
  std::optional<std::string> input{};  // the new transition's input, beside one transition
  std::optional<int> existing_transition{};  // ... and that transition
  std::optional<std::vector<std::string>> inputs{};  // an epsilon beside these inputs
  bool operator==(const Nondeterminism&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "the command refused"});
    v("state", state, {.doc = "the current state"});
    v("input", input, {.doc = "input the new transition would require"});
    v("existing_transition", existing_transition, {.min = 0, .doc = "the transition it conflicts with"});
    v("inputs", inputs, {.doc = "an epsilon transition: the inputs of the state's transitions"});
  }
};

// Refused or warning move_failed.
struct MoveFailed {
  CommandKind command = CommandKind::Restore;
  std::optional<int> variable{};  // restore
  std::optional<MoveOutcome> outcome{};  // restore, gripper
  bool operator==(const MoveFailed&) const = default;
  template <class V>
  void describe(V& v) {
    v("command", command, {.doc = "the command whose robot motion failed"});
    v("variable", variable, {.min = 1, .doc = "restore: the pose variable"});
    v("outcome", outcome, {.doc = "how the move ended"});
  }
};

// Warning unknown_button (a session log's button the keypad does not have).
struct UnknownButton {
  std::string button{};
  bool operator==(const UnknownButton&) const = default;
  template <class V>
  void describe(V& v) {
    v("button", button, {.doc = "the button's name"});
  }
};

// Gesture: recognized or nearly made.
struct GestureHeard {
  SegmentVerdict verdict = SegmentVerdict::Gesture;
  GestureKind gesture = GestureKind::Guiding;
  double t_start = 0.0, t_end = 0.0;
  double confidence = 0.0;
  std::optional<std::string> reason{};  // rejected
  bool operator==(const GestureHeard&) const = default;
  template <class V>
  void describe(V& v) {
    v("verdict", verdict, {.doc = "gesture (recognized) or rejected (nearly made)"});
    v("gesture", gesture, {.doc = "the gesture"});
    v("t_start", t_start, {.unit = "s", .doc = "segment start"});
    v("t_end", t_end, {.unit = "s", .doc = "segment end"});
    v("confidence", confidence, {.min = 0, .max = 1, .doc = "the recognizer's confidence"});
    v("reason", reason, {.doc = "rejected: why"});
  }
};

using FeedbackData = std::variant<CommandNote, TransitionTaught, BranchTaken, VariableSelected, UndoDone, LoopRolled,
                                  RunFinished, LoopOffered, UnrecordedMotion, RestoreNotSaved, VariableNotSet,
                                  RunFailed, Nondeterminism, MoveFailed, UnknownButton, GestureHeard>;

// The payload an event of this kind and code carries (what feedback_event_from_json reads).
FeedbackData feedback_data_for(FeedbackKind kind, std::string_view code);

struct FeedbackEvent {
  FeedbackKind kind = FeedbackKind::Applied;
  double t = 0.0;    // s (the command's time)
  std::string code;  // Applied/Run/Gesture: the command or gesture name; else a feedback:: code
  std::string message;
  FeedbackData data;

  template <class T>
  const T* get() const {
    return std::get_if<T>(&data);
  }
  // The command that gave the event: every programmer event has one; a gesture's and an unknown
  // button's have none.
  std::optional<CommandKind> command() const;
  // An applied event of command k.
  bool applied(CommandKind k) const { return kind == FeedbackKind::Applied && command() == k; }
  bool operator==(const FeedbackEvent&) const = default;
};
nlohmann::json to_json(const FeedbackEvent& e);  // one line of feedback.jsonl
// Reads a line of feedback.jsonl back; the error names the field ("data.to: expected a string").
Expected<FeedbackEvent> feedback_event_from_json(const nlohmann::json& j);

}  // namespace ersa
