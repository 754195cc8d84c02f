#include <gtest/gtest.h>

#include "ersa/interpreter.hpp"
#include "fake_ports_support.hpp"
#include "program_builder_support.hpp"

using namespace ersa;
using namespace ersa::testing;

namespace {

const Eigen::Vector3d kLo(0.4, -0.1, -0.1), kHi(0.6, 0.2, 0.2);

// q0 --sigma_a/abs--> qa ; q0 --sigma_b/abs--> qb ; q0 --s0/abs--> qn
Program branching_program(bool with_s0) {
  SpecBuilder b;
  auto q0 = b.state("observe"), qa = b.state("a"), qb = b.state("b"), qn = b.state("none");
  int sa = b.input("a", {box_condition("red", kLo, kHi)});
  int sb = b.input("b", {box_condition("blue", kLo, kHi)});
  b.add(q0, qb, Input::branch(sb), Update::absolute(pose_at(0, 0, 0.2)));  // file order b before a
  b.add(q0, qa, Input::branch(sa), Update::absolute(pose_at(0, 0, 0.1)));
  if (with_s0) b.add(q0, qn, Input::no_object(), Update::absolute(pose_at(0, 0, 0.3)));
  return b.initial(q0).build();
}

}  // namespace

TEST(Select, EpsilonFiresWithoutPerception) {
  SpecBuilder b;
  auto q0 = b.state("a"), q1 = b.state("b");
  b.add(q0, q1, Input::epsilon(), Update::save(1)).variables(1);
  Program p = b.build();
  EXPECT_FALSE(needs_perception(p, q0));
  auto sel = select_transition(p, q0, nullptr);
  EXPECT_EQ(sel.kind, Selection::Kind::Fire);
  EXPECT_EQ(sel.transition, 0);
  EXPECT_EQ(select_transition(p, q1, nullptr).kind, Selection::Kind::Final);
}

TEST(Select, SigmaInSigmaOrderNotFileOrder) {
  Program p = branching_program(true);
  PerceptionResult seen;
  seen.detections = {detection_at("blue", 0.5, 0.0, 0.02), detection_at("red", 0.5, 0.1, 0.02)};
  auto sel = select_transition(p, 0, &seen);
  ASSERT_EQ(sel.kind, Selection::Kind::Fire);
  EXPECT_EQ(p.transitions()[sel.transition].to, 1);  // "a" is first in Sigma
  ASSERT_TRUE(sel.X_world_object);
  EXPECT_NEAR(sel.X_world_object->translation().y(), 0.1, 1e-12);
}

TEST(Select, SecondSigmaWhenFirstDoesNotMatch) {
  Program p = branching_program(true);
  PerceptionResult seen;
  seen.detections = {detection_at("blue", 0.5, 0.0, 0.02), detection_at("red", 0.9, 0.9, 0.02)};  // red outside
  auto sel = select_transition(p, 0, &seen);
  ASSERT_EQ(sel.kind, Selection::Kind::Fire);
  EXPECT_EQ(p.transitions()[sel.transition].to, 2);
}

TEST(Select, NoObjectFiresS0ElseWait) {
  PerceptionResult empty;
  auto with = select_transition(branching_program(true), 0, &empty);
  ASSERT_EQ(with.kind, Selection::Kind::Fire);
  EXPECT_EQ(with.transition, 2);
  EXPECT_FALSE(with.X_world_object);
  EXPECT_EQ(select_transition(branching_program(false), 0, &empty).kind, Selection::Kind::Wait);
}

TEST(Select, PartialDetectionsNeverMatch) {
  PerceptionResult seen;
  seen.detections = {detection_at("red", 0.5, 0.0, 0.02)};
  seen.detections[0].partial = true;
  EXPECT_EQ(select_transition(branching_program(false), 0, &seen).kind, Selection::Kind::Wait);
}

TEST(Select, ConeRegionScalesWithCameraHeight) {
  ConeRegion cone;
  cone.half_angle = 20.0 * M_PI / 180.0;
  cone.range_min = 0.05;
  cone.range_max = 1.0;
  Eigen::Isometry3d X_world_camera = Eigen::Isometry3d::Identity();
  X_world_camera.linear() = R_down();  // optical z down
  X_world_camera.translation() << 0.3, -0.3, 0.15;
  EXPECT_TRUE(in_region(cone, X_world_camera, {0.3, -0.3, 0.02}));
  EXPECT_FALSE(in_region(cone, X_world_camera, {0.3, -0.4, 0.02}));  // neighbour cross
  X_world_camera.translation() << 0.3, -0.3, 0.5;
  EXPECT_TRUE(in_region(cone, X_world_camera, {0.3, -0.4, 0.02}));  // higher: wider footprint
  EXPECT_FALSE(in_region(cone, X_world_camera, {0.3, -0.3, 0.49}));  // below range_min
}

TEST(Select, MultiPairInputNeedsDistinctDetections) {
  SpecBuilder b;
  auto q0 = b.state("q0"), q1 = b.state("q1");
  int s = b.input("two_red", {box_condition("red", kLo, kHi), box_condition("red", kLo, kHi)});
  b.add(q0, q1, Input::branch(s), Update::relative(offset(0, 0, 0)));
  Program p = b.build();
  PerceptionResult one;
  one.detections = {detection_at("red", 0.5, 0, 0.02)};
  EXPECT_EQ(select_transition(p, q0, &one).kind, Selection::Kind::Wait);
  one.detections.push_back(detection_at("red", 0.45, 0.05, 0.02));
  EXPECT_EQ(select_transition(p, q0, &one).kind, Selection::Kind::Fire);
}

TEST(FoldYaw, CubeFoldsToNearestQuarterTurnCylinderToReference) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(1.45, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // ~83 deg
  const double cube = yaw_of(fold_object_yaw(X, M_PI / 2, 0.0).linear());
  EXPECT_NEAR(cube, 1.45 - M_PI / 2, 1e-12);
  EXPECT_NEAR(yaw_of(fold_object_yaw(X, 0.0, 0.2).linear()), 0.2, 1e-12);
  EXPECT_NEAR(yaw_of(fold_object_yaw(X, 2 * M_PI, 0.0).linear()), 1.45, 1e-12);  // no symmetry
}

TEST(Run, EndsAtFinalStateWithTrace) {
  SpecBuilder b;
  auto q0 = b.state("start"), q1 = b.state("up"), q2 = b.state("saved"), q3 = b.state("back");
  b.add(q0, q1, Input::epsilon(), Update::relative(offset(0, 0, -0.1)));
  b.add(q1, q2, Input::epsilon(), Update::save(1));
  b.add(q2, q3, Input::epsilon(), Update::absolute(pose_at(0.5, 0, 0.5)));
  Program p = b.variables(1).build();
  InstantRobot robot(pose_at(0.5, 0, 0.3));
  ScriptedPerception eyes;
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunResult r = run(p, st, robot, eyes);
  EXPECT_EQ(r.end, RunEnd::Final);
  ASSERT_EQ(r.trace.size(), 3u);
  EXPECT_EQ(eyes.calls, 0);
  EXPECT_FALSE(r.trace[1].moved);  // save moves nothing
  EXPECT_EQ(robot.targets.size(), 2u);
  EXPECT_NEAR(r.trace[0].target.X_world_tcp.translation().z(), 0.4, 1e-12);
  ASSERT_TRUE(st.variables[0]);
  EXPECT_NEAR(st.variables[0]->X_world_tcp.translation().z(), 0.4, 1e-12);
  EXPECT_EQ(st.state, q3);
}

TEST(Run, WaitsAndReperceivesUntilObjectArrives) {
  Program p = branching_program(false);
  InstantRobot robot(pose_at(0.5, 0, 0.5), 1.0);
  ScriptedPerception eyes;
  eyes.scene = [&] {
    PerceptionResult r;
    if (robot.now() >= 3.0) r.detections = {detection_at("red", 0.5, 0, 0.02)};
    return r;
  };
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunOptions opt;
  opt.perceive_interval = 0.5;
  RunResult r = run(p, st, robot, eyes, opt);
  EXPECT_EQ(r.end, RunEnd::Final);
  ASSERT_EQ(r.trace.size(), 1u);
  EXPECT_GE(r.trace[0].t, 3.0);
  EXPECT_EQ(eyes.calls, 7);  // t = 0, 0.5, ..., 3.0
}

TEST(Run, IdleTimeoutEndsNormally) {
  Program p = branching_program(false);
  InstantRobot robot(pose_at(0.5, 0, 0.5));
  ScriptedPerception eyes;
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunOptions opt;
  opt.idle_timeout = 5.0;
  RunResult r = run(p, st, robot, eyes, opt);
  EXPECT_EQ(r.end, RunEnd::Idle);
  EXPECT_TRUE(r.trace.empty());
  EXPECT_GE(robot.now(), 5.0);
}

TEST(Run, StopWhenStuckForProgramming) {
  Program p = branching_program(false);
  InstantRobot robot(pose_at(0.5, 0, 0.5));
  ScriptedPerception eyes;
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunOptions opt;
  opt.stop_when_stuck = true;
  EXPECT_EQ(run(p, st, robot, eyes, opt).end, RunEnd::Stuck);
  EXPECT_EQ(eyes.calls, 1);
}

TEST(Run, RestoreOfUnsetVariableIsProgramError) {
  SpecBuilder b;
  auto q0 = b.state("a"), q1 = b.state("b");
  b.add(q0, q1, Input::epsilon(), Update::restore(1));
  Program p = b.variables(1).build();
  InstantRobot robot(pose_at(0.5, 0, 0.5));
  ScriptedPerception eyes;
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunResult r = run(p, st, robot, eyes);
  EXPECT_EQ(r.end, RunEnd::ProgramError);
  EXPECT_NE(r.message.find("not set"), std::string::npos);
  EXPECT_EQ(st.state, q0);
}

TEST(Run, MoveFailureEndsRunAndKeepsState) {
  SpecBuilder b;
  auto q0 = b.state("a"), q1 = b.state("b");
  b.add(q0, q1, Input::epsilon(), Update::absolute(pose_at(2, 0, 0)));
  Program p = b.build();
  InstantRobot robot(pose_at(0.5, 0, 0.5));
  robot.fail_next = true;
  ScriptedPerception eyes;
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunResult r = run(p, st, robot, eyes);
  EXPECT_EQ(r.end, RunEnd::MoveFailed);
  EXPECT_EQ(r.trace.back().outcome, MoveOutcome::Unreachable);
  EXPECT_EQ(st.state, q0);
}

TEST(Run, StepLimitStopsEndlessEpsilonLoop) {
  SpecBuilder b;
  auto q0 = b.state("a"), q1 = b.state("b");
  b.add(q0, q1, Input::epsilon(), Update::relative(offset(0.01, 0, 0)));
  b.add(q1, q0, Input::epsilon(), Update::relative(offset(-0.01, 0, 0)));
  Program p = b.build();
  InstantRobot robot(pose_at(0.5, 0, 0.5));
  ScriptedPerception eyes;
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunOptions opt;
  opt.max_steps = 25;
  RunResult r = run(p, st, robot, eyes, opt);
  EXPECT_EQ(r.end, RunEnd::StepLimit);
  EXPECT_EQ(r.trace.size(), 25u);
}

TEST(Run, LinkMovesNothing) {
  SpecBuilder b;
  auto q0 = b.state("a"), q1 = b.state("b"), q2 = b.state("c");
  b.add(q0, q1, Input::epsilon(), Update::absolute(pose_at(0.4, 0, 0.4)));
  b.add(q1, q2, Input::epsilon(), Update::relative(offset(0, 0, 0)));  // link-like identity, same tool
  Program p = b.build();
  InstantRobot robot(pose_at(0.5, 0, 0.5));
  ScriptedPerception eyes;
  ExecutionState st = make_execution_state(p, robot.current_pose());
  RunResult r = run(p, st, robot, eyes);
  ASSERT_EQ(r.trace.size(), 2u);
  EXPECT_FALSE(r.trace[1].moved);
  EXPECT_EQ(robot.targets.size(), 1u);
}
