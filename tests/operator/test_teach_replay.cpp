// A teach session's log replayed through the same pipeline (`ersa program`) rebuilds the same
// program; plan and profile files name their broken field.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <filesystem>

#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/program_compare.hpp"
#include "operator/replay.hpp"
#include "operator/virtual_operator.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::op {
namespace {

TEST(OperatorFiles, ShippedPlanAndProfilesLoad) {
  const std::string root = ERSA_SOURCE_DIR;
  auto plan = load_plan_file(root + "/scenarios/dip_or_place.plan.yaml");
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->cases.size(), 2u);
  for (const char* n : {"expert", "typical", "novice"}) {
    auto p = load_profile_file(profile_path(n));
    ASSERT_TRUE(p) << p.error().message;
    EXPECT_EQ(p->name, n);
  }
}

TEST(OperatorFiles, ErrorsNameLineAndField) {
  auto p = load_profile_string("version: 1\nerrors: {forgot_save: 1.5}\n", "p.yaml");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("p.yaml:2"), std::string::npos) << p.error().message;
  EXPECT_NE(p.error().message.find("errors.forgot_save"), std::string::npos) << p.error().message;
  auto q = load_plan_string("version: 1\ncases:\n  - name: a\n    teach_when: {state: start}\n    steps:\n      - {do: link, to: nowhere}\n", "x.plan.yaml");
  ASSERT_FALSE(q);
  EXPECT_NE(q.error().message.find("x.plan.yaml:6"), std::string::npos) << q.error().message;
  auto u = load_profile_string("version: 1\nspeed: {fast: 1}\n", "u.yaml");
  ASSERT_FALSE(u);
  EXPECT_NE(u.error().message.find("unknown key"), std::string::npos);
}

TEST(TeachReplay, ReplayedSessionRebuildsTheSameProgram) {
  const std::string root = ERSA_SOURCE_DIR;
  auto scenario = task::load_scenario_file(root + "/scenarios/dip_or_place.yaml");
  auto plan = load_plan_file(root + "/scenarios/dip_or_place.plan.yaml");
  auto profile = load_profile_file(profile_path("expert"));
  ASSERT_TRUE(scenario && plan && profile);
  // The dip case only (keeps the test short): the first case of the plan.
  Plan short_plan = *plan;
  short_plan.cases.resize(1);
  TeachOptions opt;
  opt.seed = 3;
  opt.keyframes = false;
  opt.out_dir = (std::filesystem::temp_directory_path() / "ersa_operator_test_replay").string();
  std::filesystem::remove_all(opt.out_dir);
  Profile prof = *profile;
  prof.recovery.test_run_after_teaching = false;
  auto taught = teach(*scenario, short_plan, prof, opt);
  ASSERT_TRUE(taught) << taught.error().message;
  EXPECT_TRUE(taught->stats.finished);
  EXPECT_EQ(taught->program.states().size(), 15u);  // start + the 14 states of the dip case
  auto log = session::read_session_file(opt.out_dir + "/session.jsonl");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_FALSE(log->annotations.empty());
  auto replayed = replay_session(*log, teaching_scenario(*scenario, short_plan));
  ASSERT_TRUE(replayed) << replayed.error().message;
  CompareTolerance tol;
  tol.position_m = 0.001;
  tol.angle_rad = 0.01;
  const CompareReport c = compare_programs(replayed->program, taught->program, tol);
  for (const auto& d : c.differences) ADD_FAILURE() << d;
  EXPECT_TRUE(c.ok());
  // The program's versions (programs.jsonl, a replay's diagram at time t): one per command that
  // changed the program, the last one the final program, and the replay makes them at the same
  // times with the same structure.
  const auto& tv = taught->program_versions;
  const auto& rv = replayed->program_versions;
  ASSERT_GE(tv.size(), 15u) << "at least one version per state taught";
  EXPECT_EQ(tv.front().program.states().size(), 1u) << "the first version: the initial state alone";
  EXPECT_TRUE(compare_programs(tv.back().program, taught->program, tol).ok()) << "the last version is the final program";
  ASSERT_EQ(rv.size(), tv.size());
  for (std::size_t i = 0; i < tv.size(); ++i) {
    EXPECT_NEAR(rv[i].t, tv[i].t, 0.011) << "version " << i;
    EXPECT_EQ(rv[i].program.transitions().size(), tv[i].program.transitions().size()) << "version " << i;
    if (i > 0) {
      EXPECT_GE(tv[i].t, tv[i - 1].t);
    }
  }
}

}  // namespace
}  // namespace ersa::op
