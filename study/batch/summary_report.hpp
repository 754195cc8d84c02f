// summary.json's fields, declared once (sim/ersa/fields.hpp): make_summary computes the numbers,
// then writes them through these declarations, so the file is exactly what they say (a field the
// computation adds without declaring it is an error, not a silent drift), and the schema
// docs/schemas/summary.schema.json is generated from them (`ersa config --schema summary`).
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ersa/fields.hpp"

namespace ersa::batch {

struct StatsReport {  // describe(): one variable over participants
  int n = 0;
  std::optional<double> mean, sd, min, q1, median, q3, max;
  std::optional<std::array<double, 2>> ci;
  template <class V>
  void describe(V& v) {
    v("n", n, {.min = 0, .required = true, .doc = "participants with a value"});
    v("mean", mean, {.doc = "mean (absent when n = 0)"});
    v("sd", sd, {.min = 0, .doc = "sample standard deviation (n-1; absent when n < 2)"});
    v("min", min, {.doc = "smallest value"});
    v("q1", q1, {.doc = "first quartile (linear interpolation)"});
    v("median", median, {.doc = "median"});
    v("q3", q3, {.doc = "third quartile"});
    v("max", max, {.doc = "largest value"});
    v("ci", ci, {.doc = "percentile-bootstrap interval of the mean (summary's ci_method)"});
  }
};

struct ErrorTypeReport {
  double total = 0, mean = 0;
  int participants_with = 0;
  template <class V>
  void describe(V& v) {
    v("total", total, {.min = 0, .doc = "errors of this type over the group"});
    v("mean", mean, {.min = 0, .doc = "per completed participant"});
    v("participants_with", participants_with, {.min = 0, .doc = "completed participants who made it at least once"});
  }
};

struct GroupReport {  // a profile, a condition, or everyone
  int participants = 0, completed = 0, failed = 0, correct_programs = 0;
  StatsReport pacu_level;
  std::vector<int> pacu_level_histogram;
  std::map<std::string, int> program_quality;
  std::optional<std::map<std::string, int>> outcomes, hints_by_kind;
  std::optional<StatsReport> repairs;
  StatsReport teach_time_s, hints, undos, task_success, errors_total;
  std::map<std::string, ErrorTypeReport> errors;
  template <class V>
  void describe(V& v) {
    v("participants", participants, {.min = 0, .required = true, .doc = "participants of the group"});
    v("completed", completed, {.min = 0, .doc = "their processes finished (status ok)"});
    v("failed", failed, {.min = 0, .doc = "crashed, hung or unreadable"});
    v("pacu_level", pacu_level, {.doc = "PAC-U-style level (the project's rubric)"});
    v("pacu_level_histogram", pacu_level_histogram, {.min = 0, .doc = "participants at level 0..5"});
    v("program_quality", program_quality, {.min = 0, .doc = "participants per program quality (correct, partial, none)"});
    v("correct_programs", correct_programs, {.min = 0, .doc = "participants whose program was correct"});
    v("outcomes", outcomes, {.min = 0, .doc = "participants per session outcome (teach.json)"});
    v("hints_by_kind", hints_by_kind, {.min = 0, .doc = "hints over the group by what the researcher diagnosed"});
    v("repairs", repairs, {.doc = "repairs after failed test runs"});
    v("teach_time_s", teach_time_s, {.doc = "simulated teaching time, s"});
    v("hints", hints, {.doc = "hints per participant"});
    v("undos", undos, {.doc = "UNDOs per participant"});
    v("task_success", task_success, {.doc = "fraction of test objects handled correctly"});
    v("errors_total", errors_total, {.doc = "teaching errors per participant"});
    v("errors", errors, {.doc = "by error type"});
  }
};

struct PowerReport {
  int n_per_group = 0;
  double power = 0;
  template <class V>
  void describe(V& v) {
    v("n_per_group", n_per_group, {.min = 1, .required = true, .doc = "participants per group of the real study"});
    v("power", power, {.min = 0, .max = 1, .required = true, .doc = "probability that it detects the difference"});
  }
};

struct PairedPowerReport {
  int participants = 0;
  double power = 0;
  template <class V>
  void describe(V& v) {
    v("participants", participants, {.min = 1, .required = true, .doc = "participants of the real within-subject study (each in both conditions)"});
    v("power", power, {.min = 0, .max = 1, .required = true, .doc = "probability that it detects the difference (Wilcoxon p < alpha)"});
  }
};

struct PairedReport {  // design: paired
  int persons = 0;
  std::optional<double> mean_difference, p_sign_flip, p_wilcoxon;
  std::optional<int> higher_in_a, lower_in_a, same;
  std::optional<std::array<double, 2>> ci;
  std::optional<std::string> sign_flip;
  std::optional<std::vector<PairedPowerReport>> power;
  template <class V>
  void describe(V& v) {
    v("persons", persons, {.min = 0, .required = true, .doc = "simulated persons with a level in both conditions"});
    v("mean_difference", mean_difference, {.doc = "mean over persons of level(a) - level(b)"});
    v("ci", ci, {.doc = "bootstrap interval of the mean difference, persons resampled"});
    v("higher_in_a", higher_in_a, {.min = 0, .doc = "persons with a higher level in a"});
    v("lower_in_a", lower_in_a, {.min = 0, .doc = "persons with a lower level in a"});
    v("same", same, {.min = 0, .doc = "persons with the same level in both"});
    v("p_sign_flip", p_sign_flip, {.min = 0, .max = 1, .doc = "two-sided sign-flip permutation test of |mean difference|"});
    v("sign_flip", sign_flip, {.doc = "exact or Monte Carlo, and how many sign patterns"});
    v("p_wilcoxon", p_wilcoxon, {.min = 0, .max = 1, .doc = "two-sided Wilcoxon signed-rank test (asymptotic)"});
    v("power", power, {.doc = "power of a real within-subject study of n participants"});
  }
};

struct ComparisonReport {  // two conditions
  std::string a, b;
  int n_a = 0, n_b = 0;
  std::optional<double> mean_a, mean_b, difference, p_permutation, p_mann_whitney;
  std::optional<std::array<double, 2>> ci;
  std::optional<std::string> permutation;
  std::optional<std::vector<PowerReport>> power;
  std::optional<PairedReport> paired;
  template <class V>
  void describe(V& v) {
    v("a", a, {.required = true, .doc = "first condition"});
    v("b", b, {.required = true, .doc = "second condition"});
    v("n_a", n_a, {.min = 0, .doc = "completed participants with a level in a"});
    v("n_b", n_b, {.min = 0, .doc = "in b"});
    v("mean_a", mean_a, {.doc = "mean level in a"});
    v("mean_b", mean_b, {.doc = "mean level in b"});
    v("difference", difference, {.doc = "mean(a) - mean(b)"});
    v("ci", ci, {.doc = "bootstrap interval of the difference (comparison_method)"});
    v("p_permutation", p_permutation, {.min = 0, .max = 1, .doc = "two-sided permutation test of |mean(a) - mean(b)|"});
    v("permutation", permutation, {.doc = "exact or Monte Carlo, and how many splits"});
    v("p_mann_whitney", p_mann_whitney, {.min = 0, .max = 1, .doc = "two-sided Mann-Whitney U (asymptotic)"});
    v("power", power, {.doc = "power of a real study of n per group"});
    v("paired", paired, {.doc = "design: paired: the same simulated persons in both conditions"});
  }
};

struct FailedParticipantReport {
  int participant = 0;
  std::string profile, reason;
  template <class V>
  void describe(V& v) {
    v("participant", participant, {.min = 1, .required = true});
    v("profile", profile);
    v("reason", reason, {.doc = "why it failed"});
  }
};

struct SummaryReport {
  std::string format = "ersa-study-summary";
  int version = 1;
  std::string study;
  int participants = 0, completed = 0, failed = 0;
  std::optional<double> pacu_mean, pacu_sd;
  std::optional<std::array<double, 2>> pacu_ci;
  std::string ci_method, rubric_note;
  GroupReport overall;
  std::map<std::string, GroupReport> profiles;
  std::vector<FailedParticipantReport> failed_participants;
  std::optional<std::map<std::string, GroupReport>> conditions;
  std::optional<std::vector<std::string>> condition_order;
  std::optional<std::vector<ComparisonReport>> comparisons;
  std::optional<std::string> comparison_method;
  template <class V>
  void describe(V& v) {
    v("format", format, {.required = true, .doc = "always ersa-study-summary"});
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("study", study, {.doc = "the study's name"});
    v("participants", participants, {.min = 0, .required = true, .doc = "rows"});
    v("completed", completed, {.min = 0, .doc = "participants whose processes finished"});
    v("failed", failed, {.min = 0, .doc = "participants that crashed, hung or were unreadable"});
    v("pacu_mean", pacu_mean, {.doc = "mean PAC-U-style level of the completed participants"});
    v("pacu_sd", pacu_sd, {.doc = "its sample standard deviation"});
    v("pacu_ci", pacu_ci, {.doc = "bootstrap interval of the mean"});
    v("ci_method", ci_method, {.doc = "how the intervals were computed"});
    v("rubric_note", rubric_note, {.doc = "the rubric's label (the project's own)"});
    v("overall", overall, {.doc = "every participant"});
    v("profiles", profiles, {.doc = "per profile"});
    v("failed_participants", failed_participants, {.doc = "who failed and why"});
    v("conditions", conditions, {.doc = "between-groups designs: per condition"});
    v("condition_order", condition_order, {.doc = "the conditions in the study file's order"});
    v("comparisons", comparisons, {.doc = "each pair of conditions"});
    v("comparison_method", comparison_method, {.doc = "how the comparisons were computed"});
  }
};

}  // namespace ersa::batch
