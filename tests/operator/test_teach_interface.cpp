// Gestures in place of buttons (system.interface): an expert who gives OBJECT by pointing,
// GRIPPER by lifting twice, BRANCH by tapping twice and VARIABLE by wiggling teaches the
// reference structure and its program scores 8 of 8; a participant whose botched gestures look
// like the paper gesture they resemble hears the wrong command, undoes it and goes on. Whole
// teach sessions (label operator_acceptance).
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <filesystem>

#include "shipped_inputs.hpp"

#include "ersa/program_json.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/program_compare.hpp"
#include "operator/session_audit.hpp"
#include "operator/virtual_operator.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"

namespace ersa::op {
namespace {

const std::string kRoot = ERSA_SOURCE_DIR;

Interface gesture_interface() {
  InterfaceConfig c;
  c.object = "point";
  c.gripper = "lift_twice";
  c.branch = "tap_twice";
  c.variable = "wiggle";
  return Interface::make(c).value();
}

TeachResult teach_with(const Profile& prof, const Interface& in, std::uint64_t seed, const std::string& out_dir = {}) {
  TeachOptions opt;
  opt.seed = seed;
  opt.keyframes = false;
  opt.out_dir = out_dir;
  opt.settings.session.interface = in;
  auto r = teach(test::study_scenario(), test::shipped_plan(), prof, opt);
  if (!r) throw std::runtime_error(r.error().message);
  return *r;
}

std::string notes_of(const TeachResult& r) {
  std::string n;
  for (const auto& s : r.stats.notes) n += s + "; ";
  return n;
}

int button_presses(const TeachResult& r) {
  int n = 0;
  for (const auto& e : r.feedback) n += e.kind == FeedbackKind::Warning && e.code == feedback::kButtonNotInInterface;
  return n;
}

TEST(InterfaceTeach, AnExpertWithGesturesForTheButtonsTeachesTheReferenceAndScoresEight) {
  auto reference = load_program_file(kRoot + "/scenarios/programs/dip_or_place.json");
  ASSERT_TRUE(reference) << reference.error().message;
  const std::string dir = ::testing::TempDir() + "interface_expert";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const TeachResult r = teach_with(test::shipped_profile("expert"), gesture_interface(), 1, dir);
  EXPECT_TRUE(r.stats.finished) << notes_of(r);
  // The logged session audited with the interface's gestures (teach.json's "gestures"): every
  // gesture the expert meant, the interface ones included, recognized as meant, none extra.
  auto log = session::read_session_file(dir + "/session.jsonl");
  ASSERT_TRUE(log) << log.error().message;
  const GestureAudit audit = audit_gestures(*log, robot::RobotModel::load(robot::default_robot_urdf_path()),
                                            X_world_base(test::study_scenario()), RecognizerConfig{}, gesture_interface().gestures());
  std::string confusion;
  for (const auto& [k, n] : audit.confusion) confusion += k + " " + std::to_string(n) + "; ";
  EXPECT_GE(audit.intended, 30) << confusion;
  EXPECT_EQ(audit.recognized, audit.intended) << confusion;
  EXPECT_EQ(audit.false_gestures, 0);
  EXPECT_GE(audit.confusion.count("tap_twice->tap_twice"), 1u);
  EXPECT_EQ(button_presses(r), 0) << "no button of a command the interface gives by gesture was pressed";
  // The keypad was used only for what stays a button (UNDO, RUN, LOOP): the expert's final RUN.
  EXPECT_LE(r.stats.buttons, 2) << notes_of(r);
  int pointed = 0, lifted = 0, tapped = 0;
  for (const auto& e : r.feedback) {
    if (e.kind != FeedbackKind::Gesture) continue;
    pointed += e.code == "point", lifted += e.code == "lift_twice", tapped += e.code == "tap_twice";
  }
  EXPECT_GE(pointed, 2);  // the two object moves
  EXPECT_GE(lifted, 4);   // two grasps, two releases
  EXPECT_GE(tapped, 4);   // the branches
  const CompareReport c = compare_programs(r.program, *reference, reference_comparison_tolerance());
  for (const auto& d : c.differences) ADD_FAILURE() << d;
  EXPECT_TRUE(c.same_structure);
  EXPECT_TRUE(c.poses_within_tolerance) << "max " << 1000 * c.max_position_error_m << " mm";

  task::Scenario s = test::study_scenario();
  s.arrivals.sequence = {"dip", "place", "dip", "place", "dip", "dip", "place", "dip"};  // schedules/mixed8_cross1_occupied.yaml
  s.fixture("crosses").occupied = {1};
  auto out = study::run_in_cell(s, r.program, study::wrist_camera_perception_factory(11));
  ASSERT_TRUE(out) << out.error().message;
  for (const auto& o : out->report.objects)
    if (o.outcome != study::Outcome::Correct)
      ADD_FAILURE() << "arrival " << o.arrival << " (" << o.class_name << "): " << study::to_string(o.outcome) << " " << o.detail;
  EXPECT_EQ(out->report.objects_correct, 8);
  std::printf("gesture interface, expert seed 1: %.0f s simulated, %d commands, %d undos, %d buttons\n", r.stats.teach_time_s,
              r.stats.commands_applied, r.stats.undos, r.stats.buttons);
}

TEST(InterfaceTeach, AConfusedGestureIsHeardAsTheOtherCommandAndUndone) {
  Profile p = test::shipped_profile("expert");
  p.errors.botched_gesture = 0.5;
  p.gestures.confusion_share = 1.0;
  const TeachResult r = teach_with(p, gesture_interface(), 2);
  EXPECT_TRUE(r.stats.finished) << notes_of(r);
  ASSERT_GT(r.stats.errors.count("confused_gesture"), 0u) << notes_of(r);
  EXPECT_GT(r.stats.errors.at("confused_gesture"), 0);
  // Each confusion taught the look-alike's command; the participant undid it (expert: notices).
  EXPECT_GE(r.stats.undos, r.stats.errors.at("confused_gesture") / 2) << notes_of(r);
  auto reference = load_program_file(kRoot + "/scenarios/programs/dip_or_place.json");
  ASSERT_TRUE(reference);
  const CompareReport c = compare_programs(r.program, *reference, reference_comparison_tolerance());
  for (const auto& d : c.differences) ADD_FAILURE() << d;
  EXPECT_TRUE(c.same_structure) << notes_of(r);
  std::printf("confusions: %d, botched: %d, undos %d, repairs %d\n", r.stats.errors.at("confused_gesture"),
              r.stats.errors.count("botched_gesture") ? r.stats.errors.at("botched_gesture") : 0, r.stats.undos, r.stats.repairs);
}

TEST(InterfaceTeach, ThePapersInterfaceIsTheDefault) {
  // The default TeachOptions give the paper's keypad: no interface gesture is classified.
  TeachOptions opt;
  EXPECT_TRUE(opt.settings.session.interface.is_default());
  EXPECT_EQ(opt.settings.session.interface.gestures(), GestureSet::classic());
}

}  // namespace
}  // namespace ersa::op
