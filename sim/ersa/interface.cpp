#include "ersa/interface.hpp"

namespace ersa {
namespace {

std::size_t index_of(CommandKind k) { return static_cast<std::size_t>(k); }

// The paper's fixed gesture commands.
constexpr std::pair<CommandKind, GestureKind> kPaperGestures[] = {
    {CommandKind::AbsoluteMove, GestureKind::PinDown}, {CommandKind::RelativeMove, GestureKind::PinUp},
    {CommandKind::Save, GestureKind::TwistCw},         {CommandKind::Restore, GestureKind::TwistCcw},
    {CommandKind::Link, GestureKind::Circle},
};

const std::string& input_of(const InterfaceConfig& c, CommandKind k) {
  switch (k) {
    case CommandKind::ObjectRelativeMove: return c.object;
    case CommandKind::Gripper: return c.gripper;
    case CommandKind::Branch: return c.branch;
    case CommandKind::Variable: return c.variable;
    case CommandKind::Undo: return c.undo;
    case CommandKind::Run: return c.run;
    default: return c.loop;
  }
}

std::string interface_gesture_names() {
  std::string s;
  for (int i = 0; i < kGestureKindCount; ++i)
    if (is_interface_gesture(static_cast<GestureKind>(i))) s += (s.empty() ? "" : ", ") + std::string(to_string(static_cast<GestureKind>(i)));
  return s;
}

}  // namespace

std::optional<InterfaceProblem> interface_problem(const InterfaceConfig& c) {
  std::array<const char*, kGestureKindCount> used_by{};
  for (const auto& [command, gesture] : kPaperGestures) used_by[static_cast<std::size_t>(gesture)] = to_string(command).data();
  for (const InterfaceCommand& ic : kInterfaceCommands) {
    const std::string& in = input_of(c, ic.command);
    if (in == kButtonInput) continue;
    if (in.empty())
      return InterfaceProblem{ic.field, "no input: every command needs a button or a gesture (button, " + interface_gesture_names() + ")"};
    const auto g = gesture_kind_from_string(in);
    if (!g || *g == GestureKind::Guiding)
      return InterfaceProblem{ic.field, "unknown gesture \"" + in + "\" (use button or one of " + interface_gesture_names() + ")"};
    const auto gi = static_cast<std::size_t>(*g);
    if (used_by[gi])
      return InterfaceProblem{ic.field, in + " already gives the " + std::string(used_by[gi]) +
                                            " command: two commands cannot have the same input"};
    used_by[gi] = ic.field;
  }
  return std::nullopt;
}

Interface::Interface() {
  for (const auto& [command, gesture] : kPaperGestures) gesture_[index_of(command)] = gesture;
}

Expected<Interface> Interface::make(const InterfaceConfig& c) {
  if (auto p = interface_problem(c)) return make_error("interface." + p->field + ": " + p->message);
  Interface out;
  for (const InterfaceCommand& ic : kInterfaceCommands)
    if (const std::string& in = input_of(c, ic.command); in != kButtonInput) out.gesture_[index_of(ic.command)] = gesture_kind_from_string(in);
  return out;
}

std::optional<GestureKind> Interface::gesture_for(CommandKind command) const { return gesture_[index_of(command)]; }

std::optional<CommandKind> Interface::command_for(GestureKind gesture) const {
  for (std::size_t i = 0; i < gesture_.size(); ++i)
    if (gesture_[i] == gesture) return kCommands[i].kind;
  return std::nullopt;
}

bool Interface::by_button(CommandKind command) const { return !gesture_[index_of(command)] && !button_name(command).empty(); }

GestureSet Interface::gestures() const {
  GestureSet g = GestureSet::classic();
  for (const auto& k : gesture_)
    if (k) g.add(*k);
  return g;
}

bool Interface::is_default() const {
  for (const InterfaceCommand& ic : kInterfaceCommands)
    if (gesture_[index_of(ic.command)]) return false;
  return true;
}

std::string spoken_gesture(GestureKind k) {
  switch (k) {
    case GestureKind::PinDown: return "pin down";
    case GestureKind::PinUp: return "pin up";
    case GestureKind::TwistCw: return "twist clockwise";
    case GestureKind::TwistCcw: return "twist counter-clockwise";
    case GestureKind::Circle: return "circle";
    case GestureKind::Point: return "point";
    case GestureKind::LiftTwice: return "lift twice";
    case GestureKind::TapTwice: return "tap twice";
    case GestureKind::Wiggle: return "wiggle";
    case GestureKind::Guiding: return "guiding";
  }
  return "?";
}

}  // namespace ersa
