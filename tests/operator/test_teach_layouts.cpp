// The operator adapts to the scenario: with the shipped plan, whose places follow the
// layout, an expert teaches a program that scores every object in layouts other than the shipped
// one. Whole teach sessions (~20 s CPU each): two variants here (label operator_acceptance), all
// of tests/operator/layout_variants.hpp in bench/operator_bench --layouts.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include "shipped_inputs.hpp"

#include "layout_variants.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/virtual_operator.hpp"
#include "task/scenario_yaml.hpp"
#ifdef ERSA_HAVE_STUDY
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"
#endif

namespace ersa::op {
namespace {

const std::string kRoot = ERSA_SOURCE_DIR;

using test::study_scenario;

// A plan whose dip misses the container (15 cm beside it), dip case only: the participant sees
// the miss and notices it with the profile's probability (1: undoes and, after the hint, dips
// into the container; 0: leaves the miss in the program).
TeachResult teach_missed_dip(double notice_probability) {
  auto plan = load_plan_file(shipped_plan_path());
  if (!plan) throw std::runtime_error(plan.error().message);
  plan->cases.resize(1);
  for (auto& st : plan->cases[0].steps)
    if (st.label == "dip_in_container") st.at->xyz.x() = 0.15;
  auto prof = load_profile_file(profile_path("expert"));
  if (!prof) throw std::runtime_error(prof.error().message);
  prof->recovery.notice_probability = notice_probability;
  prof->recovery.test_run_after_teaching = false;
  TeachOptions opt;
  opt.seed = 3;
  opt.keyframes = false;
  auto r = teach(study_scenario(), *plan, *prof, opt);
  if (!r) throw std::runtime_error(r.error().message);
  return *r;
}

TEST(MissedDip, NoticedWithTheProfilesProbability) {
  const TeachResult sure = teach_missed_dip(1.0);
  ASSERT_TRUE(sure.stats.errors.count("missed_dip"));
  EXPECT_GE(sure.stats.errors.at("missed_dip"), 1);
  EXPECT_FALSE(sure.stats.unnoticed.count("missed_dip")) << "a participant who notices everything leaves no miss";
  EXPECT_GE(sure.stats.undos, 1);
  EXPECT_GE(sure.stats.hints, 1) << "the miss repeats at the plan's place until the researcher points at the container";
  std::string notes;
  for (const auto& n : sure.stats.notes) notes += n + "; ";
  EXPECT_TRUE(sure.stats.finished) << notes;
  const TeachResult never = teach_missed_dip(0.0);
  ASSERT_TRUE(never.stats.unnoticed.count("missed_dip"));
  EXPECT_EQ(never.stats.unnoticed.at("missed_dip"), 1);
  EXPECT_EQ(never.stats.errors.at("missed_dip"), 1);
}

#ifdef ERSA_HAVE_STUDY
void teach_and_score(const test::LayoutVariant& v) {
  SCOPED_TRACE(v.name);
  auto plan = load_plan_file(shipped_plan_path());
  ASSERT_TRUE(plan) << plan.error().message;
  auto prof = load_profile_file(profile_path("expert"));
  ASSERT_TRUE(prof) << prof.error().message;
  TeachOptions opt;
  opt.seed = 1;
  opt.keyframes = false;
  auto r = teach(v.scenario, *plan, *prof, opt);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->stats.finished);
  for (const auto& n : r->stats.notes) std::printf("%s: note: %s\n", v.name.c_str(), n.c_str());
  task::Scenario s = v.scenario;
  s.arrivals.sequence = {"dip", "place", "place", "dip"};
  s.fixture("crosses").occupied = {1};
  auto out = study::run_in_cell(s, r->program, study::wrist_camera_perception_factory(11));
  ASSERT_TRUE(out) << out.error().message;
  for (const auto& o : out->report.objects)
    if (o.outcome != study::Outcome::Correct)
      ADD_FAILURE() << "arrival " << o.arrival << " (" << o.class_name << "): " << study::to_string(o.outcome) << " " << o.detail;
  EXPECT_EQ(out->report.objects_total, 4);
  EXPECT_EQ(out->report.objects_correct, 4);
  std::printf("%s: taught in %.0f s simulated (%.1f s wall), %d/%d correct\n", v.name.c_str(), r->stats.teach_time_s, r->wall_time_s,
              out->report.objects_correct, out->report.objects_total);
}

TEST(LayoutTeach, ContainerMovedExpertProgramScoresEveryObject) {
  const auto vs = test::layout_variants(study_scenario());
  teach_and_score(vs[0]);  // container +x
}

// A released object stays released, end to end: with the speed settings of bench/physics_set.hpp,
// fingers that open on the grasp's aged, friction-anchored contact points hook the dip cylinder of
// the run in this layout, drag it 2 cm and carry it up between the open fingers (0/4 correct).
// The fingers open from fresh contacts (World::set_gripper).
TEST(LayoutTeach, RectangleMovedWithTheSpeedSettingsReleasesEveryObject) {
  auto vs = test::layout_variants(study_scenario());
  test::LayoutVariant v = vs[10];  // rectangle +y
  ASSERT_EQ(v.name, "rectangle +y");
  auto& ph = v.scenario.physics;
  ph.object_sleeping = true, ph.skip_quiet = true, ph.solver_residual = 1e-10, ph.free_solver_iterations = 10, ph.free_step_factor = 2;
  teach_and_score(v);
}

TEST(LayoutTeach, EverythingMovedAndRectangleTurnedExpertProgramScoresEveryObject) {
  const auto vs = test::layout_variants(study_scenario());
  teach_and_score(vs.back());
}
#endif

}  // namespace
}  // namespace ersa::op
