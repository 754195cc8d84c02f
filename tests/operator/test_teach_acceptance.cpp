// The virtual operator teaching the study task physically, with the shipped plan and
// profiles, the real recognizer, programmer and wrist camera:
// - expert seeds teach the reference structure without hints, and what they teach works in the cell;
// - the gestures of typical sessions are recognized as the participant meant them (annotations);
// - novice errors occur at their configured rates (exact binomial test) and sessions end.
// The 20-seed (expert, typical) and 50-seed (novice) versions run in bench/operator_bench.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ersa/session_log.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "operator/session_audit.hpp"
#include "operator/virtual_operator.hpp"
#include "robot/robot_model.hpp"
#include "task/scenario_yaml.hpp"
#include "ersa/program_json.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"

namespace ersa::op {
namespace {

const std::string kRoot = ERSA_SOURCE_DIR;

struct Inputs {
  task::Scenario scenario;
  Plan plan;
  Program reference;
};
const Inputs& inputs() {
  static const Inputs in = [] {
    auto s = task::load_scenario_file(kRoot + "/scenarios/dip_or_place.yaml");
    auto p = load_plan_file(kRoot + "/scenarios/dip_or_place.plan.yaml");
    auto r = load_program_file(kRoot + "/scenarios/programs/dip_or_place.json");
    if (!s || !p || !r) throw std::runtime_error("cannot load the shipped scenario, plan or reference program");
    return Inputs{*s, *p, *r};
  }();
  return in;
}
Profile profile(const char* name) {
  auto p = load_profile_file(profile_path(name));
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}
struct Session {
  TeachResult result;
  session::SessionLog log;
};
Session teach_logged(const char* profile_name, std::uint64_t seed) {
  TeachOptions opt;
  opt.seed = seed;
  opt.keyframes = false;
  opt.out_dir = (std::filesystem::temp_directory_path() / ("ersa_accept_" + std::string(profile_name) + std::to_string(seed))).string();
  std::filesystem::remove_all(opt.out_dir);
  auto r = teach(inputs().scenario, inputs().plan, profile(profile_name), opt);
  if (!r) throw std::runtime_error(r.error().message);
  auto log = session::read_session_file(opt.out_dir + "/session.jsonl");
  if (!log) throw std::runtime_error(log.error().message);
  return Session{std::move(*r), std::move(*log)};
}

TEST(BinomialTest, MatchesHandComputedTails) {
  // n = 4, p = 0.5: P(X <= 0) = 1/16, two-sided 1/8; k = 2 is the centre.
  EXPECT_NEAR(binomial_two_sided_p(0, 4, 0.5), 0.125, 1e-12);
  EXPECT_NEAR(binomial_two_sided_p(2, 4, 0.5), 1.0, 1e-12);
  EXPECT_LT(binomial_two_sided_p(0, 50, 0.5), 1e-10);
}

TEST(ExpertTeach, SeedsTeachTheReferenceStructureWithoutHints) {
  const auto tol = reference_comparison_tolerance();
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("expert seed " + std::to_string(seed));
    TeachOptions opt;
    opt.seed = seed;
    opt.keyframes = false;
    auto r = teach(inputs().scenario, inputs().plan, profile("expert"), opt);
    ASSERT_TRUE(r) << r.error().message;
    const CompareReport c = compare_programs(r->program, inputs().reference, tol);
    for (const auto& d : c.differences) ADD_FAILURE() << d;
    EXPECT_TRUE(c.same_structure);
    EXPECT_TRUE(c.poses_within_tolerance) << "max " << 1000 * c.max_position_error_m << " mm";
    EXPECT_EQ(r->stats.hints, 0);
    EXPECT_TRUE(r->stats.finished);
    std::printf("expert seed %llu: %.1f s simulated, %.1f s wall, %d undos, poses within %.1f mm / %.3f rad\n",
                (unsigned long long)seed, r->stats.teach_time_s, r->wall_time_s, r->stats.undos,
                1000 * c.max_position_error_m, c.max_angle_error_rad);
  }
}

// What an expert taught, run in the cell on the 8-object test schedule with the wrist camera.
TEST(ExpertTeach, TaughtProgramHandlesEveryObjectOfTheTestSchedule) {
  TeachOptions opt;
  opt.seed = 1;
  opt.keyframes = false;
  auto r = teach(inputs().scenario, inputs().plan, profile("expert"), opt);
  ASSERT_TRUE(r) << r.error().message;
  task::Scenario s = inputs().scenario;
  s.arrivals.sequence = {"dip", "place", "dip", "place", "dip", "dip", "place", "dip"};
  s.fixture("crosses").occupied = {1};
  auto out = study::run_in_cell(s, r->program, study::wrist_camera_perception_factory(11));
  ASSERT_TRUE(out) << out.error().message;
  for (const auto& o : out->report.objects)
    if (o.outcome != study::Outcome::Correct)
      ADD_FAILURE() << "arrival " << o.arrival << " (" << o.class_name << "): " << study::to_string(o.outcome) << " " << o.detail;
  EXPECT_EQ(out->run.end, RunEnd::Idle) << out->run.message << " " << out->last_move_message;
  EXPECT_EQ(out->report.objects_total, 8);
  EXPECT_EQ(out->report.objects_correct, 8);
}

TEST(TypicalTeach, GesturesAreRecognizedAsMeant) {
  const auto model = robot::RobotModel::load(robot::default_robot_urdf_path());
  GestureAudit total;
  for (std::uint64_t seed : {1, 2}) {
    const Session s = teach_logged("typical", seed);
    const GestureAudit a = audit_gestures(s.log, model, X_world_base(inputs().scenario));
    for (const auto& [k, v] : a.confusion)
      if (k.substr(0, k.find("->")) != k.substr(k.find("->") + 2)) std::printf("typical seed %llu: %s x%d\n", (unsigned long long)seed, k.c_str(), v);
    total.intended += a.intended;
    total.recognized += a.recognized;
    total.false_gestures += a.false_gestures;
    EXPECT_EQ(s.result.stats.gestures_performed, a.intended + a.botched);
    EXPECT_EQ(logged_errors(s.log), s.result.stats.errors) << "teach.json errors must match the log's annotations";
  }
  std::printf("typical: %d/%d gestures recognized as meant (%.1f %%), %d false\n", total.recognized, total.intended,
              100.0 * total.accuracy(), total.false_gestures);
  ASSERT_GT(total.intended, 20);
  EXPECT_GE(total.accuracy(), 0.98);
}

TEST(NoviceTeach, ErrorsOccurAtTheirConfiguredRatesAndSessionsEnd) {
  const Profile novice = profile("novice");
  const std::map<std::string, double> rate = {{"forgot_save", novice.errors.forgot_save},
                                              {"wrong_link", novice.errors.wrong_link},
                                              {"forgot_branch", novice.errors.forgot_branch},
                                              {"botched_gesture", novice.errors.botched_gesture}};
  std::map<std::string, int> k, n;
  int hints = 0;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    SCOPED_TRACE("novice seed " + std::to_string(seed));
    const Session s = teach_logged("novice", seed);  // returns: the session ended
    const TeachStats& st = s.result.stats;
    EXPECT_LE(st.teach_time_s, inputs().plan.max_session_time_s + 300.0) << "the session must end";
    EXPECT_EQ(logged_errors(s.log), st.errors);
    for (const auto& [type, _] : rate) {
      k[type] += st.errors.count(type) ? st.errors.at(type) : 0;
      n[type] += st.opportunities.count(type) ? st.opportunities.at(type) : 0;
    }
    hints += st.hints;
    std::printf("novice seed %llu: %.0f s simulated, finished %d, hints %d, undos %d\n", (unsigned long long)seed,
                st.teach_time_s, st.finished, st.hints, st.undos);
  }
  for (const auto& [type, p] : rate) {
    const double pv = binomial_two_sided_p(k[type], n[type], p);
    std::printf("%-16s %3d of %3d opportunities (%.3f, configured %.3f), two-sided binomial p = %.3g\n", type.c_str(), k[type],
                n[type], n[type] ? double(k[type]) / n[type] : 0.0, p, pv);
    EXPECT_GT(n[type], 0) << type << " never had an opportunity";
    EXPECT_GE(pv, 0.001) << type << ": " << k[type] << " errors in " << n[type] << " opportunities is not a rate of " << p;
  }
}

}  // namespace
}  // namespace ersa::op
