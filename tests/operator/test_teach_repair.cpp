// Repairs after a failed final test run: a participant who forgets the save and does not
// notice the restore-before-save warning finds out in the test run after teaching (the run stops
// with "restore of pose variable 1 which is not set"), reads that feedback, undoes back to the
// state the save belongs after, saves, re-teaches the rest, tests again, and ends with a correct
// program. With no repairs allowed, the same participant gives up (an explicit outcome). Before
// every test run the researcher resets the marks; with an undo clearance the rewind still ends in
// the reference structure.
// Whole teach sessions (~30-60 s CPU each; label operator_acceptance).
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include "shipped_inputs.hpp"

#include "ersa/program_json.hpp"
#include "operator/diagnosis.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/virtual_operator.hpp"
#include "task/scenario_yaml.hpp"
#include "world/stepping.hpp"

namespace ersa::op {
namespace {

const std::string kRoot = ERSA_SOURCE_DIR;

struct Inputs {
  task::Scenario scenario;
  Plan plan;
  Profile profile;
  Program reference;
};

Inputs inputs(int max_repairs) {
  auto s = task::load_scenario_file(kRoot + "/scenarios/dip_or_place.yaml");
  auto p = load_plan_file(shipped_plan_path());
  auto f = load_profile_file(profile_path("expert"));
  auto r = load_program_file(kRoot + "/scenarios/programs/dip_or_place.json");
  if (!s || !p || !f || !r) throw std::runtime_error("cannot load the shipped scenario, plan, profile or reference program");
  Inputs in{*s, *p, *f, *r};
  in.profile.errors.forgot_save = 1.0;                // the one save step of the plan is forgotten
  in.profile.recovery.notice_restore_warning = 0.0;   // ... and the warning goes unnoticed
  in.profile.recovery.notice_failed_run = 1.0;
  in.profile.recovery.max_repairs = max_repairs;
  return in;
}

// The forgetting expert of `inputs(2)` teaching with session seed 2 (no keyframes).
Expected<TeachResult> teach_forgetter(const Inputs& in, double undo_clearance_m = 0.0) {
  TeachOptions opt;
  opt.seed = 2;
  opt.keyframes = false;
  opt.settings.session.programmer.undo_clearance_m = undo_clearance_m;
  return teach(in.scenario, in.plan, in.profile, opt);
}

using test::notes_of;

// A participant whose profile a study drew (tests/operator/data/NAME.yaml), teaching the shipped
// scenario with the shipped plan and its session seed.
// The situations these participants were found in were recorded with the reference stepping (every
// dt a full Bullet step); `reference_stepping` reproduces them under it (the shipped scenario's
// speed settings change the trajectories slightly, docs/performance.md).
TeachResult teach_drawn_participant(const std::string& profile_name, std::uint64_t seed, bool reference_stepping = false) {
  auto f = load_profile_file(kRoot + "/tests/operator/data/" + profile_name + ".yaml");
  if (!f) throw std::runtime_error(f.error().message);
  TeachOptions opt;
  opt.seed = seed;
  opt.keyframes = false;
  task::Scenario scenario = test::study_scenario();
  if (reference_stepping) world::use_reference_stepping(scenario.physics);
  auto r = teach(scenario, test::shipped_plan(), *f, opt);
  if (!r) throw std::runtime_error(r.error().message);
  return std::move(*r);
}

// The repaired program is the task's: the researcher's diagnosis finds nothing, and it has the
// reference program's structure with poses in tolerance.
void expect_reference_program(const Program& program, const Inputs& in, const std::string& notes) {
  const Diagnosis d = diagnose(program, program.initial_state(), false, in.plan);
  EXPECT_EQ(d.kind, DiagnosisKind::Correct) << d.message << "; " << notes;
  const CompareReport c = compare_programs(program, in.reference, reference_comparison_tolerance());
  EXPECT_TRUE(c.same_structure) << notes;
  EXPECT_TRUE(c.poses_within_tolerance) << notes;
}

// The session completed and the researcher's diagnosis finds the program correct.
void expect_completed_correct(const TeachResult& r, const std::string& notes) {
  EXPECT_EQ(r.stats.outcome, "completed") << notes;
  const Diagnosis d = diagnose(r.program, r.program.initial_state(), false, test::shipped_plan());
  EXPECT_EQ(d.kind, DiagnosisKind::Correct) << d.message << "; " << notes;
}

}  // namespace

TEST(Repair, ForgottenSaveFoundByTheTestRunIsRepairedIntoACorrectProgram) {
  const Inputs in = inputs(2);
  auto r = teach_forgetter(in);
  ASSERT_TRUE(r) << r.error().message;
  const TeachStats& s = r->stats;
  const std::string notes = notes_of(s);
  EXPECT_EQ(s.errors.at("forgot_save"), 1) << notes;
  EXPECT_EQ(s.unnoticed.at("forgot_save"), 1) << notes;
  EXPECT_EQ(s.repairs, 1) << notes;
  EXPECT_EQ(s.test_runs, 2) << notes;
  EXPECT_EQ(s.outcome, "completed") << notes;
  EXPECT_EQ(s.hints, 0) << "the run's feedback names the restore: the participant needs no hint; " << notes;
  EXPECT_TRUE(s.finished) << notes;
  expect_reference_program(r->program, in, notes);
}

// Before every test run the researcher resets the marks as before a case is taught again: the
// cube the participant placed while teaching the place case is taken off its cross, so the test
// run's cube goes onto the first free cross, not onto it.
TEST(Repair, TheMarksAreResetBeforeEveryTestRun) {
  const Inputs in = inputs(2);
  auto r = teach_forgetter(in);
  ASSERT_TRUE(r) << r.error().message;
  const std::string notes = notes_of(r->stats);
  const auto reset = notes.find("the researcher reset the marks for test run 1");
  ASSERT_NE(reset, std::string::npos) << notes;
  // The cube taught onto a cross is cleared just before (the reset's own note comes first).
  const auto cleared = notes.rfind("researcher cleared object", reset);
  EXPECT_NE(cleared, std::string::npos) << notes;
  EXPECT_EQ(r->stats.test_runs, 2) << notes;
  EXPECT_EQ(r->stats.outcome, "completed") << notes;
}

// With UNDO of a GRIPPER going over a clearance height, the rewind after the failed test run
// drives the arm back through the place case over the crosses with the run's cylinder. Since the
// researcher resets the marks before every test run, no cube lies in its way: the session ends
// in the reference structure with one repair and no missed dip (a cube left on a cross could make
// the rewind lose the grasp; `regrasp_if_lost` would then teach it again).
TEST(Repair, WithAnUndoClearanceTheRewindEndsInTheReferenceStructure) {
  const Inputs in = inputs(2);
  auto r = teach_forgetter(in, 0.10);
  ASSERT_TRUE(r) << r.error().message;
  const TeachStats& s = r->stats;
  const std::string notes = notes_of(s);
  EXPECT_EQ(s.outcome, "completed") << notes;
  EXPECT_EQ(s.repairs, 1) << notes;
  EXPECT_EQ(s.test_runs, 2) << notes;
  EXPECT_EQ(s.errors.count("missed_dip") ? s.errors.at("missed_dip") : 0, 0) << notes;
  expect_reference_program(r->program, in, notes);
}

// warning_ab's participant 47: a wrong link circled low over the dip's grasp knocks the
// cube that just arrived to the rectangle's edge, where the participant no longer sees it in the
// rectangle and the attendant puts nothing beside it. The researcher takes it away, the next
// object arrives, and the session completes (without that: "never stuck at observe", and the
// participant gives up).
TEST(Repair, ACubeKnockedToTheRectanglesEdgeIsTakenAwayByTheResearcher) {
  const TeachResult r = teach_drawn_participant("knocked_cube_participant", 259623772);
  const std::string notes = notes_of(r.stats);
  EXPECT_NE(notes.find("away from the rectangle's edge"), std::string::npos) << notes;
  EXPECT_EQ(r.stats.outcome, "completed") << notes;
  EXPECT_EQ(notes.find("never stuck"), std::string::npos) << notes;
}

// paper_population's participant 2 (its held-out run): the researcher's regrasp swaps a
// wrongly grasped cube for a dip cylinder, but the cylinder that had arrived meanwhile stays on the
// rectangle's border, where the program's camera does not report it (the dip branch never fires for
// it) and the attendant brings nothing beside it. Every run for the place case would stop at
// observe with it and the participant give up ("never stuck at observe with a place object"), so
// the researcher takes the object the case is not about away and the next arrives. Run under the
// reference stepping, where the situation arises. Whether the leftover stays on the border
// depends on the timeline at the rounding level (the dynamics pass, the gripper's done test);
// with the shipped code it does not, and the session completes without that repair. Which objects
// the researcher takes away is checked on the constructed situation in test_arrival_rectangle.cpp
// (ArrivalRectangle.TheResearcherTakesAwayWhatRestsInItOfAnotherClass), since no drawn
// participant is known to reach the repair.
TEST(Repair, TheLeftoverCylinderParticipantCompletesUnderTheReferenceStepping) {
  const TeachResult r = teach_drawn_participant("leftover_cylinder_participant", 280272720, true);
  const std::string notes = notes_of(r.stats);
  EXPECT_NE(notes.find("the gripper held a place object instead of a dip object"), std::string::npos) << notes;
  EXPECT_EQ(notes.find("never stuck"), std::string::npos) << notes;
  expect_completed_correct(r, notes);
}

// The same participant with the shipped stepping: the undo of the wrong grasp lifts the cube onto
// the cylinder it had pushed over; the researcher opens the gripper and the cube stays lying on the
// cylinder. The researcher takes away what the gripper held and clears the place as a column: with
// only the cylinder taken away (the cube, 5 cm above the case's place, lies outside a cleared
// sphere), the cube drops onto the place, the dip object put back lands inside it, both fly off
// the table, and the participant gives up on the restore after 8 refused attempts (collision).
TEST(Repair, WhatTheGripperHeldInsteadIsTakenAwayBeforeTheCasesObjectIsPutBack) {
  const TeachResult r = teach_drawn_participant("leftover_cylinder_participant", 280272720);
  const std::string notes = notes_of(r.stats);
  EXPECT_NE(notes.find("the gripper held a place object instead of a dip object"), std::string::npos) << notes;
  EXPECT_EQ(notes.find("gave up"), std::string::npos) << notes;
  expect_completed_correct(r, notes);
}

TEST(Repair, WithoutRepairsTheParticipantGivesUp) {
  const Inputs in = inputs(0);
  TeachOptions opt;
  opt.seed = 2;
  opt.keyframes = false;
  auto r = teach(in.scenario, in.plan, in.profile, opt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->stats.outcome, "gave_up") << notes_of(r->stats);
  EXPECT_FALSE(r->stats.gave_up.empty());
  EXPECT_EQ(r->stats.repairs, 0);
  EXPECT_EQ(r->stats.test_runs, 1);
}

}  // namespace ersa::op
