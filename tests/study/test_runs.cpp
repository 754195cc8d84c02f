// The reference program and its mutants, run in the Bullet cell with ground-truth perception and
// judged by the task checker.

#include "study/result_json.hpp"
#include "study_support.hpp"

using namespace study;
using namespace study::test;

// 8 arrivals of both classes, cross 1 occupied at the start (so the loop must skip it): every
// object correct. Three cubes fill the three free crosses; a fourth would have nowhere to go.
TEST(StudyRun, ReferenceProgramHandlesEveryObject) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"dip", "place", "dip", "place", "dip", "dip", "place", "dip"};
  s.fixture("crosses").occupied = {1};
  const auto out = run(s, program_from(reference_json()));
  SCOPED_TRACE(describe(out));
  EXPECT_EQ(out.run.end, ersa::RunEnd::Idle) << out.run.message;
  EXPECT_EQ(out.report.objects_total, 8);
  EXPECT_EQ(out.report.objects_correct, 8);
  // The crosses fill right to left around the occupied one.
  std::vector<int> crosses;
  for (const auto& o : out.report.objects)
    if (o.role == "place") crosses.push_back(o.expected_cross);
  EXPECT_EQ(crosses, (std::vector<int>{0, 2, 3}));
  for (const auto& o : out.report.objects) {
    if (o.role != "dip") continue;
    EXPECT_TRUE(o.dipped);
    EXPECT_GE(o.dip_depth_mm, 30.0);
    EXPECT_LT(o.position_error_mm, 10.0);
  }
}

// ---- Mutants of the reference program: each fails with its own named reason.

namespace {
task::Scenario one_place_cross0_occupied() {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"place"};
  s.fixture("crosses").occupied = {0};
  return s;
}
task::Scenario one_dip() {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"dip"};
  return s;
}
}  // namespace

TEST(StudyMutant, SaveRemovedIsAProgramError) {
  auto p = reference_json();
  auto& tr = p["transitions"];
  for (std::size_t i = 0; i < tr.size(); ++i)
    if (tr[i]["from"] == "dip_closed" && tr[i]["to"] == "dip_saved") {
      tr.erase(i);
      break;
    }
  transition(p, "dip_saved", "dip_lifted")["from"] = "dip_closed";
  const auto out = run(one_dip(), program_from(p));
  SCOPED_TRACE(describe(out));
  EXPECT_EQ(out.run.end, ersa::RunEnd::ProgramError);
  ASSERT_EQ(out.report.objects.size(), 1u);
  EXPECT_EQ(out.report.objects[0].outcome, Outcome::ProgramError);
  EXPECT_TRUE(out.report.objects[0].dipped);  // it got as far as the container
}

// The participant saved the observation pose in d2 and restores d2 instead of d1: the robot
// carries the cylinder back up to the observation pose and opens there (restore includes the tool).
TEST(StudyMutant, RestoreOfTheWrongVariableDropsTheObject) {
  auto p = reference_json();
  p["variables"] = 2;
  transition(p, "start", "observe")["to"] = "start_at_observe";
  p["states"].push_back({{"name", "start_at_observe"}, {"taught_position", {0.5, 0.05, 0.5}}});
  p["transitions"].push_back({{"from", "start_at_observe"}, {"to", "observe"}, {"input", "epsilon"},
                              {"update", {{"kind", "save"}, {"variable", 2}}}});
  transition(p, "dip_via", "dip_restored")["update"]["variable"] = 2;
  const auto out = run(one_dip(), program_from(p));
  SCOPED_TRACE(describe(out));
  ASSERT_EQ(out.report.objects.size(), 1u);
  EXPECT_EQ(out.report.objects[0].outcome, Outcome::Dropped);
  EXPECT_TRUE(out.report.objects[0].dipped);
}

// One step to the right of the occupied rightmost cross is (0.30, -0.20): the arm's IK has no
// solution within the joint limits there with the gripper down, so the reversed step is reported
// unreachable before the cube could be put on the wrong spot.
TEST(StudyMutant, LoopStepInTheWrongDirectionIsUnreachable) {
  auto p = reference_json();
  auto& pos = transition(p, "cross_check", "cross_next")["update"]["pose"]["position"];
  pos[1] = -pos[1].get<double>();  // one cross to the right instead of the left
  const auto out = run(one_place_cross0_occupied(), program_from(p));
  SCOPED_TRACE(describe(out));
  ASSERT_EQ(out.report.objects.size(), 1u);
  EXPECT_EQ(out.run.end, ersa::RunEnd::MoveFailed);
  EXPECT_EQ(out.last_move, ersa::MoveOutcome::Unreachable);
  EXPECT_EQ(out.report.objects[0].outcome, Outcome::Unreachable);
  ASSERT_FALSE(out.run.trace.empty());
  EXPECT_NEAR(out.run.trace.back().target.X_world_tcp.translation().y(), -0.20, 1e-6);
}

TEST(StudyMutant, LoopLinkMissingLeavesTheCubeUnplaced) {
  auto p = reference_json();
  auto& tr = p["transitions"];
  for (std::size_t i = 0; i < tr.size(); ++i)
    if (tr[i]["from"] == "cross_next" && tr[i]["to"] == "cross_check") {
      tr.erase(i);
      break;
    }
  const auto out = run(one_place_cross0_occupied(), program_from(p));
  SCOPED_TRACE(describe(out));
  EXPECT_EQ(out.run.end, ersa::RunEnd::Final);
  ASSERT_EQ(out.report.objects.size(), 1u);
  EXPECT_EQ(out.report.objects[0].outcome, Outcome::NotPlaced);
}

// The pick taught as an absolute move at the rectangle's centre: with arrival poses spread over
// the rectangle the pads close beside the cylinder, the program dips nothing, comes back, sees the
// cylinder again and loops until the run's time limit.
TEST(StudyMutant, AbsoluteInsteadOfObjectRelativePickNeverGraspsAndTimesOut) {
  auto p = reference_json();
  auto& u = transition(p, "observe", "dip_above")["update"];
  u["kind"] = "absolute";
  u["pose"]["position"] = {0.50, 0.05, 0.03 + 0.005 + 0.10};
  task::Scenario s = one_dip();
  s.arrivals.position_range = {0.05, 0.03};
  s.arrivals.yaw_range = {-0.8, 0.8};
  s.random_seed = 3;
  CellRunConfig cfg;
  cfg.time_limit = 100.0;
  const auto out = run(s, program_from(p), cfg);
  SCOPED_TRACE(describe(out));
  ASSERT_EQ(out.report.objects.size(), 1u);
  const auto& a = out.report.objects[0];
  const double offset = 1000 * std::hypot(a.X_pickup->translation().x() - 0.50, a.X_pickup->translation().y() - 0.05);
  ASSERT_GT(offset, 10.0) << "the seed must put the object off the centre";
  EXPECT_EQ(out.run.end, ersa::RunEnd::TimeLimit);
  EXPECT_FALSE(a.grasped);
  EXPECT_EQ(a.outcome, Outcome::Timeout);
}

// Closed fingers come down on the cylinder: the contact stops the approach.
TEST(StudyMutant, GripperNeverOpenedCollides) {
  auto p = reference_json();
  for (auto& t : p["transitions"])
    if (t["update"].contains("pose") && t["update"]["pose"]["tool"] == "open") t["update"]["pose"]["tool"] = "closed";
  const auto out = run(one_dip(), program_from(p));
  SCOPED_TRACE(describe(out));
  ASSERT_EQ(out.report.objects.size(), 1u);
  EXPECT_NE(out.report.objects[0].outcome, Outcome::Correct);
  EXPECT_EQ(out.run.end, ersa::RunEnd::MoveFailed);
  EXPECT_EQ(out.report.objects[0].outcome, Outcome::Collision);
}

// ---- Determinism: the same seed gives the same result.json, bit for bit.
TEST(StudyRun, SameSeedTwiceGivesIdenticalResultJson) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"dip"};
  s.random_seed = 11;
  const ersa::Program p = program_from(reference_json());
  ResultMeta meta;
  meta.seed = s.random_seed;
  const auto a = run(s, p), b = run(s, p);
  const std::string ja = to_json(run_report(a, meta, Rubric::default_rubric())).dump();
  const std::string jb = to_json(run_report(b, meta, Rubric::default_rubric())).dump();
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(a.final_state_hash, b.final_state_hash);
  EXPECT_EQ(a.report.objects_correct, 1) << describe(a);
  EXPECT_EQ(trace_to_jsonl(p, a.run), trace_to_jsonl(p, b.run));
}

#include "study/cell_views.hpp"

// The acceptance case of the execution issue with the real eye-in-hand camera and detector (not
// ground truth): 8 arrivals of both classes, a cross occupied at the start, every object correct.
TEST(StudyRun, ReferenceProgramWithTheWristCameraHandlesEveryObject) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"dip", "place", "dip", "place", "dip", "dip", "place", "dip"};
  s.fixture("crosses").occupied = {1};
  auto out = run_in_cell(s, program_from(reference_json()), wrist_camera_perception_factory(11));
  ASSERT_TRUE(out) << out.error().message;
  SCOPED_TRACE(describe(*out));
  EXPECT_EQ(out->run.end, ersa::RunEnd::Idle) << out->run.message;
  EXPECT_EQ(out->report.objects_total, 8);
  EXPECT_EQ(out->report.objects_correct, 8);
}
