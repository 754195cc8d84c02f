// From what the recognizer and the keypad report to programmer commands (docs/programming.md,
// "Commands" and "Gestures and buttons"; docs/gestures.md, "Gestures in place of buttons").
#pragma once

#include <optional>
#include <string_view>

#include "ersa/interface.hpp"
#include "ersa/programmer.hpp"
#include "ersa/recognizer.hpp"

namespace ersa {

// The command a recognized gesture gives in `interface`: pin_down -> absolute move, pin_up ->
// relative move (both at the standstill pose before the gesture), twist_cw -> save, twist_ccw ->
// restore, circle -> link at the circle's centre, and an interface gesture its configured
// command (a move relative to the object at the pose before it; by pointing: the object must
// lie on the tool's approach axis there). Rejected segments, plain guiding and interface
// gestures the interface does not use give no command.
std::optional<Command> command_for_gesture(const GestureEvent& e, const Interface& interface = {});

// The command of a keypad button (button_names(): OBJECT, GRIPPER, BRANCH, VARIABLE, UNDO, RUN,
// LOOP; LOOP rolls the loop the programmer offered with loop_detected); empty for any other name.
std::optional<Command> command_for_button(std::string_view button, double t);

// What the participant hears when a gesture is recognized ("pin down") or nearly made
// ("almost a circle: ..."). Guiding gives nothing.
std::optional<FeedbackEvent> gesture_feedback(const GestureEvent& e);

// Feeds one recognizer event to the programmer: emits the gesture feedback, then applies the
// command, if any. Returns the command's result (empty when there was no command).
std::optional<CommandResult> apply_gesture(Programmer& programmer, const GestureEvent& e, const Interface& interface = {});

}  // namespace ersa
