// Unit tests of the batch runner: seeds, study files, statistics, and the process runner driven
// with a stand-in participant (fake_ersa.py) so they run in seconds. The acceptance tests with the
// real `ersa teach` / `ersa run` are study_acceptance.sh.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "batch/participant_row.hpp"
#include "batch/runner.hpp"
#include "batch/seeds.hpp"
#include "batch/study_spec.hpp"
#include "batch_support.hpp"
#include "batch/summary.hpp"

namespace fs = std::filesystem;
using namespace ersa::batch;
using namespace ersa::batch::testing;

namespace {

fs::path write_study(const fs::path& dir, const std::string& body) {
  const fs::path f = dir / "study.yaml";
  std::ofstream(f) << "version: 1\nscenario: " << ERSA_SOURCE_DIR << "/scenarios/dip_or_place.yaml\n" << body;
  return f;
}

const char* kFake = ERSA_SOURCE_DIR "/tests/batch/fake_ersa.py";

StudyOptions options(const fs::path& study, const fs::path& out, int jobs = 2) {
  StudyOptions o;
  o.study_file = study.string();
  o.out_dir = out.string();
  o.jobs = jobs;
  o.report = false;
  o.exe = kFake;
  o.version = "ersa test";
  return o;
}


}  // namespace

TEST(Seeds, SplitmixMatchesTheReferenceSequence) {
  // Reference splitmix64 (Vigna's splitmix64.c) from state 0: first outputs.
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(participant_seed(0, 1), 0xE220A8397B1DCDAFull >> 33);
  EXPECT_EQ(participant_seed(0, 2), 0x6E789E6AA1B965F4ull >> 33);
  EXPECT_NE(participant_seed(5, 1), participant_seed(6, 1));
  EXPECT_EQ(test_seed(5, 1, true), test_seed(5, 9, true));
  EXPECT_NE(test_seed(5, 1, false), test_seed(5, 9, false));
}

TEST(Seeds, QuotaAssignmentFollowsTheWeightsInEveryPrefix) {
  const std::vector<double> w = {2, 1};
  int count[2] = {0, 0};
  for (int p = 1; p <= 30; ++p) {
    ++count[assign_profile(w, p, 1, true)];
    EXPECT_LE(std::abs(count[0] - 2.0 * p / 3.0), 1.0) << "prefix " << p;
  }
  EXPECT_EQ(count[0], 20);
  EXPECT_EQ(count[1], 10);
  // Equal weights alternate.
  for (int p = 1; p <= 6; ++p) EXPECT_EQ(assign_profile({1, 1}, p, 1, true), (p - 1) % 2);
}

TEST(Seeds, RandomAssignmentIsNearTheWeights) {
  int first = 0;
  for (int p = 1; p <= 4000; ++p) first += assign_profile({3, 1}, p, 99, false) == 0;
  EXPECT_NEAR(first / 4000.0, 0.75, 0.03);  // 4.4 sigma of a binomial
}

TEST(Seeds, NormalDrawsHaveTheirMoments) {
  double s = 0, ss = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = draw_normal(participant_seed(3, i + 1), "speed", 1.0, 0.2);
    s += x;
    ss += x * x;
  }
  const double mean = s / n, sd = std::sqrt(ss / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.006);
  EXPECT_NEAR(sd, 0.2, 0.005);
}

TEST(StudyFile, ErrorsNameFileLineAndColumn) {
  const fs::path d = scratch_dir("errors");
  auto f = write_study(d, "participants: 4\nbase_seed: 1\npopulation:\n  profiles: [expert]\n  colour: red\n");
  auto s = load_study_file(f.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("study.yaml:7:3: population.colour: unknown key"), std::string::npos)
      << s.error().message;
  f = write_study(d, "base_seed: 1\npopulation: {profiles: [expert]}\n");
  s = load_study_file(f.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("participants: missing"), std::string::npos) << s.error().message;
  f = write_study(d, "participants: many\nbase_seed: 1\npopulation: {profiles: [expert]}\n");
  s = load_study_file(f.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find(":3:15: participants: expected an integer"), std::string::npos) << s.error().message;
  f = write_study(d, "participants: 2\nbase_seed: 1\npopulation: {profiles: [expert]}\ndebug: {crash_participants: [3]}\n");
  s = load_study_file(f.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("no participant 3"), std::string::npos) << s.error().message;
  // An interface mapping is wrong as a whole: each key is valid alone, the two together are not.
  f = write_study(d, "participants: 2\nbase_seed: 1\npopulation: {profiles: [expert]}\nconditions:\n  - name: g\n"
                     "    set: {system.interface.gripper: tap_twice, system.interface.branch: tap_twice}\n");
  s = load_study_file(f.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("conditions[0].set: "), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("tap_twice already gives the gripper command"), std::string::npos) << s.error().message;
  f = write_study(d, "participants: 2\nbase_seed: 1\npopulation: {profiles: [expert]}\nconditions:\n  - name: g\n"
                     "    set: {system.interface.object: nod}\n");
  s = load_study_file(f.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("conditions[0].set.system.interface.object"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("unknown gesture \"nod\""), std::string::npos) << s.error().message;
}

TEST(StudyFile, ShippedStudiesLoad) {
  for (const auto& e : fs::directory_iterator(fs::path(ERSA_SOURCE_DIR) / "scenarios" / "studies")) {
    auto s = load_study_file(e.path().string());
    EXPECT_TRUE(s) << (s ? "" : s.error().message);
    if (s) {
      EXPECT_TRUE(s->warnings.empty()) << e.path() << ": " << s->warnings.front();
    }
  }
}

TEST(StudyFile, ProfilesInStepWithTheConditionsAreAWarning) {
  const fs::path d = scratch_dir("confound");
  // Two equal profiles under the quota alternate exactly like two conditions: confounded.
  auto f = write_study(d, "participants: 20\nbase_seed: 3\npopulation: {profiles: [expert, novice]}\n"
                          "conditions: [{name: a}, {name: b}]\n");
  auto s = load_study_file(f.string());
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_EQ(s->warnings.size(), 2u);
  EXPECT_NE(s->warnings[0].find("confounded"), std::string::npos) << s->warnings[0];
  EXPECT_NE(s->warnings[0].find("10 in a, 0 in b"), std::string::npos) << s->warnings[0];
  // Drawn at random per participant, or one profile: no warning.
  f = write_study(d, "participants: 200\nbase_seed: 3\npopulation: {assignment: random, profiles: [expert, novice]}\n"
                     "conditions: [{name: a}, {name: b}]\n");
  s = load_study_file(f.string());
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->warnings.empty()) << s->warnings.front();
}

TEST(Summary, DescribeMatchesHandComputedStatistics) {
  const std::vector<double> xs = {5, 1, 3, 2, 4};
  const auto j = describe(xs, {});
  EXPECT_DOUBLE_EQ(j["mean"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["sd"].get<double>(), std::sqrt(2.5));
  EXPECT_DOUBLE_EQ(j["median"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["q1"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["q3"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(quantile_sorted({1, 2, 3, 4}, 0.25), 1.75);  // numpy: np.quantile([1,2,3,4], .25)
  const double lo = j["ci"][0].get<double>(), hi = j["ci"][1].get<double>();
  EXPECT_LT(lo, 3.0);
  EXPECT_GT(hi, 3.0);
  // Bootstrap interval of the mean is about mean +- 1.96 * sd_pop / sqrt(n) = 3 +- 1.24.
  EXPECT_NEAR(hi - lo, 2 * 1.96 * std::sqrt(2.0) / std::sqrt(5.0), 0.4);
  EXPECT_EQ(describe(xs, {}).dump(), j.dump());  // fixed seed: same bytes
  EXPECT_EQ(describe({}, {})["n"].get<int>(), 0);
}

TEST(Rows, CsvHasOneColumnPerErrorTypeAndEmptyCellsForFailures) {
  ParticipantRow a;
  a.participant = 1, a.profile = "expert", a.status = "ok", a.pacu_level = 5, a.hints = 0, a.undos = 1;
  a.teach_time_s = 12.5, a.objects_total = 8, a.objects_correct = 8, a.errors = {{"forgot_save", 2}};
  ParticipantRow b;
  b.participant = 2, b.profile = "novice", b.status = "failed", b.reason = "teach: killed by signal 11 (SIGSEGV)";
  const std::string csv = participants_csv({a, b});
  std::istringstream in(csv);
  std::string header, r1, r2;
  std::getline(in, header), std::getline(in, r1), std::getline(in, r2);
  EXPECT_NE(header.find("participant,profile,condition,seed,"), std::string::npos);
  EXPECT_NE(header.find(",errors_forgot_save,"), std::string::npos);
  EXPECT_NE(r1.find("ok,,5,"), std::string::npos) << r1;
  EXPECT_NE(r1.find(",12.5,8,8,"), std::string::npos) << r1;
  EXPECT_NE(r2.find("failed,teach: killed by signal 11 (SIGSEGV),,"), std::string::npos) << r2;
  // Every error type of the profile is a column whatever happened, so studies concatenate; an
  // ok row without that error has 0, a failed one an empty cell.
  for (const char* t : {"forgot_save", "wrong_link", "forgot_branch", "botched_gesture"})
    EXPECT_NE(header.find(std::string(",errors_") + t + ","), std::string::npos) << t << ": " << header;
  EXPECT_EQ(participants_csv({b}).substr(0, participants_csv({b}).find('\n')), header);
}

TEST(Runner, SmallStudyWithStandInParticipantsAndItsSummary) {
  const fs::path d = scratch_dir("small");
  auto f = write_study(d, "participants: 6\nbase_seed: 7\npopulation: {profiles: [expert, novice]}\n");
  ASSERT_EQ(run_study(options(f, d / "out")), 0);
  const auto summary = nlohmann::json::parse(read_file(d / "out" / "summary.json"));
  EXPECT_EQ(summary["participants"].get<int>(), 6);
  EXPECT_EQ(summary["profiles"]["expert"]["participants"].get<int>(), 3);
  // Oracle: the mean level recomputed from the participant files.
  double sum = 0;
  for (int p = 1; p <= 6; ++p) {
    char name[16];
    std::snprintf(name, sizeof name, "p%04d", p);
    const auto j = nlohmann::json::parse(read_file(d / "out" / "participants" / name / "participant.json"));
    EXPECT_EQ(j["status"], "ok");
    EXPECT_EQ(j["seed"].get<std::uint64_t>(), participant_seed(7, p));
    sum += j["pacu_level"].get<int>();
  }
  EXPECT_DOUBLE_EQ(summary["pacu_mean"].get<double>(), sum / 6);
}

// keyframes: false asks every teach and run stage for no keyframes; by default none is asked.
TEST(Runner, KeyframesFalseAsksEveryStageForNoKeyframes) {
  for (const bool off : {false, true}) {
    const fs::path d = scratch_dir(off ? "no_keyframes" : "keyframes");
    const fs::path argv_dir = d / "argv";
    auto f = write_study(d, std::string("participants: 2\nbase_seed: 7\npopulation: {profiles: [typical]}\n") +
                                (off ? "keyframes: false\n" : ""));
    setenv("FAKE_ERSA_COUNT_DIR", argv_dir.c_str(), 1);
    const int rc = run_study(options(f, d / "out"));
    unsetenv("FAKE_ERSA_COUNT_DIR");
    ASSERT_EQ(rc, 0);
    int stages = 0, asked = 0;
    for (const auto& e : fs::directory_iterator(argv_dir)) {
      const std::string argv = read_file(e.path());
      if (argv.rfind("teach ", 0) != 0 && argv.rfind("run ", 0) != 0) continue;
      ++stages;
      if (argv.find(" --no-keyframes") != std::string::npos) ++asked;
    }
    EXPECT_EQ(stages, 4) << "two participants, a teach and a run stage each";
    EXPECT_EQ(asked, off ? 4 : 0);
  }
}

TEST(Runner, CrashAndHangAreFailuresAndTheOthersComplete) {
  const fs::path d = scratch_dir("faults");
  auto f = write_study(d,
                       "participants: 5\nbase_seed: 7\npopulation: {profiles: [typical]}\nlimits: {teach_s: 0.5}\n"
                       "debug: {crash_participants: [3], hang_participants: [4]}\n");
  ASSERT_EQ(run_study(options(f, d / "out", 3)), 0);
  const auto rows = read_file(d / "out" / "participants.csv");
  const auto summary = nlohmann::json::parse(read_file(d / "out" / "summary.json"));
  EXPECT_EQ(summary["failed"].get<int>(), 2);
  EXPECT_EQ(summary["completed"].get<int>(), 3);
  EXPECT_NE(rows.find("\n3,typical,"), std::string::npos);
  EXPECT_NE(rows.find("failed,teach: killed by signal 11 (SIGSEGV)"), std::string::npos) << rows;
  // A stopped process uses no CPU: the wall-clock guard (4 x the CPU limit) ends it.
  EXPECT_NE(rows.find("failed,teach: timeout: not finished after 2 s wall (4 x its CPU limit; killed)"),
            std::string::npos)
      << rows;
}

// The stage limits are CPU time: a participant that computes without end is stopped by the
// kernel at its limit (RLIMIT_CPU), however long that takes on a busy machine.
TEST(Runner, AStageThatUsesTheCpuWithoutEndMeetsItsCpuLimit) {
  const fs::path d = scratch_dir("cpu_limit");
  auto f = write_study(d, "participants: 1\nbase_seed: 7\npopulation: {profiles: [typical]}\nlimits: {teach_s: 1}\n");
  setenv("FAKE_ERSA_SPIN", "1", 1);
  const int rc = run_study(options(f, d / "out"));
  unsetenv("FAKE_ERSA_SPIN");
  ASSERT_EQ(rc, 0);
  const auto rows = read_file(d / "out" / "participants.csv");
  EXPECT_NE(rows.find("failed,teach: CPU limit of 1 s reached (killed)"), std::string::npos) << rows;
}

TEST(Runner, RerunSkipsFinishedParticipantsAndShardsMergeToTheSameStudy) {
  const fs::path d = scratch_dir("shards");
  auto f = write_study(d, "participants: 7\nbase_seed: 11\npopulation: {profiles: [{name: a, weight: 2}, b]}\n");
  ASSERT_EQ(run_study(options(f, d / "whole")), 0);
  // Rerun: nothing started again.
  setenv("FAKE_ERSA_COUNT_DIR", (d / "count").c_str(), 1);
  ASSERT_EQ(run_study(options(f, d / "whole")), 0);
  EXPECT_FALSE(fs::exists(d / "count"));
  unsetenv("FAKE_ERSA_COUNT_DIR");
  // A stale half-done participant (as a kill leaves it) is redone, a finished one is not.
  fs::rename(d / "whole" / "participants" / "p0005", d / "whole" / "participants" / "p0005.tmp");
  setenv("FAKE_ERSA_COUNT_DIR", (d / "count").c_str(), 1);
  ASSERT_EQ(run_study(options(f, d / "whole")), 0);
  unsetenv("FAKE_ERSA_COUNT_DIR");
  EXPECT_EQ(std::distance(fs::directory_iterator(d / "count"), fs::directory_iterator()), 2);  // teach + run
  const std::string whole_csv = read_file(d / "whole" / "participants.csv");
  for (int i = 1; i <= 2; ++i) {
    auto o = options(f, d / ("s" + std::to_string(i)));
    o.shard_index = i, o.shard_count = 2;
    ASSERT_EQ(run_study(o), 0);
  }
  ASSERT_EQ(merge_studies({(d / "s1").string(), (d / "s2").string()}, (d / "merged").string(), false, "ersa test"), 0);
  EXPECT_EQ(read_file(d / "merged" / "participants.csv"), whole_csv);
  EXPECT_EQ(read_file(d / "merged" / "summary.json"), read_file(d / "whole" / "summary.json"));
  // Overlapping shards and different studies are refused.
  EXPECT_EQ(merge_studies({(d / "s1").string(), (d / "s1").string()}, (d / "m2").string(), false, "t"), 1);
  const fs::path d2 = scratch_dir("other");
  auto g = write_study(d2, "participants: 7\nbase_seed: 12\npopulation: {profiles: [{name: a, weight: 2}, b]}\n");
  auto o = options(g, d2 / "s2");
  o.shard_index = 2, o.shard_count = 2;
  ASSERT_EQ(run_study(o), 0);
  EXPECT_EQ(merge_studies({(d / "s1").string(), (d2 / "s2").string()}, (d / "m3").string(), false, "t"), 1);
  // A study directory is not reused for another study.
  EXPECT_EQ(run_study(options(g, d / "whole")), 2);
}

// Fault injection: a participant process killed while it writes each of its output
// files. The kill is a failure with its reason, the half-written file is never read as a result,
// and --retry-failed brings the study to the same rows and summary as an uninterrupted run.
TEST(Runner, AParticipantKilledWhileWritingEachFileIsRedoneToTheSameRows) {
  const fs::path d = scratch_dir("kill_writes");
  auto f = write_study(d, "participants: 4\nbase_seed: 5\npopulation: {profiles: [typical]}\n");
  ASSERT_EQ(run_study(options(f, d / "clean")), 0);
  const std::string clean_csv = read_file(d / "clean" / "participants.csv");
  const std::string clean_summary = read_file(d / "clean" / "summary.json");
  // The stand-in writes teach.json, program.json, program.dot (teach) and result.json (run).
  for (const std::string point : {"teach:1", "teach:2", "teach:3", "run:1"}) {
    SCOPED_TRACE(point);
    const std::string tag = point.substr(0, point.find(':')) + point.substr(point.find(':') + 1);
    const fs::path out = d / ("killed_" + tag);
    setenv("FAKE_ERSA_KILL_AT", point.c_str(), 1);
    setenv("FAKE_ERSA_KILL_ONCE", (d / ("marker_" + tag)).c_str(), 1);
    const int rc = run_study(options(f, out));
    unsetenv("FAKE_ERSA_KILL_AT");
    unsetenv("FAKE_ERSA_KILL_ONCE");
    ASSERT_EQ(rc, 0);
    ASSERT_TRUE(fs::exists(d / ("marker_" + tag))) << "the fault was not injected";
    const auto summary = nlohmann::json::parse(read_file(out / "summary.json"));
    EXPECT_EQ(summary["failed"].get<int>(), 1);
    const std::string csv = read_file(out / "participants.csv");
    EXPECT_NE(csv.find(point.substr(0, point.find(':')) + ": killed by signal 9 (SIGKILL)"), std::string::npos) << csv;
    EXPECT_NE(csv, clean_csv);
    auto again = options(f, out);
    again.retry_failed = true;
    ASSERT_EQ(run_study(again), 0);
    EXPECT_EQ(read_file(out / "participants.csv"), clean_csv);
    EXPECT_EQ(read_file(out / "summary.json"), clean_summary);
  }
}

// A participant.json cut short (as a full disk left it before writes were checked) is not a
// finished participant: a plain rerun does it again.
TEST(Runner, AnUnreadableParticipantFileIsRunAgain) {
  const fs::path d = scratch_dir("half_written");
  auto f = write_study(d, "participants: 3\nbase_seed: 9\npopulation: {profiles: [typical]}\n");
  ASSERT_EQ(run_study(options(f, d / "out")), 0);
  const std::string clean_csv = read_file(d / "out" / "participants.csv");
  const fs::path pj = d / "out" / "participants" / "p0002" / "participant.json";
  const std::string text = read_file(pj);
  std::ofstream(pj, std::ios::trunc) << text.substr(0, text.size() / 2);
  setenv("FAKE_ERSA_COUNT_DIR", (d / "count").c_str(), 1);
  ASSERT_EQ(run_study(options(f, d / "out")), 0);
  unsetenv("FAKE_ERSA_COUNT_DIR");
  EXPECT_EQ(std::distance(fs::directory_iterator(d / "count"), fs::directory_iterator()), 2);  // teach + run of p2
  EXPECT_EQ(read_file(d / "out" / "participants.csv"), clean_csv);
}

// ---------------------------------------------------------------- design experiments

TEST(DesignStats, PermutationTestIsExactForSmallGroups) {
  // a = {5,5,5}, b = {3,3,3}: of the C(6,3) = 20 splits only the two extreme ones reach |d| = 2.
  bool exact = false;
  long splits = 0;
  EXPECT_DOUBLE_EQ(permutation_p({5, 5, 5}, {3, 3, 3}, {}, &exact, &splits), 2.0 / 20.0);
  EXPECT_TRUE(exact);
  EXPECT_EQ(splits, 20);
  // scipy.stats.permutation_test((a, b), |mean(x) - mean(y)|, permutation_type="independent",
  // alternative="greater", n_resamples=inf) gives 0.12337662337662338 (= 114 / 924).
  EXPECT_NEAR(permutation_p({5, 5, 4, 3, 5, 2}, {3, 3, 4, 2, 1, 3}, {}), 114.0 / 924.0, 1e-15);
  // Monte Carlo beyond the limit: near the exact value, and the same every time.
  SummaryOptions mc;
  mc.permutation_exact_limit = 10;
  const double p = permutation_p({5, 5, 4, 3, 5, 2}, {3, 3, 4, 2, 1, 3}, mc, &exact);
  EXPECT_FALSE(exact);
  EXPECT_NEAR(p, 114.0 / 924.0, 0.01);
  EXPECT_EQ(p, permutation_p({5, 5, 4, 3, 5, 2}, {3, 3, 4, 2, 1, 3}, mc));
}

TEST(DesignStats, MannWhitneyMatchesScipy) {
  // scipy.stats.mannwhitneyu(a, b, method="asymptotic").pvalue (SciPy 1.10.1)
  EXPECT_NEAR(mann_whitney_p({1, 2, 3, 4, 5}, {6, 7, 8, 9, 10}), 0.012185780355344813, 1e-12);
  EXPECT_NEAR(mann_whitney_p({5, 5, 4, 3, 5, 2}, {3, 3, 4, 2, 1, 3}), 0.09934362025844228, 1e-12);
  EXPECT_EQ(mann_whitney_p({4, 4}, {4, 4, 4}), 1.0);  // all tied
}

TEST(DesignStats, BootstrapIntervalAndPower) {
  const auto c = compare_groups({5, 5, 5, 5}, {3, 3, 3, 3, 3}, {});
  EXPECT_DOUBLE_EQ(c["difference"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(c["ci"][0].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(c["ci"][1].get<double>(), 2.0);
  ASSERT_EQ(c["power"].size(), 4u);
  EXPECT_EQ(c["power"][0]["n_per_group"].get<int>(), 7);
  EXPECT_DOUBLE_EQ(c["power"][0]["power"].get<double>(), 1.0);  // every draw: 5s against 3s
  // The same distribution in both groups: detected about alpha of the time, never more than 10 %.
  const std::vector<double> g = {2, 3, 3, 4, 4, 4, 5, 5, 5, 5};
  for (int n : {7, 30}) EXPECT_LT(power_of(g, g, n, {}), 0.1) << n;
  // A real difference: power grows with n.
  const std::vector<double> lo = {1, 2, 2, 3, 3, 3, 4, 4, 5, 5};
  const double p7 = power_of(g, lo, 7, {}), p60 = power_of(g, lo, 60, {});
  EXPECT_LT(p7, p60);
  EXPECT_GT(p60, 0.9);
  EXPECT_EQ(compare_groups(g, lo, {}).dump(), compare_groups(g, lo, {}).dump());  // seeded
}

TEST(DesignStats, ConditionsInTheSummary) {
  std::vector<ParticipantRow> rows;
  for (int p = 1; p <= 8; ++p) {
    ParticipantRow r;
    r.participant = p, r.profile = "typical", r.status = "ok";
    r.condition = p % 2 ? "on" : "off";
    r.pacu_level = p % 2 ? 5 : 3;
    r.program_quality = "correct";
    r.hints = p % 2 ? 0 : 2;
    r.hints_by_kind = {{"missing_save", r.hints.value()}};
    r.errors = {{"forgot_save", 1}};
    r.teach_time_s = 100 + p;
    r.outcome = "completed";
    rows.push_back(r);
  }
  const auto j = make_summary(rows, "design", "rubric");
  ASSERT_TRUE(j.contains("conditions"));
  EXPECT_EQ(j["condition_order"], nlohmann::json({"on", "off"}));
  EXPECT_EQ(j["conditions"]["on"]["participants"].get<int>(), 4);
  EXPECT_EQ(j["conditions"]["off"]["pacu_level_histogram"], nlohmann::json({0, 0, 0, 4, 0, 0}));
  EXPECT_EQ(j["conditions"]["off"]["correct_programs"].get<int>(), 4);
  EXPECT_EQ(j["conditions"]["off"]["hints_by_kind"]["missing_save"].get<int>(), 8);
  EXPECT_EQ(j["conditions"]["on"]["errors"]["forgot_save"]["total"].get<double>(), 4);
  ASSERT_EQ(j["comparisons"].size(), 1u);
  const auto& c = j["comparisons"][0];
  EXPECT_EQ(c["a"], "on");
  EXPECT_EQ(c["b"], "off");
  EXPECT_DOUBLE_EQ(c["difference"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(c["p_permutation"].get<double>(), 2.0 / 70.0);  // C(8,4) = 70 splits, two extreme
  EXPECT_FALSE(make_summary({}, "none", "r").contains("conditions"));
}

TEST(DesignStats, PairedTestsMatchScipy) {
  // scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False, method="approx").pvalue and
  // scipy.stats.permutation_test((d,), |mean|, permutation_type="samples", n_resamples=inf) (SciPy 1.10.1)
  EXPECT_NEAR(wilcoxon_p({1, 2, -1, 0, 3, 1, 1, -2}), 0.3008027423277617, 1e-12);
  EXPECT_NEAR(wilcoxon_p({1, 1, 1, 0, 0, -1, 1, 2, 1, 1}), 0.034808478811867126, 1e-12);
  EXPECT_EQ(wilcoxon_p({0, 0, 0}), 1.0) << "every difference 0";
  bool exact = false;
  long patterns = 0;
  EXPECT_NEAR(sign_flip_p({1, 2, -1, 0, 3, 1, 1, -2}, {}, &exact, &patterns), 0.40625, 1e-12);
  EXPECT_TRUE(exact);
  EXPECT_EQ(patterns, 128) << "2^7 patterns of the nonzero differences";
  EXPECT_NEAR(sign_flip_p({1, 1, 1, 0, 0, -1, 1, 2, 1, 1}, {}), 0.0625, 1e-12);
  // The same person higher by one in a, every time: the paired test sees it at once, the mean
  // difference is exact and its interval has no width.
  const std::vector<double> b = {2, 3, 2, 4, 3, 2, 3, 2}, a = {3, 4, 3, 5, 4, 3, 4, 3};
  const auto c = compare_paired(a, b, {});
  EXPECT_EQ(c["persons"].get<int>(), 8);
  EXPECT_DOUBLE_EQ(c["mean_difference"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(c["ci"][0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(c["ci"][1].get<double>(), 1.0);
  EXPECT_EQ(c["higher_in_a"].get<int>(), 8);
  EXPECT_EQ(c["same"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(c["p_sign_flip"].get<double>(), 2.0 / 256.0);
  EXPECT_EQ(c["power"][0]["participants"].get<int>(), 7);
  EXPECT_DOUBLE_EQ(c["power"][3]["power"].get<double>(), 1.0) << "60 persons, all +1";
  EXPECT_LT(compare_groups(a, b, {})["power"][0]["power"].get<double>(), c["power"][0]["power"].get<double>())
      << "7 per group between groups sees less than 7 persons paired";
}

// design: paired (docs/formats/study.md): participants 2k-1 and 2k are one person (seed, profile
// draws, test seed) in the two conditions; the summary pairs them; SciPy agrees.
TEST(DesignStats, APairedStudyTeachesEachPersonInEveryConditionAndAgreesWithScipy) {
  const fs::path d = scratch_dir("paired");
  const std::string body =
      "base_seed: 11\npopulation: {profiles: [typical]}\ndesign: paired\n"
      "conditions:\n"
      "  - {name: warning_on, set: {system.programmer.warn_restore_before_save: 'true'}}\n"
      "  - {name: warning_off, set: {system.programmer.warn_restore_before_save: 'false'}}\n";
  auto f = write_study(d, "participants: 12\n" + body);
  ASSERT_EQ(run_study(options(f, d / "out")), 0);
  const auto rows = read_study_rows((d / "out").string());
  ASSERT_EQ(rows.size(), 12u);
  for (std::size_t i = 0; i + 1 < rows.size(); i += 2) {
    EXPECT_EQ(rows[i].seed, rows[i + 1].seed) << "participants " << rows[i].participant << " and " << rows[i + 1].participant;
    EXPECT_EQ(rows[i].test_seed, rows[i + 1].test_seed);
    EXPECT_EQ(rows[i].profile, rows[i + 1].profile);
    EXPECT_EQ(rows[i].condition, "warning_on");
    EXPECT_EQ(rows[i + 1].condition, "warning_off");
    if (i >= 2) {
      EXPECT_NE(rows[i].seed, rows[i - 2].seed) << "another person";
    }
  }
  const auto s = nlohmann::json::parse(read_file(d / "out" / "summary.json"));
  ASSERT_TRUE(s["comparisons"][0].contains("paired")) << s["comparisons"][0].dump();
  const auto& pr = s["comparisons"][0]["paired"];
  EXPECT_EQ(pr["persons"].get<int>(), 6);
  EXPECT_NE(pr["sign_flip"].get<std::string>().find("exact"), std::string::npos);
  // The stand-in gives one hint more with the warning off: never a higher level off than on.
  EXPECT_EQ(pr["lower_in_a"].get<int>(), 0);
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import scipy' 2> /dev/null"), 0) << "no SciPy (python3-scipy)";
  const std::string cmd = std::string("/usr/bin/python3 ") + ERSA_SOURCE_DIR + "/tests/batch/check_design_stats.py " + (d / "out").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // Bad designs are refused naming the field.
  auto odd = load_study_file(write_study(scratch_dir("paired_odd"), "participants: 13\n" + body).string());
  ASSERT_FALSE(odd);
  EXPECT_NE(odd.error().message.find("participants"), std::string::npos) << odd.error().message;
  EXPECT_NE(odd.error().message.find("multiple of 2"), std::string::npos) << odd.error().message;
  auto alone = load_study_file(
      write_study(scratch_dir("paired_alone"), "participants: 4\nbase_seed: 1\npopulation: {profiles: [typical]}\ndesign: paired\n").string());
  ASSERT_FALSE(alone);
  EXPECT_NE(alone.error().message.find("design"), std::string::npos) << alone.error().message;
  EXPECT_NE(alone.error().message.find("at least two conditions"), std::string::npos) << alone.error().message;
  // A replay study runs each recorded session once: nothing to pair, refused before anything runs.
  StudyOptions ro = options(f, d / "replayed");
  ro.replay_dir = d.string();
  EXPECT_EQ(run_study(ro), 2);
  EXPECT_FALSE(fs::exists(d / "replayed" / "participants"));
}

TEST(DesignStats, StandInStudyWithConditionsAgreesWithScipy) {
  const fs::path d = scratch_dir("design");
  auto f = write_study(d,
                       "participants: 12\nbase_seed: 11\npopulation: {profiles: [typical]}\n"
                       "conditions:\n"
                       "  - {name: warning_on, set: {system.programmer.warn_restore_before_save: 'true'}}\n"
                       "  - {name: warning_off, set: {system.programmer.warn_restore_before_save: 'false'}}\n");
  ASSERT_EQ(run_study(options(f, d / "out")), 0);
  const auto s = nlohmann::json::parse(read_file(d / "out" / "summary.json"));
  ASSERT_TRUE(s.contains("comparisons"));
  EXPECT_EQ(s["conditions"]["warning_on"]["participants"].get<int>(), 6);
  EXPECT_EQ(s["comparisons"][0]["a"], "warning_on");
  EXPECT_NE(s["comparisons"][0]["permutation"].get<std::string>().find("exact"), std::string::npos);
  // SciPy comes with scripts/install-deps.sh (python3-scipy): without it this is a failure, not a skip.
  ASSERT_EQ(std::system("/usr/bin/python3 -c 'import scipy' 2> /dev/null"), 0) << "no SciPy (python3-scipy)";
  const std::string cmd = std::string("/usr/bin/python3 ") + ERSA_SOURCE_DIR + "/tests/batch/check_design_stats.py " + (d / "out").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}
