// summary.json of a study: counts, PAC-U-style level mean with spread and a bootstrap confidence
// interval, and per-profile aggregates. A pure function of the rows (sorted by participant), so a
// merged study and an unsharded one give the same bytes.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "batch/participant_row.hpp"
#include "batch/summary_report.hpp"

namespace ersa::batch {

struct SummaryOptions {
  int bootstrap_resamples = 10000;
  std::uint64_t bootstrap_seed = 20210701;  // fixed: the same rows always give the same interval
  double confidence = 0.95;
  // Design experiments (conditions): the permutation test of the difference in mean level is exact
  // (every split of the pooled levels) up to this many splits, else Monte Carlo.
  long permutation_exact_limit = 200000;
  int permutation_resamples = 20000;
  std::uint64_t permutation_seed = 20201001;
  // Power: simulated real studies of n per group, drawn with replacement from the simulated groups,
  // each analysed with the two-sided Mann-Whitney U test at alpha.
  std::vector<int> power_n{7, 15, 30, 60};
  int power_studies = 2000;
  double power_alpha = 0.05;
  std::uint64_t power_seed = 20201002;
  // A paired design (study file `design: paired`): participants p with the same (p - 1) / n, n the
  // number of conditions, are one simulated person taught once in each condition; the comparisons
  // then also pair them.
  bool paired = false;
};

// Descriptive statistics of one variable: n, mean, sd (n-1), min, q1, median, q3, max and the
// percentile-bootstrap interval of the mean. Empty input gives {"n": 0}.
nlohmann::json describe(const std::vector<double>& xs, const SummaryOptions& opt);

// Linear-interpolation quantile (type 7, as numpy's default) of sorted data.
double quantile_sorted(const std::vector<double>& sorted, double q);

// Two groups of a design experiment (a, b): n, means, difference mean(a) - mean(b), its
// percentile-bootstrap interval (each group resampled on its own), the two-sided permutation test
// of the difference in means (statistic |mean(a) - mean(b)|; exact or Monte Carlo, see
// SummaryOptions), the two-sided Mann-Whitney U test (normal approximation with tie and continuity
// correction, as scipy.stats.mannwhitneyu(method="asymptotic")) and the power table.
nlohmann::json compare_groups(const std::vector<double>& a, const std::vector<double>& b, const SummaryOptions& opt);

// Two-sided permutation p-value of |mean(a) - mean(b)|; *exact tells which way it was computed.
double permutation_p(const std::vector<double>& a, const std::vector<double>& b, const SummaryOptions& opt,
                     bool* exact = nullptr, long* splits = nullptr);
// Two-sided Mann-Whitney U p-value (asymptotic; 1 when every value is tied).
double mann_whitney_p(const std::vector<double>& a, const std::vector<double>& b);
// Probability that a study with n per group, drawn from these groups, gets p < alpha.
double power_of(const std::vector<double>& a, const std::vector<double>& b, int n, const SummaryOptions& opt);

// Paired design: a[i] and b[i] are one simulated person's levels in the two conditions. The mean
// of the differences a[i] - b[i] with a percentile-bootstrap interval (persons resampled), how many
// are higher, lower, the same; the two-sided sign-flip permutation test of |mean difference|
// (exact over every sign pattern of the nonzero differences up to permutation_exact_limit, else
// Monte Carlo); the two-sided Wilcoxon signed-rank test and the power of a real within-subject
// study of n participants drawn from these persons, analysed with it.
nlohmann::json compare_paired(const std::vector<double>& a, const std::vector<double>& b, const SummaryOptions& opt);
// Two-sided Wilcoxon signed-rank p-value of the differences d: zero differences dropped
// (Wilcoxon's method), mid-ranks for ties, normal approximation with the tie correction and no
// continuity correction, as scipy.stats.wilcoxon(d, zero_method="wilcox", correction=False,
// method="approx"); 1 when every difference is 0.
double wilcoxon_p(const std::vector<double>& d);
// Two-sided sign-flip permutation p-value of |mean(d)|.
double sign_flip_p(const std::vector<double>& d, const SummaryOptions& opt, bool* exact = nullptr, long* patterns = nullptr);

// summary.json, written through the declarations of summary_report.hpp.
nlohmann::json make_summary(const std::vector<ParticipantRow>& rows, const std::string& study_name,
                            const std::string& rubric_label, const SummaryOptions& opt = {});
// Reads summary.json strictly through the same declarations; std::runtime_error names the field.
SummaryReport summary_from_json(const nlohmann::json& j);

}  // namespace ersa::batch
