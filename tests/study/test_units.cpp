// Scoring pieces without physics: the PAC-U-style rubric, symmetric rotation errors, schedules.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include "study/pacu.hpp"
#include "study/schedule.hpp"
#include "study/task_checker.hpp"
#include "study_support.hpp"

using namespace study;

TEST(Pacu, DefaultRubricLevels) {
  const Rubric r = Rubric::default_rubric();
  auto lvl = [&](ProgramQuality q, int hints) { return pacu_level(r, {q, hints, 0}); };
  EXPECT_EQ(lvl(ProgramQuality::Correct, 0), 5);
  EXPECT_EQ(lvl(ProgramQuality::Correct, 1), 4);
  EXPECT_EQ(lvl(ProgramQuality::Correct, 2), 3);
  EXPECT_EQ(lvl(ProgramQuality::Correct, 3), 3);
  EXPECT_EQ(lvl(ProgramQuality::Correct, 4), 2);
  EXPECT_EQ(lvl(ProgramQuality::Correct, 40), 2);
  EXPECT_EQ(lvl(ProgramQuality::Partial, 0), 1);
  EXPECT_EQ(lvl(ProgramQuality::None, 0), 0);
}

TEST(Pacu, RubricFileEqualsTheDefaultAndLabelsTheAssumption) {
  auto r = load_rubric_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/rubric.yaml");
  ASSERT_TRUE(r) << r.error().message;
  const Rubric d = Rubric::default_rubric();
  ASSERT_EQ(r->levels.size(), d.levels.size());
  for (std::size_t i = 0; i < d.levels.size(); ++i) {
    EXPECT_EQ(r->levels[i].level, d.levels[i].level);
    EXPECT_EQ(r->levels[i].program, d.levels[i].program);
    EXPECT_EQ(r->levels[i].max_hints, d.levels[i].max_hints);
  }
  EXPECT_NE(r->label.find("assumption"), std::string::npos);
  auto bad = load_rubric_string("version: 1\nlevels:\n  - {level: 7, program: correct}\n", "r.yaml");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("r.yaml:3:"), std::string::npos) << bad.error().message;
}

TEST(TaskChecker, SymmetricRotationDistance) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const auto Rz = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  const auto Rx = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); };
  EXPECT_NEAR(symmetric_rotation_distance(I, Rz(1.2), 0.0), 0.0, 1e-12);  // cylinder: yaw is free
  EXPECT_NEAR(symmetric_rotation_distance(I, Rx(0.2), 0.0), 0.2, 1e-12);
  EXPECT_NEAR(symmetric_rotation_distance(I, Rz(M_PI / 2 + 0.1), M_PI / 2), 0.1, 1e-12);  // cube
  EXPECT_NEAR(symmetric_rotation_distance(I, Rz(0.3), 2 * M_PI), 0.3, 1e-12);            // no symmetry
}

TEST(Schedule, FileAndListApplyAndBadInputNamesTheField) {
  task::Scenario s = study::test::study_scenario();
  auto ok = apply_schedule_string(s, "version: 1\nsequence: [place, dip]\noccupied: [2]\nseed: 9\n", "s.yaml");
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(s.arrivals.sequence, (std::vector<std::string>{"place", "dip"}));
  EXPECT_EQ(s.fixture("crosses").occupied, std::vector<int>{2});
  EXPECT_EQ(s.random_seed, 9u);
  auto bad = apply_schedule_string(s, "version: 1\nsequence: [place, bowl]\n", "s.yaml");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("s.yaml:2:"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(apply_schedule_string(s, "version: 1\nsequence: [dip]\nocupied: [1]\n", "s.yaml"));
  EXPECT_FALSE(apply_schedule_string(s, "version: 1\nsequence: [dip]\noccupied: [7]\n", "s.yaml"));
  s = study::test::study_scenario();  // the failed calls above may have left it half-applied
  ASSERT_TRUE(apply_arrival_list(s, "dip,dip,place"));
  EXPECT_EQ(s.arrivals.sequence.size(), 3u);
  EXPECT_FALSE(apply_arrival_list(s, "dip,,place"));
}
