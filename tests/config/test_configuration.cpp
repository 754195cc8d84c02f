// The typed configuration: one declaration per setting reads, writes, checks and documents it.
#include <gtest/gtest.h>

#include <regex>

#include "batch/participant_row.hpp"
#include "batch/summary.hpp"
#include "config/fields_doc.hpp"
#include "config/fields_yaml.hpp"
#include "ersa/fields_json.hpp"
#include "ersa_source_dir.hpp"
#include "operator/profile.hpp"
#include "study/configuration.hpp"
#include "study/result_json.hpp"

namespace {

using study::load_run_configuration_string;

std::string error_of(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  auto c = load_run_configuration_string(yaml, "s.yaml", sets);
  return c ? std::string("(loaded)") : c.error().message;
}

TEST(Configuration, ErrorsNameFileLineColumnAndField) {
  EXPECT_EQ(error_of("version: 1\nphysics:\n  dtt: 0.001\n"), "s.yaml:3:3: physics.dtt: unknown key");
  EXPECT_EQ(error_of("version: 1\nphysics: {dt: fast}\n"), "s.yaml:2:15: physics.dt: expected a number, got 'fast'");
  EXPECT_EQ(error_of("version: 1\nphysics: {dt: 1.0e-12}\n"), "s.yaml:2:15: physics.dt: must lie in [1e-05, 0.01] s, got 1e-12");
  EXPECT_EQ(error_of("version: 1\nsystem:\n  recognizer: {pin_min_depth_m: -1}\n"),
            "s.yaml:3:33: system.recognizer.pin_min_depth_m: must be > 0 m, got -1");
  EXPECT_EQ(error_of("version: 1\nsystem: {programmer: {colour: 1}}\n"), "s.yaml:2:23: system.programmer.colour: unknown key");
  // yaml-cpp keeps both values of a duplicated key; the first would win silently.
  EXPECT_EQ(error_of("version: 1\nname: a\nname: b\n"), "s.yaml:3:1: name: duplicated key");
  EXPECT_EQ(error_of("version: 1\nphysics: {dt: 1e400}\n").substr(0, 23), "s.yaml:2:15: physics.dt");
  EXPECT_EQ(error_of("version: 4294967297\n"), "s.yaml:1:10: version: integer 4294967297 out of range [-2147483648, 2147483647]");
  EXPECT_EQ(error_of("version: 1\narrivals: {count: 2000000000}\n"), "s.yaml:2:19: arrivals.count: must lie in [0, 10000], got 2000000000");
  EXPECT_EQ(error_of("version: 1\nobject_classes: [{shape: box}]\n"), "s.yaml:2:18: object_classes[0].name: missing (required)");
  // Cross-field checks still point at the field.
  EXPECT_EQ(error_of("version: 1\nsystem:\n  recognizer: {standstill_leave_speed_mps: 0.005}\n"),
            "s.yaml:3:15: system.recognizer: standstill_leave_speed_mps must be >= standstill_enter_speed_mps (hysteresis)");
}

TEST(Configuration, SetOverridesAnySettingAndIsChecked) {
  auto c = load_run_configuration_string("version: 1\n", "s.yaml",
                                         {"system.recognizer.pin_min_depth_m=0.02", "physics.dt=0.002",
                                          "object_classes[1].mass=0.1", "system.programmer.warn_restore_before_save=false"});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->system.recognizer.pin_min_depth_m, 0.02);
  EXPECT_EQ(c->scenario.physics.dt, 0.002);
  EXPECT_EQ(c->scenario.object_classes[1].mass, 0.1);
  EXPECT_FALSE(c->system.programmer.warn_restore_before_save);
  EXPECT_EQ(error_of("version: 1\n", {"system.recognizer.pin_depth=1"}), "--set system.recognizer.pin_depth: system.recognizer.pin_depth: no such setting");
  EXPECT_EQ(error_of("version: 1\n", {"physics.dt=abc"}), "--set physics.dt:1:1: physics.dt: expected a number, got 'abc'");
  EXPECT_EQ(error_of("version: 1\n", {"object_classes[5].mass=1"}),
            "--set object_classes[5].mass: object_classes: index 5 out of range (2 entries)");
  EXPECT_EQ(error_of("version: 1\n", {"physics"}), "--set physics: expected KEY=VALUE");
}

TEST(Configuration, ResolvedYamlLoadsBackToTheSameConfiguration) {
  auto c = load_run_configuration_string("version: 1\nsystem: {recognizer: {pin_min_depth_m: 0.012}}\n", "s.yaml",
                                         {"system.run.time_limit=123.25"});
  ASSERT_TRUE(c) << c.error().message;
  const std::string text = study::to_yaml(*c);
  auto back = load_run_configuration_string(text, "config.yaml");
  ASSERT_TRUE(back) << back.error().message << "\n" << text;
  EXPECT_TRUE(back->scenario == c->scenario);
  EXPECT_EQ(study::to_yaml(*back), text);
  EXPECT_EQ(back->system.recognizer.pin_min_depth_m, 0.012);
  EXPECT_EQ(back->system.run.time_limit, 123.25);
  // Every setting appears: e.g. the programmer's RUN limit, which is +inf-capable.
  EXPECT_NE(text.find("stop_when_stuck"), std::string::npos);
}

TEST(Configuration, EveryShippedScenarioLoads) {
  for (const char* f : {"/scenarios/dip_or_place.yaml"}) {
    auto c = study::load_run_configuration(std::string(ERSA_SOURCE_DIR) + f);
    EXPECT_TRUE(c) << c.error().message;
  }
}

TEST(Configuration, OneDefaultPerSetting) {
  // The taught cone's half-angle has one default, which the programmer starts from (two defaults
  // could disagree).
  EXPECT_EQ(ersa::ConeRegion{}.half_angle, ersa::ProgrammerConfig{}.cone_half_angle_rad);
}

TEST(Configuration, ReferenceDocumentsEverySetting) {
  const std::string doc = study::configuration_reference();
  for (const char* key : {"`physics.dt`", "`system.recognizer.pin_min_depth_m`", "`system.checker.release_steps`",
                          "`system.perception.detector.min_top_points`", "`system.programmer.run.time_limit`",
                          "`object_classes[].mass`"})
    EXPECT_NE(doc.find(key), std::string::npos) << key;
  // Each row has its default, unit and range from the declaration.
  EXPECT_NE(doc.find("| `physics.dt` | number | `0.001` | s | [1e-05, 0.01] |"), std::string::npos) << doc.substr(0, 2000);
}

TEST(Configuration, ProfileErrorsNameTheField) {
  auto p = ersa::op::load_profile_string("version: 1\nerrors: {forgot_save: 1.5}\n", "p.yaml");
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().message, "p.yaml:2:23: errors.forgot_save: must lie in [0, 1], got 1.5");
  auto q = ersa::op::load_profile_string("version: 1\nspeed: {pause: [2.0, 1.0]}\n", "p.yaml");
  ASSERT_FALSE(q);
  EXPECT_EQ(q.error().message, "p.yaml:2:16: speed.pause: the minimum exceeds the maximum");
  for (const char* name : {"expert", "typical", "novice"}) {
    auto shipped = ersa::op::load_profile_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/profiles/" + name + ".yaml");
    EXPECT_TRUE(shipped) << shipped.error().message;
  }
}

TEST(ResultFiles, ParticipantRowReadsBackWhatWasWrittenAndValidatesItsSchema) {
  ersa::batch::ParticipantRow r;
  r.participant = 7;
  r.profile = "novice";
  r.condition = "warning_off";
  r.settings = {{"system.programmer.warn_restore_before_save", "false"}};
  r.status = "ok";
  r.pacu_level = 3;
  r.teach_time_s = 812.5;
  r.errors = {{"forgot_save", 2}, {"wrong_link", 1}};
  const nlohmann::json j = ersa::batch::to_json(r);
  const auto back = ersa::batch::row_from_json(j);
  EXPECT_EQ(ersa::batch::to_json(back), j);
  EXPECT_FALSE(j.contains("hints"));  // absent, not 0
  EXPECT_THROW(ersa::batch::row_from_json(nlohmann::json{{"participant", 1}, {"level", 3}}), std::runtime_error);
  const auto schema = ersa::fields::JsonSchemaWriter::schema<ersa::batch::ParticipantRow>("participant.json");
  EXPECT_EQ(schema["properties"]["pacu_level"]["anyOf"][0]["maximum"], 5);
  EXPECT_EQ(schema["additionalProperties"], false);
}

// result.json: what run_report() builds from a run is written and read back through the same
// declarations; the reader is strict (unknown keys, wrong enum names, missing required fields).
TEST(ResultFiles, RunReportReadsBackWhatWasWrittenAndIsStrict) {
  study::CellRunOutput out;
  out.run.end = ersa::RunEnd::Final;
  out.run.message = "final state reached";
  out.sim_time = 61.23456;
  out.physics_steps = 61235;
  out.final_state_hash = 0xabcdef0123456789ull;
  study::ObjectVerdict dip;
  dip.id = 4, dip.arrival = 0, dip.class_name = "cylinder", dip.role = "dip", dip.kind = task::RoleKind::DipAndReturn;
  dip.outcome = study::Outcome::Correct, dip.grasped = dip.dipped = dip.released = dip.upright = dip.at_rest = true;
  dip.position_error_mm = 1.23456, dip.rotation_error_deg = 0.5, dip.dip_depth_mm = 42.0, dip.rests_on = "table";
  dip.X_pickup = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.05, 0.8));
  study::ObjectVerdict place;
  place.arrival = 1, place.class_name = "box", place.outcome = study::Outcome::NotArrived;  // errors n/a
  out.report.objects = {dip, place};
  out.report.objects_total = 2, out.report.objects_correct = 1;
  study::ResultMeta meta;
  meta.scenario_file = "s.yaml", meta.program_file = "p.json", meta.schedule = "scenario", meta.seed = 3;
  meta.perception = "ground_truth";
  const study::RunReport r = study::run_report(out, meta, study::Rubric::default_rubric());
  EXPECT_EQ(r.pacu.program, study::ProgramQuality::Partial);
  const nlohmann::json j = study::to_json(r);
  EXPECT_EQ(j["final_state_hash"], "abcdef0123456789");
  EXPECT_EQ(j["objects"][0]["outcome"], "correct");
  EXPECT_EQ(j["objects"][0]["role"], "dip");
  EXPECT_DOUBLE_EQ(j["objects"][0]["errors"]["position_mm"].get<double>(), 1.235);
  EXPECT_FALSE(j["objects"][1]["errors"].contains("position_mm"));  // absent, not -1
  EXPECT_FALSE(j["objects"][0].contains("expected_cross"));        // a dip object has none
  EXPECT_EQ(nlohmann::json(study::to_json(study::run_report_from_json(j))), j);

  auto broken = j;
  broken["objects"][1]["colour"] = "red";
  EXPECT_THROW(study::run_report_from_json(broken), ersa::fields::JsonFieldError);
  broken = j;
  broken["objects"][0]["outcome"] = "fine";
  try {
    study::run_report_from_json(broken);
    ADD_FAILURE() << "an unknown outcome was accepted";
  } catch (const ersa::fields::JsonFieldError& e) {
    EXPECT_NE(std::string(e.what()).find("$.objects[0].outcome"), std::string::npos) << e.what();
  }
  broken = j;
  broken.erase("pacu");
  EXPECT_THROW(study::run_report_from_json(broken), ersa::fields::JsonFieldError);
  const auto schema = ersa::fields::JsonSchemaWriter::schema<study::RunReport>("result.json");
  EXPECT_EQ(schema["properties"]["pacu"]["properties"]["level"]["maximum"], 5);
}

// summary.json: written through its declarations and read back to the same bytes; a design
// experiment's conditions and comparisons included; the reader is strict.
TEST(ResultFiles, SummaryReadsBackWhatWasWrittenAndIsStrict) {
  std::vector<ersa::batch::ParticipantRow> rows;
  for (int p = 1; p <= 8; ++p) {
    ersa::batch::ParticipantRow r;
    r.participant = p, r.profile = "novice", r.status = p == 8 ? "failed" : "ok";
    r.condition = p % 2 ? "warning_on" : "warning_off";
    if (r.status == "ok") r.pacu_level = 1 + p % 4, r.hints = p % 3, r.undos = 1, r.teach_time_s = 600.0 + p;
    r.program_quality = p % 3 ? "correct" : "partial";
    r.errors = {{"forgot_save", p % 2}};
    rows.push_back(r);
  }
  ersa::batch::SummaryOptions opt;
  opt.bootstrap_resamples = 200, opt.power_studies = 50;
  const nlohmann::json j = ersa::batch::make_summary(rows, "t", "rubric", opt);
  EXPECT_EQ(j["format"], "ersa-study-summary");
  EXPECT_EQ(j["condition_order"].size(), 2u);
  ASSERT_EQ(j["comparisons"].size(), 1u);
  EXPECT_EQ(j["comparisons"][0]["power"].size(), 4u);
  EXPECT_EQ(j["failed_participants"][0]["participant"], 8);
  EXPECT_EQ(nlohmann::json(ersa::fields::JsonWriter::write(ersa::batch::summary_from_json(j))).dump(), j.dump());
  auto broken = j;
  broken["overall"]["pacu_levle"] = 1;
  EXPECT_THROW(ersa::batch::summary_from_json(broken), std::runtime_error);
  const auto schema = ersa::fields::JsonSchemaWriter::schema<ersa::batch::SummaryReport>("summary.json");
  EXPECT_EQ(schema["additionalProperties"], false);
}

}  // namespace
