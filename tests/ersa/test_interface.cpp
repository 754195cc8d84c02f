// system.interface: which input gives each command; refused mappings name the field.
#include <gtest/gtest.h>

#include "ersa/interface.hpp"
#include "ersa/programmer_gestures.hpp"

namespace ersa {
namespace {

TEST(Interface, TheDefaultIsThePapersKeypad) {
  const Interface in;
  EXPECT_TRUE(in.is_default());
  EXPECT_EQ(in.gestures(), GestureSet::classic());
  EXPECT_EQ(in.gesture_for(CommandKind::AbsoluteMove), GestureKind::PinDown);
  EXPECT_EQ(in.gesture_for(CommandKind::Link), GestureKind::Circle);
  for (const InterfaceCommand& c : kInterfaceCommands) {
    EXPECT_TRUE(in.by_button(c.command)) << c.field;
    EXPECT_FALSE(in.gesture_for(c.command)) << c.field;
  }
  EXPECT_FALSE(in.command_for(GestureKind::Point));
  const auto made = Interface::make(InterfaceConfig{});
  ASSERT_TRUE(made);
  EXPECT_TRUE(made->is_default());
}

TEST(Interface, GesturesInPlaceOfButtons) {
  InterfaceConfig c;
  c.object = "point";
  c.gripper = "lift_twice";
  c.branch = "tap_twice";
  c.variable = "wiggle";
  const auto in = Interface::make(c);
  ASSERT_TRUE(in) << in.error().message;
  EXPECT_FALSE(in->is_default());
  EXPECT_EQ(in->gestures(), GestureSet::all());
  EXPECT_EQ(in->command_for(GestureKind::LiftTwice), CommandKind::Gripper);
  EXPECT_EQ(in->command_for(GestureKind::Point), CommandKind::ObjectRelativeMove);
  EXPECT_EQ(in->command_for(GestureKind::PinUp), CommandKind::RelativeMove);
  EXPECT_FALSE(in->by_button(CommandKind::Branch));
  EXPECT_TRUE(in->by_button(CommandKind::Undo));

  GestureEvent e;
  e.verdict = SegmentVerdict::Gesture;
  e.kind = GestureKind::Point;
  e.t_end = 3.0;
  e.X_world_tcp_before.translation() = Eigen::Vector3d(0.4, 0.1, 0.2);
  const auto cmd = command_for_gesture(e, *in);
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->kind, CommandKind::ObjectRelativeMove);
  EXPECT_TRUE(cmd->pointed);
  ASSERT_TRUE(cmd->X_world_tcp);
  EXPECT_TRUE(cmd->X_world_tcp->translation().isApprox(Eigen::Vector3d(0.4, 0.1, 0.2)));
  // Unused by the paper's interface: no command.
  EXPECT_FALSE(command_for_gesture(e));
  e.kind = GestureKind::Wiggle;
  EXPECT_EQ(command_for_gesture(e, *in)->kind, CommandKind::Variable);
  EXPECT_FALSE(command_for_gesture(e, *in)->pointed);
}

TEST(Interface, RefusedMappingsNameTheField) {
  struct Case {
    InterfaceConfig c;
    const char* field;
    const char* message_part;
  };
  auto with = [](auto f) {
    InterfaceConfig c;
    f(c);
    return c;
  };
  const Case cases[] = {
      {with([](InterfaceConfig& c) { c.gripper = "squeeze"; }), "gripper", "unknown gesture \"squeeze\""},
      {with([](InterfaceConfig& c) { c.run = "guiding"; }), "run", "unknown gesture"},
      {with([](InterfaceConfig& c) { c.undo = ""; }), "undo", "no input"},
      {with([](InterfaceConfig& c) { c.branch = "pin_down"; }), "branch", "already gives the absolute_move command"},
      {with([](InterfaceConfig& c) { c.gripper = "wiggle"; c.loop = "wiggle"; }), "loop", "already gives the gripper command"},
      {with([](InterfaceConfig& c) { c.object = "circle"; }), "object", "already gives the link command"},
  };
  for (const Case& k : cases) {
    const auto p = interface_problem(k.c);
    ASSERT_TRUE(p) << k.field;
    EXPECT_EQ(p->field, k.field);
    EXPECT_NE(p->message.find(k.message_part), std::string::npos) << p->message;
    const auto made = Interface::make(k.c);
    ASSERT_FALSE(made);
    EXPECT_EQ(made.error().message.rfind(std::string("interface.") + k.field + ": ", 0), 0u) << made.error().message;
  }
}

}  // namespace
}  // namespace ersa
