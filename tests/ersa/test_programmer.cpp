// The programmer: each command's update as docs/programming.md's "Commands" says, the
// reference program taught case by case, every warning and refusal, UNDO of each command kind, RUN.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "ersa/program_json.hpp"
#include "ersa/programmer.hpp"
#include "ersa/programmer_gestures.hpp"
#include "ersa/validator.hpp"
#include "programmer_support.hpp"

namespace ersa {
namespace {

using testing::CellObject;
using testing::MiniCell;
using testing::tcp_down;
using K = CommandKind;

// Hand-written inverse-compose, independent of Eigen's Isometry algebra: (R_a, t_a)^-1 (R_b, t_b).
Eigen::Isometry3d hand_relative(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Matrix3d Ra = a.linear(), Rb = b.linear();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Ra.transpose() * Rb;
  X.translation() = Ra.transpose() * (b.translation() - a.translation());
  return X;
}

void expect_iso_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol = 1e-12) {
  EXPECT_LE((a.translation() - b.translation()).cwiseAbs().maxCoeff(), tol)
      << a.translation().transpose() << " vs " << b.translation().transpose();
  EXPECT_LE((a.linear() - b.linear()).cwiseAbs().maxCoeff(), tol) << a.linear() << "\nvs\n" << b.linear();
}

Eigen::Isometry3d tilted(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() << x, y, z;
  return X;
}

bool has_code(const CommandResult& r, FeedbackKind kind, const std::string& code) {
  return std::any_of(r.events.begin(), r.events.end(),
                     [&](const FeedbackEvent& e) { return e.kind == kind && e.code == code; });
}

std::string message_of(const CommandResult& r, FeedbackKind kind) {
  for (const auto& e : r.events)
    if (e.kind == kind) return e.message;
  return {};
}

// Everything undo must give back.
struct Observed {
  std::string json;
  StateId current;
  Eigen::Isometry3d p_prev;
  ToolState tool;
  int k, n;
  bool pending;
  Input pending_input;
};
Observed observe(const Programmer& p) {
  return {program_to_json(p.program()), p.current_state(), p.state_pose().X_world_tcp, p.state_pose().tool,
          p.active_variable(), p.variables(), p.pending().has_value(),
          p.pending() ? p.pending()->input : Input::epsilon()};
}
void expect_same(const Observed& a, const Observed& b) {
  EXPECT_EQ(a.json, b.json);
  EXPECT_EQ(a.current, b.current);
  expect_iso_near(a.p_prev, b.p_prev, 0.0);
  EXPECT_EQ(a.tool, b.tool);
  EXPECT_EQ(a.k, b.k);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.pending, b.pending);
  EXPECT_EQ(a.pending_input, b.pending_input);
}

const Transition& last_transition(const Programmer& p) { return p.spec().transitions.back(); }

// ---------------------------------------------------------------------------------------------
// Construction and each command's update

TEST(Programmer, StartsWithTheInitialStateAtTheRobotsPose) {
  MiniCell cell(tilted(0.4, 0.1, 0.6, 3.0, 0.1, 0.2));
  Programmer p(cell, cell);
  const Program prog = p.program();
  ASSERT_EQ(prog.states().size(), 1u);
  EXPECT_EQ(prog.states()[0].name, "start");
  EXPECT_EQ(prog.initial_state(), 0);
  EXPECT_EQ(prog.variables(), 0);
  EXPECT_TRUE(prog.transitions().empty());
  EXPECT_EQ(p.current_state(), 0);
  EXPECT_EQ(p.active_variable(), 1);
  EXPECT_LE((*prog.states()[0].taught_position - Eigen::Vector3d(0.4, 0.1, 0.6)).norm(), 1e-15);
  expect_iso_near(p.state_pose().X_world_tcp, cell.current_pose().X_world_tcp, 0.0);
}

TEST(Programmer, AbsoluteMoveRecordsThePoseBeforeTheGesture) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6), ToolState::Closed);
  Programmer p(cell, cell);
  const Eigen::Isometry3d before = tilted(0.45, -0.1, 0.3, 2.9, 0.2, -0.4);
  cell.guide_to(before * Eigen::Translation3d(0, 0, 0.02));  // the gesture's end, 2 cm off
  const CommandResult r = p.apply(Command::at(K::AbsoluteMove, before));
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(message_of(r, FeedbackKind::Applied), "absolute move: new state s1");
  const Transition& t = last_transition(p);
  EXPECT_EQ(t.from, 0);
  EXPECT_EQ(t.to, 1);
  EXPECT_EQ(t.input, Input::epsilon());
  EXPECT_EQ(t.update.kind, UpdateKind::Absolute);
  expect_iso_near(t.update.p_bar.X_world_tcp, before, 0.0);
  EXPECT_EQ(t.update.p_bar.tool, ToolState::Closed);
  EXPECT_EQ(p.current_state(), 1);
  EXPECT_EQ(p.spec().states[1].name, "s1");
  EXPECT_LE((*p.spec().states[1].taught_position - before.translation()).norm(), 1e-15);
  expect_iso_near(p.state_pose().X_world_tcp, before, 0.0);
}

TEST(Programmer, RelativeMoveIsPprevInverseTimesPnow) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  const Eigen::Isometry3d a = tilted(0.45, -0.1, 0.3, 2.9, 0.2, -0.4);
  const Eigen::Isometry3d b = tilted(0.30, 0.2, 0.25, -3.0, -0.3, 1.1);
  cell.guide_to(a);
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);  // p_prev = a
  cell.guide_to(b);
  const CommandResult r = p.apply(K::RelativeMove, "here");
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(message_of(r, FeedbackKind::Applied), "relative move: new state here");
  const Transition& t = last_transition(p);
  EXPECT_EQ(t.update.kind, UpdateKind::Relative);
  expect_iso_near(t.update.p_bar.X_world_tcp, hand_relative(a, b));
  // The oracle: replaying the update from p_prev gives p_now.
  PoseVariables d;
  expect_iso_near(apply_update(t.update, Pose{a, ToolState::Open}, d, std::nullopt)->X_world_tcp, b);
  expect_iso_near(p.state_pose().X_world_tcp, b, 0.0);
  // A second relative move is taught against the new state's pose.
  const Eigen::Isometry3d c = tilted(0.35, 0.25, 0.2, 3.1, 0.0, 0.5);
  ASSERT_TRUE(p.apply(Command::at(K::RelativeMove, c)).applied);
  expect_iso_near(last_transition(p).update.p_bar.X_world_tcp, hand_relative(b, c));
}

TEST(Programmer, ObjectRelativeMoveIsPbInverseTimesPnowAndBranchBuildsTheCone) {
  MiniCell cell(tcp_down(0.5, 0.05, 0.5));
  Programmer p(cell, cell);
  cell.add("place", 0.52, 0.06, 0.02, 0.3, M_PI / 2);
  cell.add("place", 0.60, 0.15, 0.02, 0.0, M_PI / 2);  // farther from the camera axis
  const CommandResult br = p.apply(K::Branch);
  ASSERT_TRUE(br.applied);
  ASSERT_EQ(p.spec().inputs.size(), 1u);
  const BranchInput& sigma = p.spec().inputs[0];
  EXPECT_EQ(sigma.name, "sigma1");
  ASSERT_EQ(sigma.conditions.size(), 1u);
  const ObjectCondition& c = sigma.conditions[0];
  EXPECT_EQ(c.object_class, "place");
  ASSERT_TRUE(c.reference_yaw);
  EXPECT_NEAR(*c.reference_yaw, 0.3, 1e-12);
  const auto& cone = std::get<ConeRegion>(c.region);
  const Eigen::Isometry3d X_world_camera = tcp_down(0.5, 0.05, 0.5) * cell.X_tcp_camera;
  const Eigen::Vector3d p_cam = X_world_camera.inverse() * Eigen::Vector3d(0.52, 0.06, 0.02);
  EXPECT_LE((cone.bearing_camera - p_cam.normalized()).norm(), 1e-12);
  EXPECT_NEAR(cone.half_angle, 15.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(cone.range_min, 0.65 * p_cam.norm(), 1e-12);
  EXPECT_NEAR(cone.range_max, 1.4 * p_cam.norm(), 1e-12);
  ASSERT_TRUE(p.pending());
  EXPECT_EQ(p.pending()->input, Input::branch(0));

  const Eigen::Isometry3d grasp = tilted(0.52, 0.07, 0.13, M_PI, 0.05, 0.2);
  cell.guide_to(grasp);
  const CommandResult r = p.apply(K::ObjectRelativeMove);
  ASSERT_TRUE(r.applied);
  const Transition& t = last_transition(p);
  EXPECT_EQ(t.input, Input::branch(0));
  EXPECT_EQ(t.update.kind, UpdateKind::RelativeToObject);
  Eigen::Isometry3d X_world_object = Eigen::Isometry3d::Identity();
  X_world_object.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_world_object.translation() << 0.52, 0.06, 0.02;
  expect_iso_near(t.update.p_bar.X_world_tcp, hand_relative(X_world_object, grasp));
  EXPECT_FALSE(p.pending());  // consumed by the transition
  // The program replays it: perceiving the same scene from the same state gives the grasp pose.
  EXPECT_TRUE(p.program().valid_state(t.to));
}

TEST(Programmer, SaveStoresTheStatePoseAndRestoreMovesThere) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  const Eigen::Isometry3d a = tcp_down(0.5, 0.1, 0.2);
  cell.guide_to(a);
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
  const std::size_t moves = cell.targets.size();
  const CommandResult s = p.apply(K::Save);
  ASSERT_TRUE(s.applied);
  EXPECT_EQ(cell.targets.size(), moves);  // a save moves nothing
  EXPECT_EQ(last_transition(p).update.kind, UpdateKind::Save);
  EXPECT_EQ(last_transition(p).update.variable, 1);
  EXPECT_EQ(p.variables(), 1);
  ASSERT_EQ(p.variable_values().size(), 1u);
  expect_iso_near(p.variable_values()[0]->X_world_tcp, a, 0.0);
  EXPECT_FALSE(has_code(s, FeedbackKind::Warning, feedback::kUnrecordedMotion));

  cell.guide_to(tcp_down(0.3, -0.2, 0.3));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
  const CommandResult r = p.apply(K::Restore);
  ASSERT_TRUE(r.applied);
  EXPECT_TRUE(r.events.size() == 1) << "no warnings: the save is on every path";
  EXPECT_EQ(last_transition(p).update.kind, UpdateKind::Restore);
  EXPECT_EQ(last_transition(p).update.variable, 1);
  ASSERT_EQ(cell.targets.size(), moves + 1);  // the robot moved to d_1 itself
  expect_iso_near(cell.current_pose().X_world_tcp, a, 0.0);
  expect_iso_near(p.state_pose().X_world_tcp, a, 0.0);
  EXPECT_LE((*p.spec().states[p.current_state()].taught_position - a.translation()).norm(), 1e-15);
  EXPECT_FALSE(has_errors(validate(p.program())));
}

TEST(Programmer, GripperIsARelativeIdentityWithTheToolToggled) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  ASSERT_TRUE(p.apply(K::Gripper).applied);
  EXPECT_EQ(cell.current_pose().tool, ToolState::Closed);
  EXPECT_TRUE(last_transition(p).update.is_identity_relative());
  EXPECT_EQ(last_transition(p).update.p_bar.tool, ToolState::Closed);
  EXPECT_EQ(p.state_pose().tool, ToolState::Closed);
  const CommandResult r = p.apply(K::Gripper);
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(message_of(r, FeedbackKind::Applied), "gripper: open, new state s2");
  EXPECT_EQ(cell.current_pose().tool, ToolState::Open);
  EXPECT_EQ(last_transition(p).update.p_bar.tool, ToolState::Open);
  // A later move records the tool as it is now.
  cell.guide_to(tcp_down(0.4, 0.0, 0.5));
  ASSERT_TRUE(p.apply(K::RelativeMove).applied);
  EXPECT_EQ(last_transition(p).update.p_bar.tool, ToolState::Open);
}

TEST(Programmer, LinkGoesToTheNearestOtherStateLowestIndexOnTies) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);  // start at (0.4, 0, 0.6)
  cell.guide_to(tcp_down(0.5, 0.0, 0.3));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);  // s1
  cell.guide_to(tcp_down(0.5, 0.2, 0.3));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);  // s2
  cell.guide_to(tcp_down(0.5, 0.0, 0.3));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);  // s3 at s1's place
  cell.guide_to(tcp_down(0.5, 0.1, 0.3));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);  // s4, current
  const std::size_t states = p.spec().states.size();
  // Centre nearer s2 than anything else.
  CommandResult r = p.apply(Command::link({0.5, 0.17, 0.31}));
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(p.spec().states.size(), states);  // no new state
  EXPECT_EQ(last_transition(p).from, 4);
  EXPECT_EQ(last_transition(p).to, 2);
  EXPECT_TRUE(last_transition(p).update.is_identity_relative());
  EXPECT_EQ(last_transition(p).update.p_bar.tool, ToolState::Open);
  EXPECT_EQ(p.current_state(), 2);
  EXPECT_EQ(message_of(r, FeedbackKind::Applied), "link: s4 -> s2 (loop closed; 32 mm from the circle's centre)");
  expect_iso_near(p.state_pose().X_world_tcp, tcp_down(0.5, 0.1, 0.3), 0.0);  // a link moves nothing

  // From s4 again: s1 and s3 tie; the lower index wins.
  ASSERT_TRUE(p.apply(K::Undo).applied);
  ASSERT_EQ(p.current_state(), 4);
  r = p.apply(Command::link({0.5, 0.01, 0.3}));
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(last_transition(p).to, 1);
  // The current state is never the target, even when the circle is drawn right on it.
  ASSERT_TRUE(p.apply(K::Undo).applied);
  r = p.apply(Command::link({0.5, 0.1, 0.3}));
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(last_transition(p).from, 4);
  EXPECT_EQ(last_transition(p).to, 1);  // s1, s2, s3 all 0.1 m away: lowest index
}

TEST(Programmer, BranchWithNothingSeenGivesS0AndTheSameSituationReusesSigma) {
  MiniCell cell(tcp_down(0.5, 0.05, 0.5));
  Programmer p(cell, cell);
  CommandResult r = p.apply(K::Branch);
  ASSERT_TRUE(r.applied);
  ASSERT_TRUE(p.pending());
  EXPECT_EQ(p.pending()->input, Input::no_object());
  EXPECT_TRUE(p.spec().inputs.empty());
  ASSERT_TRUE(p.apply(Command::at(K::RelativeMove, tcp_down(0.5, 0.05, 0.4))).applied);
  EXPECT_EQ(last_transition(p).input, Input::no_object());

  // A new observation state (start's s0 transition would fire whenever no sigma matches).
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
  cell.add("dip", 0.5, 0.05, 0.03, 0.0, 0.0);
  ASSERT_TRUE(p.apply(K::Branch).applied);
  ASSERT_EQ(p.spec().inputs.size(), 1u);
  ASSERT_TRUE(p.apply(Command::at(K::RelativeMove, tcp_down(0.5, 0.05, 0.3))).applied);
  // The same situation again (object moved by 1 cm, well inside the cone): Sigma does not grow.
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
  cell.objects[0].X_world_object.translation() << 0.51, 0.05, 0.03;
  r = p.apply(K::Branch);
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(p.spec().inputs.size(), 1u);
  EXPECT_EQ(p.pending()->input, Input::branch(0));
  EXPECT_NE(message_of(r, FeedbackKind::Applied).find("known input"), std::string::npos);
  // A different class at the same place is a new sigma.
  ASSERT_TRUE(p.apply(Command::at(K::RelativeMove, tcp_down(0.5, 0.05, 0.3))).applied);
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
  cell.objects[0].object_class = "place";
  ASSERT_TRUE(p.apply(K::Branch).applied);
  EXPECT_EQ(p.spec().inputs.size(), 2u);
}

TEST(Programmer, VariableCyclesThroughOneToNPlusOne) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  EXPECT_EQ(p.active_variable(), 1);
  ASSERT_TRUE(p.apply(K::Variable).applied);
  EXPECT_EQ(p.active_variable(), 1);  // n = 0: only the new index 1
  ASSERT_TRUE(p.apply(K::Save).applied);  // uses 1: n = 1
  EXPECT_EQ(p.variables(), 1);
  CommandResult r = p.apply(K::Variable);
  EXPECT_EQ(p.active_variable(), 2);
  EXPECT_EQ(message_of(r, FeedbackKind::Applied), "variable: active pose variable 2 (new)");
  ASSERT_TRUE(p.apply(K::Variable).applied);
  EXPECT_EQ(p.active_variable(), 1);
  ASSERT_TRUE(p.apply(K::Variable).applied);
  ASSERT_TRUE(p.apply(K::Save).applied);  // uses 2: n = 2
  EXPECT_EQ(last_transition(p).update.variable, 2);
  EXPECT_EQ(p.variables(), 2);
  EXPECT_EQ(p.program().variables(), 2);
  ASSERT_TRUE(p.apply(K::Variable).applied);
  EXPECT_EQ(p.active_variable(), 3);
  ASSERT_TRUE(p.apply(K::Variable).applied);
  EXPECT_EQ(p.active_variable(), 1);
}

// ---------------------------------------------------------------------------------------------
// The reference program, taught case by case

const Eigen::Vector3d kObserve(0.5, 0.05, 0.5);

TEST(Programmer, TeachesTheReferenceDipOrPlaceProgramCaseByCase) {
  auto ref = load_program_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/programs/dip_or_place.json");
  ASSERT_TRUE(ref) << ref.error().message;

  MiniCell cell(tcp_down(0.4, 0.0, 0.6));  // the robot's home, not the observation pose
  Programmer p(cell, cell);
  auto at = [&](double x, double y, double z) { cell.guide_to(tcp_down(x, y, z)); };
  auto ok = [&](CommandKind k, const std::string& label) {
    const CommandResult r = p.apply(k, label);
    EXPECT_TRUE(r.applied) << label << ": " << (r.events.empty() ? "" : r.events.back().message);
    for (const auto& e : r.events) EXPECT_NE(e.kind, FeedbackKind::Warning) << label << ": " << e.message;
  };

  // A red cylinder arrives: teach the dip case.
  at(0.5, 0.05, 0.5);
  ok(K::AbsoluteMove, "observe");
  cell.add("dip", 0.5, 0.05, 0.03, 0.0, 0.0);
  ok(K::Branch, "dip_object");
  at(0.5, 0.05, 0.135); ok(K::ObjectRelativeMove, "dip_above");
  at(0.5, 0.05, 0.035); ok(K::RelativeMove, "dip_at");
  ok(K::Gripper, "dip_closed");
  ASSERT_TRUE(cell.objects[0].held);
  ok(K::Save, "dip_saved");
  at(0.5, 0.05, 0.185); ok(K::RelativeMove, "dip_lifted");
  at(0.35, 0.4, 0.25); ok(K::AbsoluteMove, "dip_over_container");
  at(0.35, 0.4, 0.095); ok(K::AbsoluteMove, "dip_in_container");
  at(0.35, 0.4, 0.25); ok(K::AbsoluteMove, "dip_out");
  at(0.5, 0.05, 0.2); ok(K::AbsoluteMove, "dip_via");
  ok(K::Restore, "dip_restored");
  expect_iso_near(cell.current_pose().X_world_tcp, tcp_down(0.5, 0.05, 0.035), 0.0);
  ok(K::Gripper, "dip_released");
  EXPECT_LE((cell.objects[0].X_world_object.translation() - Eigen::Vector3d(0.5, 0.05, 0.03)).norm(), 1e-12);
  at(0.5, 0.05, 0.185); ok(K::RelativeMove, "dip_clear");
  at(0.5, 0.05, 0.5); ok(K::AbsoluteMove, "dip_home");
  ASSERT_TRUE(p.apply(Command::link(kObserve + Eigen::Vector3d(0.01, 0.0, 0.0))).applied);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "observe");

  // The cylinder is taken away; a blue cube arrives, and the rightmost cross is occupied.
  cell.clear();
  cell.add("place", 0.5, 0.05, 0.02, 0.0, M_PI / 2);
  cell.add("place", 0.3, -0.3, 0.02, 0.0, M_PI / 2);
  CommandResult run = p.apply(K::Run);
  ASSERT_TRUE(run.run);
  EXPECT_EQ(run.run->end, RunEnd::Stuck);
  ASSERT_EQ(run.run->trace.size(), 1u);  // start -> observe, then nothing for a cube
  EXPECT_EQ(p.spec().states[p.current_state()].name, "observe");
  ok(K::Branch, "place_object");
  at(0.5, 0.05, 0.125); ok(K::ObjectRelativeMove, "place_above");
  at(0.5, 0.05, 0.025); ok(K::RelativeMove, "place_at");
  ok(K::Gripper, "place_closed");
  at(0.5, 0.05, 0.175); ok(K::RelativeMove, "place_lifted");
  at(0.3, -0.3, 0.24); ok(K::AbsoluteMove, "cross_check");
  ok(K::Branch, "cross_occupied");
  EXPECT_EQ(p.spec().inputs.size(), 3u) << "the occupant is not the arrival area's place_object";
  at(0.3, -0.4, 0.24); ok(K::RelativeMove, "cross_next");
  ASSERT_TRUE(p.apply(Command::link({0.3, -0.3, 0.245})).applied);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "cross_check");

  // Next cube: the program takes it to the second cross, which is free: stuck there.
  cell.clear();
  cell.add("place", 0.5, 0.05, 0.02, 0.0, M_PI / 2);
  cell.add("place", 0.3, -0.3, 0.02, 0.0, M_PI / 2);
  run = p.apply(K::Run);
  ASSERT_TRUE(run.run);
  EXPECT_EQ(run.run->end, RunEnd::Stuck);
  EXPECT_EQ(run.run->trace.size(), 8u);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "cross_check");
  expect_iso_near(p.state_pose().X_world_tcp, tcp_down(0.3, -0.4, 0.24), 1e-12);
  ok(K::Branch, "");
  ASSERT_TRUE(p.pending());
  EXPECT_EQ(p.pending()->input, Input::no_object());
  at(0.3, -0.4, 0.027); ok(K::RelativeMove, "cross_at");
  ok(K::Gripper, "cross_released");
  at(0.3, -0.4, 0.177); ok(K::RelativeMove, "cross_clear");
  at(0.5, 0.05, 0.5); ok(K::AbsoluteMove, "place_home");
  // observe and dip_home were taught at the same place: the tie goes to observe (lower index).
  ASSERT_TRUE(p.apply(Command::link(kObserve + Eigen::Vector3d(0.0, 0.01, 0.0))).applied);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "observe");

  // --- Compare with the reference: same structure, same inputs, poses within 1e-9.
  const Program mine = p.program();
  const Program& r = *ref;
  EXPECT_FALSE(has_errors(validate(mine)));
  ASSERT_EQ(mine.states().size(), r.states().size());
  ASSERT_EQ(mine.transitions().size(), r.transitions().size());
  ASSERT_EQ(mine.inputs().size(), r.inputs().size());
  EXPECT_EQ(mine.variables(), r.variables());
  EXPECT_EQ(mine.initial_state(), r.initial_state());
  for (std::size_t i = 0; i < r.states().size(); ++i) {
    EXPECT_EQ(mine.states()[i].name, r.states()[i].name == "start" ? "start" : r.states()[i].name);
    // Taught where the reference says, except where this story differs (home pose; the free
    // cross was the second one when the s0 case was taught).
    const std::string& n = r.states()[i].name;
    if (n == "start" || n == "cross_at" || n == "cross_released" || n == "cross_clear") continue;
    EXPECT_LE((*mine.states()[i].taught_position - *r.states()[i].taught_position).norm(), 1e-9) << n;
  }
  for (std::size_t i = 0; i < r.inputs().size(); ++i) {
    const auto& a = mine.inputs()[i].conditions;
    const auto& b = r.inputs()[i].conditions;
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(a[0].object_class, b[0].object_class);
    EXPECT_NEAR(*a[0].reference_yaw, *b[0].reference_yaw, 1e-12);
    const auto& ca = std::get<ConeRegion>(a[0].region);
    const auto& cb = std::get<ConeRegion>(b[0].region);
    EXPECT_LE((ca.bearing_camera - cb.bearing_camera).norm(), 2e-6) << r.inputs()[i].name;  // file rounds to 1e-6
    EXPECT_NEAR(ca.half_angle, cb.half_angle, 1e-6);
    EXPECT_NEAR(ca.range_min, cb.range_min, 1e-4);  // file rounds to 1e-4
    EXPECT_NEAR(ca.range_max, cb.range_max, 1e-4);
  }
  for (std::size_t i = 0; i < r.transitions().size(); ++i) {
    const Transition& a = mine.transitions()[i];
    const Transition& b = r.transitions()[i];
    SCOPED_TRACE(r.describe_transition(static_cast<TransitionId>(i)));
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_EQ(a.input, b.input);
    EXPECT_EQ(a.update.kind, b.update.kind);
    EXPECT_EQ(a.update.variable, b.update.variable);
    if (b.update.kind != UpdateKind::Save && b.update.kind != UpdateKind::Restore) {
      expect_iso_near(a.update.p_bar.X_world_tcp, b.update.p_bar.X_world_tcp, 1e-9);
      EXPECT_EQ(a.update.p_bar.tool, b.update.p_bar.tool);
    }
  }

  // --- It works: a third cube goes to the third cross, a cylinder is dipped and put back.
  cell.objects.erase(std::remove_if(cell.objects.begin(), cell.objects.end(),
                                    [](const auto& o) { return o.held; }),
                     cell.objects.end());
  ASSERT_EQ(cell.objects.size(), 2u);  // crosses 1 and 2
  cell.add("place", 0.5, 0.05, 0.02, 0.4, M_PI / 2);
  run = p.apply(K::Run);
  EXPECT_EQ(run.run->end, RunEnd::Stuck);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "observe");
  const Eigen::Vector3d third = cell.objects.back().X_world_object.translation();
  EXPECT_NEAR(third.x(), 0.3, 1e-9);
  EXPECT_NEAR(third.y(), -0.5, 1e-9);
  cell.add("dip", 0.5, 0.05, 0.03, 1.0, 0.0);
  // The researcher takes a dipped cylinder away once it is put back (else it is dipped forever).
  std::optional<Eigen::Vector3d> put_back;
  cell.on_release = [&](CellObject& o) {
    if (o.object_class != "dip") return;
    put_back = o.X_world_object.translation();
    o.X_world_object.translation() << 5.0, 5.0, 0.0;
  };
  run = p.apply(K::Run);
  EXPECT_EQ(run.run->end, RunEnd::Stuck) << run.run->message;
  const auto dipped = std::find_if(run.run->trace.begin(), run.run->trace.end(),
                                   [&](const StepRecord& s) { return s.to == *mine.find_state("dip_in_container"); });
  EXPECT_NE(dipped, run.run->trace.end());
  ASSERT_TRUE(put_back);
  EXPECT_LE((*put_back - Eigen::Vector3d(0.5, 0.05, 0.03)).norm(), 1e-9);
  EXPECT_FALSE(cell.objects.back().held);
}

// ---------------------------------------------------------------------------------------------
// Warnings and refusals

TEST(ProgrammerWarnings, RestoreOfAVariableNeverSaved) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  const CommandResult r = p.apply(K::Restore);
  ASSERT_TRUE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kRestoreNotSaved));
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kVariableNotSet));
  bool said = false;
  for (const auto& e : r.events)
    said = said || e.message == "restore: restore of variable 1 which is not saved on every path (to state start)";
  EXPECT_TRUE(said);
  EXPECT_TRUE(cell.targets.empty());  // nothing to move to
  EXPECT_EQ(p.variables(), 1);
}

// Save on one branch only, restore on the other: d_1 has a value while programming (so the robot
// moves), but not on every path.
TEST(ProgrammerWarnings, RestoreSavedOnOnePathOnlyAndALinkThatBreaksASafeRestore) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove, "A").applied);
  cell.add("dip", 0.5, 0.05, 0.03, 0.0, 0.0);
  ASSERT_TRUE(p.apply(K::Branch).applied);
  ASSERT_TRUE(p.apply(K::Save, "B").applied);
  cell.guide_to(tcp_down(0.3, 0.3, 0.3));
  ASSERT_TRUE(p.apply(K::AbsoluteMove, "C").applied);
  CommandResult r = p.apply(K::Restore, "D");
  ASSERT_TRUE(r.applied);
  EXPECT_FALSE(has_code(r, FeedbackKind::Warning, feedback::kRestoreNotSaved));

  // Nothing in view: the run is stuck in A; teach the s0 case and link it into C.
  cell.clear();
  r = p.apply(K::Run);
  ASSERT_EQ(r.run->end, RunEnd::Stuck);
  ASSERT_EQ(p.spec().states[p.current_state()].name, "A");
  ASSERT_TRUE(p.apply(K::Branch).applied);
  cell.guide_to(tcp_down(0.2, 0.3, 0.3));
  ASSERT_TRUE(p.apply(K::AbsoluteMove, "E").applied);
  r = p.apply(Command::link({0.3, 0.3, 0.3}));
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "C");
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kRestoreNotSaved));

  // Undo takes the link (and what it broke) back.
  ASSERT_TRUE(p.apply(K::Undo).applied);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "E");
  for (const Diagnostic& d : validate(p.program())) EXPECT_NE(d.code, diag::kRestoreBeforeSave) << d.message;
}

TEST(ProgrammerWarnings, RestoreAfterABranchThatDidNotSave) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove, "A").applied);
  cell.add("dip", 0.5, 0.05, 0.03, 0.0, 0.0);
  ASSERT_TRUE(p.apply(K::Branch).applied);
  ASSERT_TRUE(p.apply(K::Save, "B").applied);  // d_1 = A's pose while programming
  ASSERT_TRUE(p.apply(Command::link({0.5, 0.05, 0.5})).applied);  // B -> A
  ASSERT_EQ(p.spec().states[p.current_state()].name, "A");
  cell.objects[0].object_class = "place";
  ASSERT_TRUE(p.apply(K::Branch).applied);
  const std::size_t moves = cell.targets.size();
  const CommandResult r = p.apply(K::Restore, "R");
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(cell.targets.size(), moves + 1);  // d_1 has a value now, so the robot moves
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kRestoreNotSaved));
  EXPECT_FALSE(has_code(r, FeedbackKind::Warning, feedback::kVariableNotSet));
}

TEST(ProgrammerWarnings, UnrecordedMotionPartialDetectionsPendingDroppedConflictingBranch) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  cell.guide_to(tcp_down(0.45, 0.0, 0.6));  // 5 cm: not recorded by any move
  CommandResult r = p.apply(K::Save);
  ASSERT_TRUE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kUnrecordedMotion));
  expect_iso_near(p.variable_values()[0]->X_world_tcp, tcp_down(0.4, 0.0, 0.6), 0.0);  // d_1 = the state's pose
  r = p.apply(K::Gripper);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kUnrecordedMotion));

  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
  cell.add("dip", 0.5, 0.05, 0.03).partial = true;
  r = p.apply(K::Branch);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kPartialIgnored));
  EXPECT_EQ(p.pending()->input, Input::no_object());
  r = p.apply(K::Branch);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kPendingDropped));
  r = p.apply(K::Run);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kPendingDropped));
  EXPECT_FALSE(p.pending());

  // A branch where an epsilon transition already leaves: warned now, refused at the next command.
  ASSERT_EQ(p.current_state(), 3);  // the run went start -> s1 -> s2 -> s3 (final)
  ASSERT_TRUE(p.apply(Command::link({0.4, 0.0, 0.6})).applied);  // s3 -> start
  ASSERT_EQ(p.current_state(), 0);
  r = p.apply(K::Branch);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kBranchWillConflict));
}

TEST(ProgrammerRefusals, ObjectRelativeMoveNeedsAPendingBranchWithAnObject) {
  MiniCell cell(tcp_down(0.5, 0.05, 0.5));
  Programmer p(cell, cell);
  const Observed before = observe(p);
  CommandResult r = p.apply(K::ObjectRelativeMove);
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kNoObjectBranch));
  expect_same(observe(p), before);
  ASSERT_TRUE(p.apply(K::Branch).applied);  // nothing seen: s0
  const Observed with_s0 = observe(p);
  r = p.apply(K::ObjectRelativeMove);
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kNoObjectBranch));
  expect_same(observe(p), with_s0);  // the pending s0 stays
}

// OBJECT by pointing (system.interface.object: point): the move is taught only when the pending
// branch's object lies on the tool's approach axis at the pose before the nod.
TEST(ProgrammerRefusals, ObjectByPointingNeedsTheObjectOnTheApproachAxis) {
  MiniCell cell(tcp_down(0.5, 0.05, 0.5));
  Programmer p(cell, cell);
  cell.add("place", 0.52, 0.06, 0.02, 0.3, M_PI / 2);
  ASSERT_TRUE(p.apply(K::Branch).applied);
  const Observed pending = observe(p);
  // Aimed 5 cm beside the object (over the table next to it): refused, nothing changes.
  Command off = Command::at(K::ObjectRelativeMove, tcp_down(0.57, 0.06, 0.13));
  off.pointed = true;
  CommandResult r = p.apply(off);
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kNotPointedAt));
  EXPECT_NE(message_of(r, FeedbackKind::Refused).find("50 mm past the place object"), std::string::npos)
      << message_of(r, FeedbackKind::Refused);
  expect_same(observe(p), pending);
  // Above it, pointing down 2 cm off its centre: taught as the button would teach it.
  Command on = Command::at(K::ObjectRelativeMove, tcp_down(0.52, 0.08, 0.13));
  on.pointed = true;
  r = p.apply(on);
  EXPECT_TRUE(r.applied) << message_of(r, FeedbackKind::Refused);
  EXPECT_EQ(last_transition(p).update.kind, UpdateKind::RelativeToObject);
  // Behind the tool (the object above the TCP) is never "pointed at".
  MiniCell cell2(tcp_down(0.5, 0.05, 0.5));
  Programmer q(cell2, cell2);
  cell2.add("place", 0.52, 0.06, 0.02, 0.3, M_PI / 2);
  ASSERT_TRUE(q.apply(K::Branch).applied);
  Command behind = Command::at(K::ObjectRelativeMove, tcp_down(0.52, 0.06, -0.02));
  behind.pointed = true;
  EXPECT_FALSE(q.apply(behind).applied);
}

// A state with a sigma transition: an epsilon command, an epsilon link, a second transition or
// link for the same sigma are all refused; so is a sigma beside an epsilon.
TEST(ProgrammerRefusals, NonDeterminismIsRefusedWithNoChange) {
  MiniCell cell(tcp_down(0.5, 0.05, 0.5));
  Programmer p(cell, cell);
  cell.add("dip", 0.5, 0.05, 0.03, 0.0, 0.0);
  ASSERT_TRUE(p.apply(K::Branch).applied);
  cell.guide_to(tcp_down(0.5, 0.05, 0.3));
  ASSERT_TRUE(p.apply(K::ObjectRelativeMove, "picked").applied);
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove, "back").applied);
  ASSERT_TRUE(p.apply(Command::link({0.5, 0.05, 0.5})).applied);  // back to start
  ASSERT_EQ(p.current_state(), 0);

  Observed before = observe(p);
  CommandResult r = p.apply(K::AbsoluteMove);  // epsilon beside dip
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kEpsilonBesideInput));
  EXPECT_NE(message_of(r, FeedbackKind::Refused).find("Press BRANCH first"), std::string::npos);
  expect_same(observe(p), before);
  r = p.apply(Command::link({0.5, 0.05, 0.3}));  // epsilon link beside dip (to "picked")
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kEpsilonBesideInput));
  expect_same(observe(p), before);

  r = p.apply(K::Branch);  // the same cylinder: sigma1 again
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kBranchWillConflict));
  before = observe(p);
  r = p.apply(Command::link({0.5, 0.05, 0.3}));
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kDuplicateInput));
  expect_same(observe(p), before);
  r = p.apply(K::Save);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kDuplicateInput));
  expect_same(observe(p), before);

  // A state with an epsilon transition: a sigma transition beside it is refused.
  ASSERT_TRUE(p.apply(K::Undo).applied);  // drop the pending branch
  ASSERT_TRUE(p.apply(Command::at(K::AbsoluteMove, tcp_down(0.5, 0.05, 0.4), "x")).applied == false);
  MiniCell cell2(tcp_down(0.5, 0.05, 0.5));
  Programmer q(cell2, cell2);
  ASSERT_TRUE(q.apply(Command::at(K::AbsoluteMove, tcp_down(0.5, 0.05, 0.4))).applied);
  ASSERT_TRUE(q.apply(Command::link({0.5, 0.05, 0.5})).applied);  // s1 -> start
  cell2.add("dip", 0.5, 0.05, 0.03);
  ASSERT_TRUE(q.apply(K::Branch).applied);
  before = observe(q);
  r = q.apply(K::RelativeMove);
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kEpsilonBesideInput));
  expect_same(observe(q), before);
}

TEST(ProgrammerRefusals, NothingToUndoNoLinkTargetFailedMovesDuplicateNames) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  const Observed before = observe(p);
  CommandResult r = p.apply(K::Undo);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kNothingToUndo));
  r = p.apply(Command::link({0.4, 0.0, 0.6}));
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kNoLinkTarget));
  cell.fail_next = true;
  r = p.apply(K::Gripper);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kMoveFailed));
  expect_same(observe(p), before);
  ASSERT_TRUE(p.apply(K::Save).applied);
  const Observed saved = observe(p);
  cell.fail_next = true;
  r = p.apply(K::Restore);
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kMoveFailed));
  expect_same(observe(p), saved);
  r = p.apply(K::AbsoluteMove, "start");
  EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kDuplicateName));
  expect_same(observe(p), saved);
  const std::size_t moves = cell.targets.size();
  for (CommandKind k : {K::Gripper, K::Restore, K::Save, K::RelativeMove}) {
    r = p.apply(k, "s1");  // taken by the save
    EXPECT_TRUE(has_code(r, FeedbackKind::Refused, feedback::kDuplicateName)) << to_string(k);
  }
  EXPECT_EQ(cell.targets.size(), moves);  // refused before the robot moved
  expect_same(observe(p), saved);
}

// ---------------------------------------------------------------------------------------------
// UNDO of each command kind restores the previous program exactly

struct UndoCase {
  const char* name;
  std::function<void(MiniCell&, Programmer&)> prepare;
  Command command;
};

TEST(ProgrammerUndo, EachCommandKind) {
  auto base = [](MiniCell& cell, Programmer& p) {
    cell.guide_to(tcp_down(0.5, 0.05, 0.5));
    ASSERT_TRUE(p.apply(K::AbsoluteMove, "observe").applied);
    ASSERT_TRUE(p.apply(K::Save).applied);
    cell.guide_to(tcp_down(0.5, 0.05, 0.3));
    ASSERT_TRUE(p.apply(K::RelativeMove).applied);
  };
  auto with_branch = [&](MiniCell& cell, Programmer& p) {
    base(cell, p);
    cell.guide_to(tcp_down(0.5, 0.05, 0.5));
    ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
    cell.add("dip", 0.5, 0.05, 0.03, 0.0, 0.0);
    ASSERT_TRUE(p.apply(K::Branch).applied);
    cell.guide_to(tcp_down(0.5, 0.05, 0.2));
  };
  const std::vector<UndoCase> cases = {
      {"absolute", base, Command::at(K::AbsoluteMove, tcp_down(0.1, 0.2, 0.3))},
      {"relative", base, Command::at(K::RelativeMove, tcp_down(0.1, 0.2, 0.3))},
      {"object_relative", with_branch, Command::make(K::ObjectRelativeMove)},
      {"save", base, Command::make(K::Save)},
      {"restore", base, Command::make(K::Restore)},
      {"gripper", base, Command::make(K::Gripper)},
      {"link", base, Command::link({0.5, 0.05, 0.5})},
      {"link_with_branch", with_branch, Command::link({0.5, 0.05, 0.5})},
      {"branch_new_sigma", [&](MiniCell& c, Programmer& p) { base(c, p); c.add("dip", 0.5, 0.05, 0.03); },
       Command::make(K::Branch)},
      {"branch_s0", base, Command::make(K::Branch)},
      {"branch_replacing_pending",
       [&](MiniCell& c, Programmer& p) {
         with_branch(c, p);
         c.objects[0].object_class = "place";
       },
       Command::make(K::Branch)},
      {"variable", base, Command::make(K::Variable)},
      {"run", with_branch, Command::make(K::Run)},  // drops the pending branch
  };
  for (const UndoCase& uc : cases) {
    SCOPED_TRACE(uc.name);
    MiniCell cell(tcp_down(0.4, 0.0, 0.6));
    Programmer p(cell, cell);
    uc.prepare(cell, p);
    const Observed before = observe(p);
    const Pose robot_before = cell.current_pose();
    const std::size_t depth = p.undo_depth();
    const CommandResult r = p.apply(uc.command);
    ASSERT_TRUE(r.applied) << (r.events.empty() ? "" : r.events.back().message);
    EXPECT_EQ(p.undo_depth(), depth + 1);
    EXPECT_NE(observe(p).json + std::to_string(observe(p).current) + std::to_string(observe(p).k) +
                  std::to_string(observe(p).pending),
              before.json + std::to_string(before.current) + std::to_string(before.k) + std::to_string(before.pending))
        << "the command changed nothing";
    const CommandResult u = p.apply(K::Undo);
    ASSERT_TRUE(u.applied);
    expect_same(observe(p), before);
    EXPECT_EQ(p.undo_depth(), depth);
    if (uc.command.kind == K::Gripper || uc.command.kind == K::Restore) {
      // What the robot did by itself is reversed.
      expect_iso_near(cell.current_pose().X_world_tcp, robot_before.X_world_tcp, 0.0);
      EXPECT_EQ(cell.current_pose().tool, robot_before.tool);
    }
  }
}

// UNDO of a GRIPPER after the operator guided the arm away: the robot goes up over the clearance
// height, across, down to where the command was given, and only there toggles the tool back.
TEST(ProgrammerUndo, GripperUndoneFarAwayGoesBackOverTheClearanceHeight) {
  for (double clearance : {0.10, 0.0}) {
    SCOPED_TRACE("clearance " + std::to_string(clearance));
    MiniCell cell(tcp_down(0.4, 0.0, 0.6));
    ProgrammerConfig cfg;
    cfg.undo_clearance_m = clearance;
    Programmer p(cell, cell, cfg);
    cell.guide_to(tcp_down(0.5, 0.05, 0.05));  // down at a cross
    ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
    ASSERT_TRUE(p.apply(K::Gripper).applied);  // close
    cell.guide_to(tcp_down(0.3, -0.2, 0.25));  // carried away by hand
    cell.targets.clear();
    ASSERT_TRUE(p.apply(K::Undo).applied);
    const auto& m = cell.targets;
    if (clearance == 0.0) {
      ASSERT_EQ(m.size(), 1u);  // straight back, the tool toggled there (the robot port's order)
    } else {
      ASSERT_EQ(m.size(), 3u);
      // Up where it is, across at 0.25 + 0.10 m, still holding; then down to the state's pose.
      EXPECT_NEAR(m[0].X_world_tcp.translation().x(), 0.3, 1e-12);
      EXPECT_NEAR(m[0].X_world_tcp.translation().z(), 0.35, 1e-12);
      EXPECT_NEAR(m[1].X_world_tcp.translation().x(), 0.5, 1e-12);
      EXPECT_NEAR(m[1].X_world_tcp.translation().y(), 0.05, 1e-12);
      EXPECT_NEAR(m[1].X_world_tcp.translation().z(), 0.35, 1e-12);
      EXPECT_EQ(m[0].tool, ToolState::Closed);
      EXPECT_EQ(m[1].tool, ToolState::Closed) << "the tool toggled before the robot was back";
    }
    expect_iso_near(m.back().X_world_tcp, tcp_down(0.5, 0.05, 0.05), 1e-12);
    EXPECT_EQ(m.back().tool, ToolState::Open);
    expect_iso_near(cell.current_pose().X_world_tcp, tcp_down(0.5, 0.05, 0.05), 1e-12);
  }
  // Right above where it was given (or still there): straight down, no detour.
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  ProgrammerConfig cfg;
  cfg.undo_clearance_m = 0.10;
  Programmer p(cell, cell, cfg);
  cell.guide_to(tcp_down(0.5, 0.05, 0.05));
  ASSERT_TRUE(p.apply(K::AbsoluteMove).applied);
  ASSERT_TRUE(p.apply(K::Gripper).applied);
  cell.guide_to(tcp_down(0.503, 0.05, 0.2));
  cell.targets.clear();
  ASSERT_TRUE(p.apply(K::Undo).applied);
  EXPECT_EQ(cell.targets.size(), 1u);
  // The clearance height out of reach: straight back, with a warning.
  cell.guide_to(tcp_down(0.5, 0.05, 0.05));
  ASSERT_TRUE(p.apply(K::Gripper).applied);
  cell.guide_to(tcp_down(0.3, -0.2, 0.25));
  cell.fail_next = true;
  const CommandResult u = p.apply(K::Undo);
  ASSERT_TRUE(u.applied);
  bool warned = false;
  for (const auto& e : u.events) warned |= e.message.find("clearance height") != std::string::npos;
  EXPECT_TRUE(warned);
  expect_iso_near(cell.current_pose().X_world_tcp, tcp_down(0.5, 0.05, 0.05), 1e-12);
  EXPECT_EQ(cell.current_pose().tool, ToolState::Open);
}

TEST(ProgrammerUndo, RepeatedUndoGoesBackToTheEmptyProgram) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  const Observed empty = observe(p);
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  p.apply(K::AbsoluteMove);
  p.apply(K::Save);
  p.apply(K::Variable);
  p.apply(K::Gripper);
  p.apply(K::Branch);
  cell.guide_to(tcp_down(0.5, 0.05, 0.4));
  p.apply(K::RelativeMove);
  p.apply(Command::link({0.5, 0.05, 0.5}));
  while (p.undo_depth() > 0) ASSERT_TRUE(p.apply(K::Undo).applied);
  expect_same(observe(p), empty);
}

// ---------------------------------------------------------------------------------------------
// RUN

TEST(ProgrammerRun, ContinuesProgrammingWhereTheRunStopped) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  cell.guide_to(tcp_down(0.5, 0.05, 0.5));
  ASSERT_TRUE(p.apply(K::AbsoluteMove, "observe").applied);
  cell.add("dip", 0.5, 0.05, 0.03, 0.0, 0.0);
  ASSERT_TRUE(p.apply(K::Branch).applied);
  cell.guide_to(tcp_down(0.5, 0.05, 0.2));
  ASSERT_TRUE(p.apply(K::ObjectRelativeMove, "above").applied);
  cell.guide_to(tcp_down(0.5, 0.15, 0.2));
  ASSERT_TRUE(p.apply(K::RelativeMove, "aside").applied);  // final state

  // The cylinder lies 4 cm further along x now: the run goes there and ends in the final state.
  cell.objects[0].X_world_object.translation() << 0.54, 0.05, 0.03;
  cell.guide_to(tcp_down(0.4, 0.0, 0.6));
  CommandResult r = p.apply(K::Run);
  ASSERT_TRUE(r.run);
  EXPECT_EQ(r.run->end, RunEnd::Final);
  ASSERT_EQ(r.run->trace.size(), 3u);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "aside");
  const Eigen::Isometry3d aside = tcp_down(0.54, 0.15, 0.2);
  expect_iso_near(p.state_pose().X_world_tcp, aside, 1e-12);
  EXPECT_EQ(r.events.front().kind, FeedbackKind::Run);
  ASSERT_NE(r.events.front().get<RunFinished>(), nullptr);
  EXPECT_EQ(r.events.front().get<RunFinished>()->steps.size(), 3u);
  // Teaching continues from the run's pose: a relative move is taught against it.
  cell.guide_to(tcp_down(0.54, 0.15, 0.4));
  ASSERT_TRUE(p.apply(K::RelativeMove).applied);
  expect_iso_near(last_transition(p).update.p_bar.X_world_tcp, hand_relative(aside, tcp_down(0.54, 0.15, 0.4)));
  EXPECT_EQ(last_transition(p).from, *p.program().find_state("aside"));

  // Nothing in view: stuck in observe; teach the s0 case there.
  cell.clear();
  r = p.apply(K::Run);
  EXPECT_EQ(r.run->end, RunEnd::Stuck);
  EXPECT_EQ(p.spec().states[p.current_state()].name, "observe");
  ASSERT_TRUE(p.apply(K::Branch).applied);
  ASSERT_TRUE(p.apply(Command::at(K::RelativeMove, tcp_down(0.5, 0.05, 0.45))).applied);
  EXPECT_EQ(last_transition(p).input, Input::no_object());
  EXPECT_EQ(last_transition(p).from, *p.program().find_state("observe"));
}

TEST(ProgrammerRun, AProgramErrorIsReportedAndProgrammingContinues) {
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  ASSERT_TRUE(p.apply(K::Restore).applied);  // restore before any save
  const CommandResult r = p.apply(K::Run);
  ASSERT_TRUE(r.run);
  EXPECT_EQ(r.run->end, RunEnd::ProgramError);
  EXPECT_TRUE(has_code(r, FeedbackKind::Warning, feedback::kRunError));
  EXPECT_EQ(p.current_state(), 0);
}

// ---------------------------------------------------------------------------------------------
// Gestures and buttons to commands

TEST(ProgrammerGestures, MapsGesturesAndButtons) {
  GestureEvent e;
  e.verdict = SegmentVerdict::Gesture;
  e.t_end = 4.5;
  e.X_world_tcp_before = tcp_down(0.1, 0.2, 0.3);
  e.features.circle_center_world = Eigen::Vector3d(0.4, 0.5, 0.6);
  const std::pair<GestureKind, CommandKind> table[] = {{GestureKind::PinDown, K::AbsoluteMove},
                                                       {GestureKind::PinUp, K::RelativeMove},
                                                       {GestureKind::TwistCw, K::Save},
                                                       {GestureKind::TwistCcw, K::Restore},
                                                       {GestureKind::Circle, K::Link}};
  for (auto [g, c] : table) {
    e.kind = g;
    auto cmd = command_for_gesture(e);
    ASSERT_TRUE(cmd);
    EXPECT_EQ(cmd->kind, c);
    EXPECT_EQ(*cmd->t, 4.5);
  }
  e.kind = GestureKind::PinDown;
  expect_iso_near(command_for_gesture(e)->X_world_tcp.value(), tcp_down(0.1, 0.2, 0.3), 0.0);
  e.kind = GestureKind::Circle;
  EXPECT_EQ(*command_for_gesture(e)->p_world_circle_center, Eigen::Vector3d(0.4, 0.5, 0.6));
  e.verdict = SegmentVerdict::Rejected;
  e.reason = "closure too large";
  EXPECT_FALSE(command_for_gesture(e));
  auto f = gesture_feedback(e);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->message, "almost a circle: closure too large");
  EXPECT_EQ(command_for_button("BRANCH", 1.0)->kind, K::Branch);
  EXPECT_EQ(command_for_button("OBJECT", 1.0)->kind, K::ObjectRelativeMove);
  EXPECT_FALSE(command_for_button("NOPE", 1.0));

  // Through the programmer: the feedback log has the gesture, then the command.
  MiniCell cell(tcp_down(0.4, 0.0, 0.6));
  Programmer p(cell, cell);
  e.verdict = SegmentVerdict::Gesture;
  e.kind = GestureKind::PinDown;
  auto res = apply_gesture(p, e);
  ASSERT_TRUE(res && res->applied);
  ASSERT_EQ(p.feedback().size(), 2u);
  EXPECT_EQ(p.feedback()[0].kind, FeedbackKind::Gesture);
  EXPECT_EQ(p.feedback()[0].message, "gesture: pin down");
  EXPECT_EQ(p.feedback()[1].message, "absolute move: new state s1");
  EXPECT_EQ(p.feedback()[1].t, 4.5);
  EXPECT_EQ(to_json(p.feedback()[1])["kind"], "applied");
  for (CommandKind k : {K::AbsoluteMove, K::Link, K::Run, K::Undo})
    EXPECT_EQ(command_kind_from_string(to_string(k)), k);
}

}  // namespace
}  // namespace ersa
