#include "batch/summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace ersa::batch {

double quantile_sorted(const std::vector<double>& s, double q) {
  if (s.empty()) return NAN;
  const double h = (static_cast<double>(s.size()) - 1.0) * q;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  return s[lo] + (h - static_cast<double>(lo)) * (s[hi] - s[lo]);
}

nlohmann::json describe(const std::vector<double>& xs, const SummaryOptions& opt) {
  nlohmann::json j;
  j["n"] = xs.size();
  if (xs.empty()) return j;
  std::vector<double> s = xs;
  std::sort(s.begin(), s.end());
  double sum = 0;
  for (double x : s) sum += x;
  const double n = static_cast<double>(s.size());
  const double mean = sum / n;
  double ss = 0;
  for (double x : s) ss += (x - mean) * (x - mean);
  j["mean"] = mean;
  j["sd"] = s.size() > 1 ? nlohmann::json(std::sqrt(ss / (n - 1))) : nlohmann::json(nullptr);
  j["min"] = s.front();
  j["q1"] = quantile_sorted(s, 0.25);
  j["median"] = quantile_sorted(s, 0.5);
  j["q3"] = quantile_sorted(s, 0.75);
  j["max"] = s.back();
  // Percentile bootstrap of the mean; indices by modulo of mt19937_64 output, whose sequence the
  // C++ standard fixes, so the interval is the same on every machine.
  std::mt19937_64 rng(opt.bootstrap_seed);
  std::vector<double> means(static_cast<std::size_t>(opt.bootstrap_resamples));
  for (auto& m : means) {
    double acc = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) acc += xs[rng() % xs.size()];
    m = acc / n;
  }
  std::sort(means.begin(), means.end());
  const double a = (1.0 - opt.confidence) / 2.0;
  j["ci"] = {quantile_sorted(means, a), quantile_sorted(means, 1.0 - a)};
  return j;
}

namespace {

nlohmann::json aggregate(const std::vector<const ParticipantRow*>& rows, const SummaryOptions& opt) {
  std::vector<double> level, time, hints, undos, success, errors_total;
  std::map<std::string, double> errors;
  std::map<std::string, int> quality;
  int ok = 0, failed = 0;
  std::vector<int> hist(6, 0);
  std::set<std::string> error_types;
  for (const auto* r : rows)
    for (const auto& [k, v] : r->errors) error_types.insert(k);
  std::map<std::string, std::vector<double>> per_type;
  for (const auto* r : rows) {
    if (r->status != "ok") {
      ++failed;
      continue;
    }
    ++ok;
    if (r->pacu_level) {
      level.push_back(*r->pacu_level);
      if (*r->pacu_level >= 0 && *r->pacu_level <= 5) ++hist[*r->pacu_level];
    }
    if (r->teach_time_s) time.push_back(*r->teach_time_s);
    if (r->hints) hints.push_back(*r->hints);
    if (r->undos) undos.push_back(*r->undos);
    if (r->objects_total && *r->objects_total > 0)
      success.push_back(static_cast<double>(r->objects_correct.value_or(0)) / *r->objects_total);
    ++quality[r->program_quality];
    int tot = 0;
    for (const auto& t : error_types) {
      auto it = r->errors.find(t);
      const int v = it == r->errors.end() ? 0 : it->second;
      per_type[t].push_back(v);
      tot += v;
    }
    errors_total.push_back(tot);
  }
  nlohmann::json j;
  j["participants"] = rows.size();
  j["completed"] = ok;
  j["failed"] = failed;
  j["pacu_level"] = describe(level, opt);
  j["pacu_level_histogram"] = hist;
  j["program_quality"] = quality;
  j["teach_time_s"] = describe(time, opt);
  j["hints"] = describe(hints, opt);
  j["undos"] = describe(undos, opt);
  j["task_success"] = describe(success, opt);
  j["errors_total"] = describe(errors_total, opt);
  nlohmann::json e = nlohmann::json::object();
  for (const auto& [t, xs] : per_type) {
    double sum = 0;
    int with = 0;
    for (double x : xs) sum += x, with += x > 0;
    e[t] = {{"total", sum}, {"mean", xs.empty() ? 0.0 : sum / xs.size()},
            {"participants_with", with}};
  }
  j["errors"] = e;
  return j;
}

}  // namespace

nlohmann::json make_summary(const std::vector<ParticipantRow>& rows, const std::string& study_name,
                            const std::string& rubric_label, const SummaryOptions& opt) {
  std::vector<const ParticipantRow*> all;
  std::map<std::string, std::vector<const ParticipantRow*>> by_profile;
  for (const auto& r : rows) {
    all.push_back(&r);
    by_profile[r.profile].push_back(&r);
  }
  nlohmann::json overall = aggregate(all, opt);
  nlohmann::json j;
  j["format"] = "ersa-study-summary";
  j["version"] = 1;
  j["study"] = study_name;
  j["participants"] = rows.size();
  j["completed"] = overall["completed"];
  j["failed"] = overall["failed"];
  const auto& lv = overall["pacu_level"];
  j["pacu_mean"] = lv.contains("mean") ? lv["mean"] : nlohmann::json(nullptr);
  j["pacu_sd"] = lv.contains("sd") ? lv["sd"] : nlohmann::json(nullptr);
  j["pacu_ci"] = lv.contains("ci") ? lv["ci"] : nlohmann::json(nullptr);
  j["ci_method"] = "percentile bootstrap of the mean, " + std::to_string(opt.bootstrap_resamples) +
                   " resamples, std::mt19937_64 seed " + std::to_string(opt.bootstrap_seed) + ", " +
                   std::to_string(static_cast<int>(std::lround(opt.confidence * 100))) +
                   " %; sd is the sample standard deviation (n-1); quartiles by linear interpolation";
  j["rubric_note"] = rubric_label;
  j["overall"] = overall;
  nlohmann::json per = nlohmann::json::object();
  for (const auto& [name, rs] : by_profile) per[name] = aggregate(rs, opt);
  j["profiles"] = per;
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& r : rows)
    if (r.status != "ok") failed.push_back({{"participant", r.participant}, {"profile", r.profile}, {"reason", r.reason}});
  j["failed_participants"] = failed;
  return j;
}

}  // namespace ersa::batch
