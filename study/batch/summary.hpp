// summary.json of a study: counts, PAC-U-style level mean with spread and a bootstrap confidence
// interval, and per-profile aggregates. A pure function of the rows (sorted by participant), so a
// merged study and an unsharded one give the same bytes.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "batch/participant_row.hpp"

namespace ersa::batch {

struct SummaryOptions {
  int bootstrap_resamples = 10000;
  std::uint64_t bootstrap_seed = 20210701;  // fixed: the same rows always give the same interval
  double confidence = 0.95;
};

// Descriptive statistics of one variable: n, mean, sd (n-1), min, q1, median, q3, max and the
// percentile-bootstrap interval of the mean. Empty input gives {"n": 0}.
nlohmann::json describe(const std::vector<double>& xs, const SummaryOptions& opt);

// Linear-interpolation quantile (type 7, as numpy's default) of sorted data.
double quantile_sorted(const std::vector<double>& sorted, double q);

nlohmann::json make_summary(const std::vector<ParticipantRow>& rows, const std::string& study_name,
                            const std::string& rubric_label, const SummaryOptions& opt = {});

}  // namespace ersa::batch
