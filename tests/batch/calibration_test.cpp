// ersa calibrate (study/batch/calibration.hpp) with the stand-in participant (fake_ersa.py), whose
// hints follow the profile's question rate: the fit must find the rate that gives the target level.
#include <gtest/gtest.h>

#include <cmath>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch/calibration.hpp"
#include "batch/study_spec.hpp"
#include "batch_support.hpp"
#include "ersa_source_dir.hpp"

namespace fs = std::filesystem;
using namespace ersa::batch;
using namespace ersa::batch::testing;

namespace {

// A base study and a calibration of two parameters around it, in `dir`.
fs::path write_calibration(const fs::path& dir, const std::string& extra = "", const std::string& base_extra = "") {
  std::ofstream(dir / "base.yaml") << "version: 1\nscenario: " << ERSA_SOURCE_DIR << "/scenarios/dip_or_place.yaml\n"
                                   << "participants: 1\nbase_seed: 1\npopulation: {profiles: [{name: typical, vary: "
                                   << "{errors.wrong_link: {uniform: [0.0, 0.1]}}}], profile_dir: " << ERSA_SOURCE_DIR
                                   << "/scenarios/profiles}\nrubric: " << ERSA_SOURCE_DIR << "/scenarios/rubric.yaml\n"
                                   << base_extra;
  std::ofstream(dir / "calib.yaml")
      << "version: 1\nname: tiny\nstudy: base.yaml\n"
      << "parameters:\n"
      << "  - {key: recovery.ask_probability, range: [0.0, 0.4], initial: 0.1, spread: 0.02}\n"
      << "  - {key: errors.forgot_save, range: [0.1, 0.9], initial: 0.5}\n"
      << "design: {rounds: 2, points_per_round: 4, participants: 20, seed: 11}\n"
      << "targets:\n"
      << "  mean_level: {value: 2.43, n: 7, tolerance: 0.2, source: test}\n"
      << "  hint_share: {min: 0.5, source: test}\n"
      << "  error_ranking: {order: [forgot_save, wrong_link], among: [forgot_save, wrong_link], source: test}\n"
      << "assumptions:\n  - {measure: teach_time_s, range: [100, 200], source: test}\n"
      << "output: {population: pop/fitted.yaml, participants: 50, base_seed: 12}\n"
      << extra;
  return dir / "calib.yaml";
}

CalibrationOptions options(const fs::path& file, const fs::path& out) {
  CalibrationOptions o;
  o.file = file.string();
  o.out_dir = out.string();
  o.jobs = 2;
  o.exe = ERSA_SOURCE_DIR "/tests/batch/fake_ersa.py";
  o.version = "ersa test";
  return o;
}


}  // namespace

TEST(Calibration, StandInFitFindsTheTargetLevelAndWritesALoadableStudy) {
  const fs::path d = scratch_dir("fit");
  const fs::path file = write_calibration(d);
  ASSERT_EQ(run_calibration(options(file, d / "out")), 0);
  const auto fit = nlohmann::json::parse(read_file(d / "out" / "fit.json"));
  // 2 rounds x 4 points + the check.
  ASSERT_EQ(fit["points"].size(), 9u);
  const double ask = fit["parameters"][0]["fitted"].get<double>();
  const double level = fit["check"]["stats"]["mean_level"].get<double>();
  // The stand-in's rubric: hints = floor(20 ask + u) -> level 2.43 needs ask near 0.15-0.2.
  EXPECT_GT(ask, 0.08);
  EXPECT_LT(ask, 0.3);
  EXPECT_NEAR(level, 2.43, 0.35) << "ask " << ask;
  // Each statistic's Monte Carlo error at the check point: the mean level's is sd / sqrt(n) of the
  // check's own levels (computed here from them), a share's sqrt(p (1 - p) / n).
  {
    const auto& st = fit["check"]["stats"];
    const auto levels = st["levels"].get<std::vector<int>>();
    ASSERT_GE(levels.size(), 2u);
    double m = 0, ss = 0;
    for (int v : levels) m += v;
    m /= levels.size();
    for (int v : levels) ss += (v - m) * (v - m);
    const double n = double(levels.size());
    EXPECT_NEAR(st["standard_errors"]["mean_level"].get<double>(), std::sqrt(ss / (n - 1) / n), 1e-12);
    const double p = st["hint_share"].get<double>();
    EXPECT_NEAR(st["standard_errors"]["hint_share"].get<double>(), std::sqrt(p * (1 - p) / n), 1e-12);
    bool shown = false;
    for (const auto& t : fit["targets"])
      if (t["target"].get<std::string>().rfind("mean level", 0) == 0) shown = t["got"].get<std::string>().find(" +- ") != std::string::npos;
    EXPECT_TRUE(shown) << fit["targets"].dump();
  }
  // Every point ran the same people (common random numbers): the same seeds at every point.
  const auto p1 = nlohmann::json::parse(read_file(d / "out" / "points" / "r1p1" / "participants" / "p0003" / "participant.json"));
  const auto p2 = nlohmann::json::parse(read_file(d / "out" / "points" / "r2p2" / "participants" / "p0003" / "participant.json"));
  EXPECT_EQ(p1["seed"], p2["seed"]);
  // The fitted population is a study with the output's size and seed and the fitted values.
  // Written under --out, never where output.population points (the file a fit is for).
  EXPECT_FALSE(fs::exists(d / "pop" / "fitted.yaml"));
  auto pop = load_study_file((d / "out" / "fitted.yaml").string());
  ASSERT_TRUE(pop) << pop.error().message;
  EXPECT_EQ(pop->participants, 50);
  EXPECT_EQ(pop->base_seed, 12u);
  ASSERT_EQ(pop->profiles.size(), 1u);
  const auto& vary = pop->profiles[0].vary;
  ASSERT_TRUE(vary.count("recovery.ask_probability"));
  const auto& a = vary.at("recovery.ask_probability").args;
  EXPECT_LE(a[0], ask);
  EXPECT_GE(a[1], ask);
  EXPECT_LE(a[1] - a[0], 0.04 + 1e-12);  // the spread, +-0.02
  EXPECT_TRUE(vary.count("errors.wrong_link"));  // the base study's own spread is kept
  EXPECT_NE(read_file(d / "out" / "fit_report.md").find("| `recovery.ask_probability` |"), std::string::npos);
  // Rerunning continues (nothing to run) and gives the same bytes.
  const std::string first = read_file(d / "out" / "fit.json");
  ASSERT_EQ(run_calibration(options(file, d / "out")), 0);
  EXPECT_EQ(read_file(d / "out" / "fit.json"), first);
}

TEST(Calibration, BadFilesNameTheField) {
  const fs::path d = scratch_dir("bad");
  const auto message = [&](const std::string& extra, const std::string& base_extra = "") {
    auto r = load_calibration_file(write_calibration(d, extra, base_extra).string());
    return r ? std::string("loaded") : r.error().message;
  };
  EXPECT_EQ(message(""), "loaded");
  EXPECT_NE(message("bogus: 1\n").find("bogus"), std::string::npos);
  const fs::path f = write_calibration(d);
  auto text = read_file(f);
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    std::ofstream(d / "calib.yaml") << t;
    auto r = load_calibration_file((d / "calib.yaml").string());
    return r ? std::string("loaded") : r.error().message;
  };
  EXPECT_NE(with("recovery.ask_probability", "recovery.no_such").find("parameters[0].key"), std::string::npos);
  EXPECT_NE(with("range: [0.0, 0.4]", "range: [0.4, 0.0]").find("parameters[0].range"), std::string::npos);
  EXPECT_NE(with("range: [0.1, 0.9]", "range: [0.1, 9]").find("parameters[1].key"), std::string::npos);  // forgot_save <= 1
  EXPECT_NE(with("base_seed: 12", "base_seed: 11").find("output.base_seed"), std::string::npos);
  EXPECT_NE(with("order: [forgot_save, wrong_link]", "order: [forgot_save, no_error]").find("error_ranking.order"), std::string::npos);
  EXPECT_NE(with("measure: teach_time_s", "measure: joy").find("assumptions[0].measure"), std::string::npos);
  EXPECT_NE(with("study: base.yaml", "study: none.yaml").find("no such file"), std::string::npos);
  std::ofstream(d / "calib.yaml") << text;
  EXPECT_NE(message("", "conditions: [{name: a}, {name: b}]\n").find("conditions"), std::string::npos);
}

TEST(Calibration, MeanOfNQuantilesOfAConstantAndOfTwoValues) {
  const auto q = mean_of_n_quantiles({3, 3, 3}, 7, 1);
  EXPECT_DOUBLE_EQ(q[0], 3);
  EXPECT_DOUBLE_EQ(q[2], 3);
  // Mean of 7 draws from {2, 4} with equal chance: median 3 +- 1/7 (symmetric), quartiles 2.57-3.43.
  const auto r = mean_of_n_quantiles({2, 4}, 7, 5, 40000);
  EXPECT_NEAR(r[0], 2 + 2.0 * 3 / 7, 1e-9);
  EXPECT_NEAR(r[2], 2 + 2.0 * 4 / 7, 1e-9);
}
