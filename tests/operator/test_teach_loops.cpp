// Loops demonstrated twice: a participant with `loops: demonstrate_twice` teaches the
// crosses loop by demonstrating its body a second time and pressing LOOP instead of linking. The
// program it ends with has the reference structure (the rolled link where the circle's link was),
// runs on the 8-object test schedule with the same score as the linked one, and no wrong link can
// be drawn there. Whole teach sessions (label operator_acceptance).
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include "shipped_inputs.hpp"

#include "ersa/program_json.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/program_compare.hpp"
#include "operator/virtual_operator.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::op {
namespace {

const std::string kRoot = ERSA_SOURCE_DIR;

using test::study_scenario;

TeachResult teach_expert(LoopStrategy loops, std::uint64_t seed) {
  const Plan plan = test::shipped_plan();
  Profile prof = test::shipped_profile("expert");
  prof.loops = loops;
  TeachOptions opt;
  opt.seed = seed;
  opt.keyframes = false;
  auto r = teach(study_scenario(), plan, prof, opt);
  if (!r) throw std::runtime_error(r.error().message);
  return *r;
}

int rolled_links(const Program& p) {
  int n = 0;
  for (const auto& t : p.spec().transitions) n += t.rolled_loop;
  return n;
}

study::CellRunOutput run_on_test_schedule(const Program& program) {
  task::Scenario s = study_scenario();
  s.arrivals.sequence = {"dip", "place", "dip", "place", "dip", "dip", "place", "dip"};  // schedules/mixed8_cross1_occupied.yaml
  s.fixture("crosses").occupied = {1};
  auto out = study::run_in_cell(s, program, study::wrist_camera_perception_factory(11));
  if (!out) throw std::runtime_error(out.error().message);
  return *out;
}

TEST(LoopTeach, DemonstratedTwiceRollsTheCrossLoopAndScoresLikeTheLink) {
  auto reference = load_program_file(kRoot + "/scenarios/programs/dip_or_place.json");
  ASSERT_TRUE(reference) << reference.error().message;
  const TeachResult demo = teach_expert(LoopStrategy::DemonstrateTwice, 1);
  const TeachResult link = teach_expert(LoopStrategy::Link, 1);
  std::string notes;
  for (const auto& n : demo.stats.notes) notes += n + "; ";
  EXPECT_TRUE(demo.stats.finished) << notes;
  EXPECT_NE(notes.find("loop rolled"), std::string::npos) << notes;
  EXPECT_EQ(rolled_links(demo.program), 1) << "the crosses loop is the rolled one";
  EXPECT_EQ(rolled_links(link.program), 0);
  // One link opportunity fewer: the cross loop is closed by LOOP, not by a circle.
  EXPECT_EQ(demo.stats.opportunities.at("wrong_link") + 1, link.stats.opportunities.at("wrong_link"));
  const CompareReport c = compare_programs(demo.program, *reference, reference_comparison_tolerance());
  for (const auto& d : c.differences) ADD_FAILURE() << d;
  EXPECT_TRUE(c.same_structure);
  EXPECT_TRUE(c.poses_within_tolerance) << "max " << 1000 * c.max_position_error_m << " mm";

  const auto run_demo = run_on_test_schedule(demo.program);
  const auto run_link = run_on_test_schedule(link.program);
  for (const auto& o : run_demo.report.objects)
    if (o.outcome != study::Outcome::Correct)
      ADD_FAILURE() << "arrival " << o.arrival << " (" << o.class_name << "): " << study::to_string(o.outcome) << " " << o.detail;
  EXPECT_EQ(run_demo.report.objects_total, 8);
  EXPECT_EQ(run_demo.report.objects_correct, run_link.report.objects_correct);
  EXPECT_EQ(run_demo.report.objects_correct, 8);
  std::printf("demonstrate_twice: %.0f s simulated, %d commands, %d undos; link: %.0f s, %d commands, %d undos\n",
              demo.stats.teach_time_s, demo.stats.commands_applied, demo.stats.undos, link.stats.teach_time_s,
              link.stats.commands_applied, link.stats.undos);
}

TEST(LoopPlan, DemonstrationOnlyOnALinkAndWithoutLinks) {
  const std::string head = "version: 1\ncases:\n  - name: a\n    teach_when: {state: start}\n    steps:\n"
                           "      - {do: absolute_move, label: s1, at: {world: [0.5, 0, 0.5]}}\n";
  auto ok = load_plan_string(head + "      - {do: link, to: s1, demonstrate: [{do: relative_move, at: {world: [0.5, 0.1, 0.5]}}]}\n", "p.yaml");
  ASSERT_TRUE(ok) << ok.error().message;
  ASSERT_EQ(ok->cases[0].steps[1].demonstrate.size(), 1u);
  EXPECT_EQ(ok->cases[0].steps[1].demonstrate[0].action, Action::RelativeMove);
  auto not_link = load_plan_string(head + "      - {do: save, label: s2, demonstrate: [{do: save}]}\n", "p.yaml");
  ASSERT_FALSE(not_link);
  EXPECT_NE(not_link.error().message.find("steps[1].demonstrate"), std::string::npos) << not_link.error().message;
  auto inner_link = load_plan_string(head + "      - {do: link, to: s1, demonstrate: [{do: link}]}\n", "p.yaml");
  ASSERT_FALSE(inner_link);
  EXPECT_NE(inner_link.error().message.find("demonstrate[0].do"), std::string::npos) << inner_link.error().message;
}

// The demonstration's cubes are cleared once the loop is taught; on a setup cross that would clear
// the setup's cube as well, so the plan reader refuses it, naming the line and the field.
TEST(LoopPlan, DemonstrationCrossesApartFromTheSetupsAndEachOnce) {
  const std::string cases = "cases:\n  - name: a\n    teach_when: {state: start}\n    steps:\n"
                            "      - {do: absolute_move, label: s1, at: {world: [0.5, 0, 0.5]}}\n";
  auto overlap = load_plan_string("version: 1\nsetup:\n  occupied_crosses: [1]\n  demonstration_crosses: [2, 1]\n" + cases, "p.yaml");
  ASSERT_FALSE(overlap);
  EXPECT_NE(overlap.error().message.find("p.yaml:4"), std::string::npos) << overlap.error().message;
  EXPECT_NE(overlap.error().message.find("setup.demonstration_crosses[1]"), std::string::npos) << overlap.error().message;
  EXPECT_NE(overlap.error().message.find("already occupied"), std::string::npos) << overlap.error().message;
  auto twice = load_plan_string("version: 1\nsetup:\n  demonstration_crosses: [2, 2]\n" + cases, "p.yaml");
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("listed twice"), std::string::npos) << twice.error().message;
  auto fine = load_plan_string("version: 1\nsetup:\n  occupied_crosses: [1]\n  demonstration_crosses: [2]\n" + cases, "p.yaml");
  EXPECT_TRUE(fine) << fine.error().message;
}

}  // namespace
}  // namespace ersa::op
