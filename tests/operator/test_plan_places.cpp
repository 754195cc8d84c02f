// Plan places resolved against the scenario's layout, the reachability check and the shipped
// plan as the default. Cheap: no teach session.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include "shipped_inputs.hpp"

#include <filesystem>
#include <fstream>

#include "operator/plan.hpp"
#include "operator/plan_places.hpp"
#include "operator/virtual_operator.hpp"
#include "robot/robot_model.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::op {
namespace {

using test::study_scenario;

const robot::RobotModel& model() {
  static const auto m = robot::RobotModel::load(world::resolve_urdf_path(study_scenario()));
  return m;
}

TEST(PlanPlaces, FollowTheLayout) {
  task::Scenario s = study_scenario();
  s.fixture("container").center = {0.30, 0.45};
  s.fixture("rectangle").center = {0.55, 0.0};
  s.fixture("rectangle").yaw = M_PI / 2;
  s.fixture("crosses").positions[2] = {0.35, -0.45};
  PlaceRef p;
  p.frame = PlaceRef::Frame::Fixture;
  p.fixture = "container";
  p.xyz = {0.01, 0, -0.005};
  EXPECT_TRUE(resolve_place(p, s).isApprox(Eigen::Vector3d(0.31, 0.45, s.fixture("container").rim_height - 0.005)));
  p.fixture = "rectangle";
  p.xyz = {0.10, 0, 0.5};  // along the rectangle's x, which the quarter turn points along world y
  EXPECT_TRUE(resolve_place(p, s).isApprox(Eigen::Vector3d(0.55, 0.10, 0.5), 1e-12)) << resolve_place(p, s).transpose();
  p.fixture = "crosses";
  p.mark = 2;
  p.xyz = {0, 0, 0.24};
  EXPECT_TRUE(resolve_place(p, s).isApprox(Eigen::Vector3d(0.35, -0.45, 0.24)));
  p.frame = PlaceRef::Frame::Table;
  p.mark = -1;
  p.xyz = {0, 0, 0.1};
  EXPECT_TRUE(resolve_place(p, s).isApprox(Eigen::Vector3d(s.table.center[0], s.table.center[1], 0.1)));
  Eigen::Isometry3d X_obj = Eigen::Isometry3d::Identity();
  X_obj.translation() = Eigen::Vector3d(0.5, 0.1, 0.03);
  p.frame = PlaceRef::Frame::Object;
  p.xyz = {0, 0, 0.005};
  EXPECT_TRUE(resolve_place(p, s, X_obj).isApprox(Eigen::Vector3d(0.5, 0.1, 0.035)));
}

TEST(PlanPlaces, ShippedPlanHasNoFixedWorldPlaceAndReachesTheStudyLayout) {
  auto plan = load_plan_file(shipped_plan_path());
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_NE(plan->home_place.frame, PlaceRef::Frame::World);
  for (const auto& c : plan->cases)
    for (const auto& st : c.steps)
      if (st.at) {
        EXPECT_NE(st.at->frame, PlaceRef::Frame::World) << "line " << st.line << " is a fixed world point";
      }
  const auto r = check_plan_reachable(*plan, teaching_scenario(study_scenario(), *plan), model());
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(PlanPlaces, UnreachableLayoutIsNamedClearly) {
  auto plan = load_plan_file(shipped_plan_path());
  ASSERT_TRUE(plan) << plan.error().message;
  task::Scenario s = study_scenario();
  s.table.size = {2.4, 2.0};
  s.fixture("container").center = {1.10, 0.40};  // on the (large) table, far beyond the arm
  const auto r = check_plan_reachable(*plan, s, model(), "the_plan.yaml");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.message.find("the_plan.yaml:"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("dip_over_container"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("out of the arm's reach"), std::string::npos) << r.message;
  // teach() says the same before any session starts.
  auto prof = load_profile_file(profile_path("expert"));
  ASSERT_TRUE(prof);
  auto t = teach(s, *plan, *prof, TeachOptions{});
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("out of the arm's reach"), std::string::npos) << t.error().message;
  // A cross the plan needs that the scenario does not have.
  task::Scenario two = study_scenario();
  two.fixture("crosses").positions.resize(1);
  const auto r2 = check_plan_reachable(*plan, two, model());
  ASSERT_FALSE(r2.ok);
  EXPECT_NE(r2.message.find("does not exist"), std::string::npos) << r2.message;
}

// Crosses 5 cm nearer the base: the plan's cross (1) is fine, but the taught loop sets a cube down
// on cross 0 as well, where the elbow would have to be bent to its 120 deg limit. Before this
// check the teaching finished and the run stopped there ("straight line: joint limits", 1/4).
TEST(PlanPlaces, EveryCrossTheLoopVisitsIsCheckedWithRoomToMove) {
  auto plan = load_plan_file(shipped_plan_path());
  ASSERT_TRUE(plan) << plan.error().message;
  task::Scenario s = study_scenario();
  for (auto& c : s.fixture("crosses").positions) c[0] -= 0.05;
  const auto r = check_plan_reachable(*plan, s, model(), "the_plan.yaml");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.message.find("cross_at"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("cross 0 by the loop"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("joint 4 within 2 deg of its limit"), std::string::npos) << r.message;
  // 5 cm farther from the base the same crosses are fine.
  task::Scenario far = study_scenario();
  for (auto& c : far.fixture("crosses").positions) c[0] += 0.05;
  const auto r2 = check_plan_reachable(*plan, far, model());
  EXPECT_TRUE(r2.ok) << r2.message;
}

TEST(PlanPlaces, ScenarioWithoutAPlanBesideItGetsTheShippedPlan) {
  const auto dir = std::filesystem::temp_directory_path() / "ersa_plan_fallback";
  std::filesystem::create_directories(dir);
  const auto scen = (dir / "my_layout.yaml").string();
  std::filesystem::remove(dir / "my_layout.plan.yaml");
  std::ofstream(scen) << "version: 1\n";
  EXPECT_EQ(plan_path_for_scenario(scen), shipped_plan_path());
  std::ofstream((dir / "my_layout.plan.yaml").string()) << "version: 1\n";
  EXPECT_EQ(plan_path_for_scenario(scen), (dir / "my_layout.plan.yaml").string());
}

TEST(PlanPlaces, BadPlaceFormsNameTheField) {
  auto p = load_plan_string("version: 1\nhome: {container: [0, 0], rectangle: [0, 0, 1]}\ncases: []\n", "p.yaml");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("p.yaml:2"), std::string::npos) << p.error().message;
  auto q = load_plan_string(
      "version: 1\ncases:\n  - name: a\n    teach_when: {state: start}\n    steps:\n"
      "      - {do: absolute_move, label: x, at: {rectangle: [0, 0]}}\n",
      "q.yaml");
  ASSERT_FALSE(q);
  EXPECT_NE(q.error().message.find("rectangle"), std::string::npos) << q.error().message;
}

// A plan step's `do` word is its command's own name (object_move and guide aside), and each
// step's command is the one the programmer applies for it.
TEST(PlanActions, WordsAreTheCommandNames) {
  const std::pair<Action, const char*> words[] = {
      {Action::AbsoluteMove, "absolute_move"}, {Action::RelativeMove, "relative_move"}, {Action::ObjectMove, "object_move"},
      {Action::Save, "save"},                  {Action::Restore, "restore"},             {Action::Gripper, "gripper"},
      {Action::Link, "link"},                  {Action::Branch, "branch"},               {Action::Guide, "guide"}};
  for (const auto& [a, word] : words) {
    EXPECT_STREQ(to_string(a), word);
    EXPECT_EQ(fields::enum_from_name<Action>(word), a) << word;
    if (a == Action::Guide) {
      EXPECT_FALSE(command_of(a));
    } else if (a == Action::ObjectMove) {
      EXPECT_EQ(command_of(a), CommandKind::ObjectRelativeMove);
    } else {
      ASSERT_TRUE(command_of(a));
      EXPECT_EQ(ersa::to_string(*command_of(a)), word);
    }
  }
  EXPECT_FALSE(fields::enum_from_name<Action>("object_relative_move"));
}

}  // namespace
}  // namespace ersa::op
