#include "ersa/programmer_gestures.hpp"

#include <string>

namespace ersa {

std::optional<Command> command_for_gesture(const GestureEvent& e, const Interface& interface) {
  if (e.verdict != SegmentVerdict::Gesture) return std::nullopt;
  const std::optional<CommandKind> k = interface.command_for(e.kind);
  if (!k) return std::nullopt;
  Command c = Command::make(*k);
  c.t = e.t_end;
  switch (*k) {
    case CommandKind::AbsoluteMove:
    case CommandKind::RelativeMove:
    case CommandKind::ObjectRelativeMove: c.X_world_tcp = e.X_world_tcp_before; break;
    case CommandKind::Link: c.p_world_circle_center = e.features.circle_center_world; break;
    default: break;
  }
  c.pointed = *k == CommandKind::ObjectRelativeMove && e.kind == GestureKind::Point;
  return c;
}

std::optional<Command> command_for_button(std::string_view button, double t) {
  const std::optional<CommandKind> k = command_kind_from_button(button);
  if (!k) return std::nullopt;
  Command c = Command::make(*k);
  c.t = t;
  return c;
}

std::optional<FeedbackEvent> gesture_feedback(const GestureEvent& e) {
  if (e.verdict == SegmentVerdict::Guiding) return std::nullopt;
  FeedbackEvent f;
  f.kind = FeedbackKind::Gesture;
  f.t = e.t_end;
  f.code = std::string(to_string(e.kind));
  const bool ok = e.verdict == SegmentVerdict::Gesture;
  f.message = ok ? "gesture: " + spoken_gesture(e.kind) : "almost a " + spoken_gesture(e.kind) + ": " + e.reason;
  GestureHeard g{.verdict = e.verdict, .gesture = e.kind, .t_start = e.t_start, .t_end = e.t_end, .confidence = e.confidence};
  if (!ok) g.reason = e.reason;
  f.data = std::move(g);
  return f;
}

std::optional<CommandResult> apply_gesture(Programmer& programmer, const GestureEvent& e, const Interface& interface) {
  if (auto f = gesture_feedback(e)) programmer.emit(*f);
  if (auto c = command_for_gesture(e, interface)) return programmer.apply(*c);
  return std::nullopt;
}

}  // namespace ersa
