// `ersa calibrate`: fits a participant population to targets from a real study (the paper's
// seven participants) by running real simulated studies at design points and fitting a response
// surface. Format of the calibration file: docs/formats/calibration.md; method: docs/study.md.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "batch/participant_row.hpp"
#include "ersa/expected.hpp"

namespace ersa::batch {

// ---- the calibration file (declared once; read, written and documented from the declarations)

struct CalibrationParameter {
  std::string key;                 // a numeric profile key, dotted as in a study's `vary`
  std::array<double, 2> range{0, 1};
  std::optional<double> initial;   // the prior's centre (default: the middle of range)
  double spread = 0.0;             // between people: each participant draws uniform from [v - spread, v + spread] cut to range
  std::string doc;
  template <class V>
  void describe(V& v) {
    v("key", key, {.required = true, .doc = "profile key (dotted, as in a study's vary), e.g. recovery.ask_probability"});
    v("range", range, {.required = true, .doc = "[low, high] the fit may choose from"});
    v("initial", initial, {.doc = "centre of the prior (default: middle of range); round 1 covers the whole range"});
    v("spread", spread, {.min = 0, .doc = "between-person spread: a participant's value is uniform in [v - spread, v + spread] cut to range"});
    v("doc", doc, {.doc = "what the parameter stands for (the fit report)"});
  }
};

struct MeanLevelTarget {
  double value = 2.43;      // the real study's mean PAC-U level
  int n = 7;                // of this many participants
  double tolerance = 0.2;   // the loss's scale: a miss of one tolerance costs 1
  std::string source;
  template <class V>
  void describe(V& v) {
    v("value", value, {.min = 0, .max = 5, .doc = "the real study's mean PAC-U-style level"});
    v("n", n, {.min = 1, .max = 10000, .doc = "its number of participants (the mean-of-n distribution is reported)"});
    v("tolerance", tolerance, {.min = 0, .min_open = true, .max = 5, .doc = "scale of the loss: a miss of one tolerance costs 1"});
    v("source", source, {.doc = "where the target comes from (labelled in the report)"});
  }
};

struct ShareTarget {
  double min = 0.5;         // share of participants with at least one hint
  std::string source;
  template <class V>
  void describe(V& v) {
    v("min", min, {.min = 0, .max = 1, .doc = "least share of participants"});
    v("source", source, {.doc = "where the target comes from"});
  }
};

struct RankingTarget {
  std::vector<std::string> order;  // error types, most frequent first; the last is above every other type of `among`
  std::vector<std::string> among;  // the types compared (empty: every error type)
  std::string source;
  template <class V>
  void describe(V& v) {
    v("order", order, {.required = true, .doc = "error types, most frequent first (teach.json errors); the last listed is more frequent than every other type of among"});
    v("among", among, {.doc = "the error types compared (default: all; e.g. leave out botched_gesture, an interaction slip rather than a programming error)"});
    v("source", source, {.doc = "where the target comes from"});
  }
};

struct Targets {
  MeanLevelTarget mean_level;
  std::optional<ShareTarget> hint_share;
  std::optional<RankingTarget> error_ranking;
  std::optional<ShareTarget> finished;
  template <class V>
  void describe(V& v) {
    v("mean_level", mean_level, {.required = true, .doc = "mean PAC-U-style level"});
    v("hint_share", hint_share, {.doc = "participants who asked for at least one hint"});
    v("error_ranking", error_ranking, {.doc = "order of the error types by how often they were made"});
    v("finished", finished, {.doc = "participants whose session completed (outcome completed, not gave_up or time_limit)"});
  }
};

// A measure the project assumes (not the paper): reported beside the fit, never fitted.
struct Assumption {
  std::string measure;               // teach_time_s | hints | undos | repairs
  std::array<double, 2> range{0, 0};
  std::string source;
  template <class V>
  void describe(V& v) {
    v("measure", measure, {.required = true, .doc = "per-participant measure: teach_time_s, hints, undos or repairs (its median is compared)"});
    v("range", range, {.required = true, .doc = "[low, high] the project assumes for its median"});
    v("source", source, {.doc = "why (labelled as the project's assumption in the report)"});
  }
};

struct CalibrationDesign {
  int rounds = 2;
  int points_per_round = 5;
  int participants = 12;      // per point
  std::uint64_t seed = 1;     // base seed of every point: the same people at every point (common random numbers)
  double shrink = 0.5;        // each round's box is this fraction of the last one's
  double prior_weight = 0.05; // pulls the choice toward `initial` where the targets leave it free
  bool check = true;          // evaluate the fitted point once more (the fit report's "check")
  template <class V>
  void describe(V& v) {
    v("rounds", rounds, {.min = 1, .max = 20, .doc = "rounds of design points"});
    v("points_per_round", points_per_round, {.min = 1, .max = 200, .doc = "points evaluated per round (the first is the round's centre)"});
    v("participants", participants, {.min = 1, .max = 100000, .doc = "simulated participants per point"});
    v("seed", seed, {.doc = "base seed of every point's study (common random numbers across points)"});
    v("shrink", shrink, {.min = 0.05, .max = 1, .doc = "a round's box, as a fraction of the previous round's"});
    v("prior_weight", prior_weight, {.min = 0, .max = 100, .doc = "weight of the squared distance (in range units) from the initial values"});
    v("check", check, {.doc = "evaluate the fitted parameters as a last point"});
  }
};

struct CalibrationOutput {
  std::string population;     // the fitted population, a study file (relative to the calibration file)
  std::string name;
  int participants = 200;
  std::uint64_t base_seed = 2;  // must differ from design.seed: the population file is a held-out check
  template <class V>
  void describe(V& v) {
    v("population", population, {.required = true, .doc = "the population file this fit is for (relative to this file): the fit is written to OUT/ under its file name (--population: elsewhere); replacing this file is a separate, deliberate step"});
    v("name", name, {.doc = "its study name (default: the file's stem)"});
    v("participants", participants, {.min = 1, .max = 1000000, .doc = "its participants"});
    v("base_seed", base_seed, {.doc = "its base seed; different from design.seed, so running it is a held-out check"});
  }
};

struct CalibrationFile {
  int version = 1;
  std::string name;
  std::string study;    // the base study: scenario, rubric, limits, population (its profiles get the parameters)
  std::vector<CalibrationParameter> parameters;
  CalibrationDesign design;
  Targets targets;
  std::vector<Assumption> assumptions;
  CalibrationOutput output;
  template <class V>
  void describe(V& v) {
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("name", name, {.doc = "calibration name (default: the file's stem)"});
    v("study", study, {.required = true, .doc = "base study file (relative to this file); every profile of its population gets the parameters as vary entries"});
    v("parameters", parameters, {.required = true, .doc = "free parameters of the population"});
    v("design", design, {.doc = "how many points, participants, rounds"});
    v("targets", targets, {.required = true, .doc = "what the population must reproduce"});
    v("assumptions", assumptions, {.doc = "the project's assumptions, reported beside the fit, not fitted"});
    v("output", output, {.required = true, .doc = "the fitted population file"});
  }
};

struct CalibrationSpec {
  CalibrationFile file;       // as read (defaults filled)
  std::string path;           // the calibration file as given
  std::string dir;            // its directory (absolute)
  std::string study;          // base study, absolute
  std::string population;     // output.population, absolute: the file this fit would replace
};

// Loads and checks a calibration file; errors name file:line:column and the field.
Expected<CalibrationSpec> load_calibration_file(const std::string& path);

// ---- what one design point gave ----------------------------------------------------------------

struct PointStats {
  int participants = 0;          // rows with a level
  double mean_level = 0;
  double hint_share = 0;         // rows with >= 1 hint
  double finished_share = 0;     // outcome completed (or empty: an older teach.json) and status ok
  std::map<std::string, double> errors_per_participant;
  std::map<std::string, double> medians;  // teach_time_s, hints, undos, repairs
  std::vector<int> levels;
  // Monte Carlo standard error of each statistic over the point's participants (mean_level,
  // hint_share, finished_share, errors.TYPE): how far another sample of as many people may put it.
  std::map<std::string, double> standard_errors;
};
PointStats point_stats(const std::vector<ParticipantRow>& rows);

// Quantiles (25, 50, 75 %) of the mean of n levels drawn with replacement (seeded bootstrap).
std::array<double, 3> mean_of_n_quantiles(const std::vector<int>& levels, int n, std::uint64_t seed, int draws = 20000);

// ---- the command -------------------------------------------------------------------------------

struct CalibrationOptions {
  std::string file;
  std::string out_dir;
  // Where the fitted population is written. Empty: OUT/<output.population's file name>; the
  // calibration never writes outside --out unless told so here (the shipped file is replaced
  // deliberately: the same command again with --population naming it, which runs nothing).
  std::string population;
  int jobs = 1;
  std::string exe;
  std::string version;
};

// Exit code: 0 fitted (the report says which targets the check met), 2 bad input, 130 interrupted.
int run_calibration(const CalibrationOptions& opt);

}  // namespace ersa::batch
