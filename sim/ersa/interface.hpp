// Which input gives each command (system.interface; docs/gestures.md, "Gestures in place of
// buttons"). The paper's interface makes the moves, save, restore and link by gesture and the
// other seven commands by keypad button; any of those seven may instead be given by one of the
// interface gestures (point, lift_twice, tap_twice, wiggle), each gesture used at most once.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "ersa/expected.hpp"
#include "ersa/feedback.hpp"
#include "ersa/recognizer.hpp"

namespace ersa {

inline constexpr const char* kButtonInput = "button";

// Plain data as read from the configuration: "button" or a gesture name per command.
struct InterfaceConfig {
  std::string object = kButtonInput;    // move relative to the object (OBJECT)
  std::string gripper = kButtonInput;   // GRIPPER
  std::string branch = kButtonInput;    // BRANCH
  std::string variable = kButtonInput;  // VARIABLE
  std::string undo = kButtonInput;      // UNDO
  std::string run = kButtonInput;       // RUN
  std::string loop = kButtonInput;      // LOOP

  template <class V>
  void describe(V& v) {
    v("object", object, {.doc = "input of the move relative to the object: button (OBJECT) or a gesture (point, lift_twice, tap_twice, wiggle)"});
    v("gripper", gripper, {.doc = "input of the gripper command: button (GRIPPER) or a gesture"});
    v("branch", branch, {.doc = "input of the branch command: button (BRANCH) or a gesture"});
    v("variable", variable, {.doc = "input of the variable selection: button (VARIABLE) or a gesture"});
    v("undo", undo, {.doc = "input of undo: button (UNDO) or a gesture"});
    v("run", run, {.doc = "input of run: button (RUN) or a gesture"});
    v("loop", loop, {.doc = "input of rolling the offered loop: button (LOOP) or a gesture"});
  }
};

// The seven commands an interface may give by button or gesture, with their field names.
struct InterfaceCommand {
  CommandKind command;
  const char* field;
};
inline constexpr InterfaceCommand kInterfaceCommands[] = {
    {CommandKind::ObjectRelativeMove, "object"}, {CommandKind::Gripper, "gripper"}, {CommandKind::Branch, "branch"},
    {CommandKind::Variable, "variable"},         {CommandKind::Undo, "undo"},       {CommandKind::Run, "run"},
    {CommandKind::RollLoop, "loop"},
};

// A refused mapping: the field (e.g. "gripper") and what is wrong with it.
struct InterfaceProblem {
  std::string field;
  std::string message;
};

// The first problem of a mapping: an empty input, an unknown gesture, a gesture that already
// gives another command (the paper's five give the moves, save, restore and link).
std::optional<InterfaceProblem> interface_problem(const InterfaceConfig& config);

// The checked mapping, both ways.
class Interface {
 public:
  Interface();  // the paper's: every one of the seven by button
  // The mapping, or the problem as "interface.FIELD: message".
  static Expected<Interface> make(const InterfaceConfig& config);

  // The gesture that gives `command` (the paper's fixed ones included); empty: a button.
  std::optional<GestureKind> gesture_for(CommandKind command) const;
  // The command `gesture` gives in this interface; empty: none (an unused interface gesture).
  std::optional<CommandKind> command_for(GestureKind gesture) const;
  bool by_button(CommandKind command) const;
  // The gestures the recognizer must classify: the paper's five and those in use.
  GestureSet gestures() const;
  bool is_default() const;

 private:
  std::array<std::optional<GestureKind>, std::size(kCommands)> gesture_{};
};

// How the gesture is said in feedback and on the training page ("pin down", "tap twice").
std::string spoken_gesture(GestureKind k);

}  // namespace ersa
