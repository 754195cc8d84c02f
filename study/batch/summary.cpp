#include "batch/summary.hpp"

#include <stdexcept>

#include "ersa/fields_json.hpp"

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

double mean_of(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? NAN : s / static_cast<double>(x.size());
}

// Visits every subset of size k of 0..n-1 (as a sum of the chosen values), stopping when f is false.
template <class F>
void for_each_split(const std::vector<double>& pooled, std::size_t k, F&& f) {
  const std::size_t n = pooled.size();
  std::vector<std::size_t> idx(k);
  for (std::size_t i = 0; i < k; ++i) idx[i] = i;
  for (;;) {
    double sum = 0;
    for (std::size_t i : idx) sum += pooled[i];
    f(sum);
    // next combination in lexicographic order
    std::size_t i = k;
    while (i > 0 && idx[i - 1] == n - k + i - 1) --i;
    if (i == 0) return;
    ++idx[i - 1];
    for (std::size_t j = i; j < k; ++j) idx[j] = idx[j - 1] + 1;
  }
}

double binomial(std::size_t n, std::size_t k) {
  double c = 1;
  for (std::size_t i = 1; i <= k; ++i) c = c * static_cast<double>(n - k + i) / static_cast<double>(i);
  return c;
}

}  // namespace

double permutation_p(const std::vector<double>& a, const std::vector<double>& b, const SummaryOptions& opt, bool* exact,
                     long* splits) {
  if (a.empty() || b.empty()) return NAN;
  std::vector<double> pooled = a;
  pooled.insert(pooled.end(), b.begin(), b.end());
  double total = 0;
  for (double v : pooled) total += v;
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double observed = std::abs(mean_of(a) - mean_of(b));
  const double tol = 1e-9 * std::max(1.0, observed);
  auto stat = [&](double sum_a) { return std::abs(sum_a / na - (total - sum_a) / nb); };
  const double count_splits = binomial(pooled.size(), a.size());
  if (count_splits <= static_cast<double>(opt.permutation_exact_limit)) {
    long hits = 0, all = 0;
    for_each_split(pooled, a.size(), [&](double sum_a) {
      ++all;
      hits += stat(sum_a) >= observed - tol;
    });
    if (exact) *exact = true;
    if (splits) *splits = all;
    return static_cast<double>(hits) / static_cast<double>(all);
  }
  std::mt19937_64 rng(opt.permutation_seed);
  long hits = 0;
  for (int r = 0; r < opt.permutation_resamples; ++r) {
    // Fisher-Yates for the first |a| positions only.
    double sum_a = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t j = i + rng() % (pooled.size() - i);
      std::swap(pooled[i], pooled[j]);
      sum_a += pooled[i];
    }
    hits += stat(sum_a) >= observed - tol;
  }
  if (exact) *exact = false;
  if (splits) *splits = opt.permutation_resamples;
  return static_cast<double>(hits + 1) / static_cast<double>(opt.permutation_resamples + 1);
}

double mann_whitney_p(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n1 = a.size(), n2 = b.size(), n = n1 + n2;
  if (n1 == 0 || n2 == 0) return NAN;
  std::vector<std::pair<double, int>> v;
  for (double x : a) v.push_back({x, 0});
  for (double x : b) v.push_back({x, 1});
  std::sort(v.begin(), v.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
  double r1 = 0, tie_term = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && v[j].first == v[i].first) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mid-rank of positions i+1..j
    const double t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    for (std::size_t k = i; k < j; ++k)
      if (v[k].second == 0) r1 += rank;
    i = j;
  }
  const double N1 = static_cast<double>(n1), N2 = static_cast<double>(n2), N = static_cast<double>(n);
  const double u1 = r1 - N1 * (N1 + 1) / 2, u2 = N1 * N2 - u1;
  const double u = std::max(u1, u2);
  const double mu = N1 * N2 / 2;
  const double s2 = N1 * N2 / 12 * ((N + 1) - tie_term / (N * (N - 1)));
  if (!(s2 > 0)) return 1.0;  // every value tied: no evidence of a difference
  const double z = (u - mu - 0.5) / std::sqrt(s2);
  return std::clamp(std::erfc(z / std::sqrt(2.0)), 0.0, 1.0);  // 2 * (1 - Phi(z))
}

double power_of(const std::vector<double>& a, const std::vector<double>& b, int n, const SummaryOptions& opt) {
  if (a.empty() || b.empty() || n < 1) return NAN;
  std::mt19937_64 rng(opt.power_seed + static_cast<std::uint64_t>(n));
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
  int detected = 0;
  for (int s = 0; s < opt.power_studies; ++s) {
    for (auto& v : x) v = a[rng() % a.size()];
    for (auto& v : y) v = b[rng() % b.size()];
    detected += mann_whitney_p(x, y) < opt.power_alpha;
  }
  return static_cast<double>(detected) / opt.power_studies;
}

nlohmann::json compare_groups(const std::vector<double>& a, const std::vector<double>& b, const SummaryOptions& opt) {
  nlohmann::json j;
  j["n_a"] = a.size();
  j["n_b"] = b.size();
  if (a.empty() || b.empty()) return j;
  const double d = mean_of(a) - mean_of(b);
  j["mean_a"] = mean_of(a);
  j["mean_b"] = mean_of(b);
  j["difference"] = d;
  std::mt19937_64 rng(opt.bootstrap_seed);
  std::vector<double> ds(static_cast<std::size_t>(opt.bootstrap_resamples));
  for (auto& v : ds) {
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sa += a[rng() % a.size()];
    for (std::size_t i = 0; i < b.size(); ++i) sb += b[rng() % b.size()];
    v = sa / static_cast<double>(a.size()) - sb / static_cast<double>(b.size());
  }
  std::sort(ds.begin(), ds.end());
  const double al = (1.0 - opt.confidence) / 2.0;
  j["ci"] = {quantile_sorted(ds, al), quantile_sorted(ds, 1.0 - al)};
  bool exact = false;
  long splits = 0;
  j["p_permutation"] = permutation_p(a, b, opt, &exact, &splits);
  j["permutation"] = exact ? "exact: all " + std::to_string(splits) + " splits of the pooled levels"
                           : "Monte Carlo: " + std::to_string(splits) + " random splits, std::mt19937_64 seed " +
                                 std::to_string(opt.permutation_seed) + ", p = (hits + 1) / (resamples + 1)";
  j["p_mann_whitney"] = mann_whitney_p(a, b);
  nlohmann::json pw = nlohmann::json::array();
  for (int n : opt.power_n) pw.push_back({{"n_per_group", n}, {"power", power_of(a, b, n, opt)}});
  j["power"] = pw;
  return j;
}

double wilcoxon_p(const std::vector<double>& d) {
  std::vector<double> nz;
  for (double x : d)
    if (x != 0.0) nz.push_back(x);
  const std::size_t n = nz.size();
  if (n == 0) return 1.0;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return std::abs(nz[l]) < std::abs(nz[r]); });
  double w_plus = 0, tie_term = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && std::abs(nz[order[j]]) == std::abs(nz[order[i]])) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);
    const double t = static_cast<double>(j - i);
    tie_term += t * t * t - t;
    for (std::size_t k = i; k < j; ++k)
      if (nz[order[k]] > 0) w_plus += rank;
    i = j;
  }
  const double N = static_cast<double>(n);
  const double mean = N * (N + 1) / 4;
  const double var = N * (N + 1) * (2 * N + 1) / 24 - tie_term / 48;
  if (!(var > 0)) return 1.0;
  const double z = (w_plus - mean) / std::sqrt(var);
  return std::clamp(std::erfc(std::abs(z) / std::sqrt(2.0)), 0.0, 1.0);
}

double sign_flip_p(const std::vector<double>& d, const SummaryOptions& opt, bool* exact, long* patterns) {
  if (d.empty()) return NAN;
  std::vector<double> nz;
  for (double x : d)
    if (x != 0.0) nz.push_back(x);
  double observed = 0;
  for (double x : nz) observed += x;
  observed = std::abs(observed);  // |sum| (the zeros' signs change nothing): |mean| times n
  const double tol = 1e-9 * std::max(1.0, observed);
  const std::size_t m = nz.size();
  if (m < 62 && static_cast<double>(1ull << m) <= static_cast<double>(opt.permutation_exact_limit)) {
    long hits = 0;
    const std::uint64_t all = 1ull << m;
    for (std::uint64_t mask = 0; mask < all; ++mask) {
      double s = 0;
      for (std::size_t i = 0; i < m; ++i) s += (mask >> i & 1u) ? -nz[i] : nz[i];
      hits += std::abs(s) >= observed - tol;
    }
    if (exact) *exact = true;
    if (patterns) *patterns = static_cast<long>(all);
    return static_cast<double>(hits) / static_cast<double>(all);
  }
  std::mt19937_64 rng(opt.permutation_seed);
  long hits = 0;
  for (int r = 0; r < opt.permutation_resamples; ++r) {
    double s = 0;
    for (double x : nz) s += (rng() & 1u) ? -x : x;
    hits += std::abs(s) >= observed - tol;
  }
  if (exact) *exact = false;
  if (patterns) *patterns = opt.permutation_resamples;
  return static_cast<double>(hits + 1) / static_cast<double>(opt.permutation_resamples + 1);
}

nlohmann::json compare_paired(const std::vector<double>& a, const std::vector<double>& b, const SummaryOptions& opt) {
  nlohmann::json j;
  const std::size_t n = std::min(a.size(), b.size());
  j["persons"] = n;
  if (n == 0) return j;
  std::vector<double> d(n);
  int higher = 0, lower = 0;
  for (std::size_t i = 0; i < n; ++i) {
    d[i] = a[i] - b[i];
    higher += d[i] > 0, lower += d[i] < 0;
  }
  j["mean_difference"] = mean_of(d);
  j["higher_in_a"] = higher;
  j["lower_in_a"] = lower;
  j["same"] = static_cast<int>(n) - higher - lower;
  std::mt19937_64 rng(opt.bootstrap_seed);
  std::vector<double> ms(static_cast<std::size_t>(opt.bootstrap_resamples));
  for (auto& v : ms) {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += d[rng() % n];
    v = s / static_cast<double>(n);
  }
  std::sort(ms.begin(), ms.end());
  const double al = (1.0 - opt.confidence) / 2.0;
  j["ci"] = {quantile_sorted(ms, al), quantile_sorted(ms, 1.0 - al)};
  bool exact = false;
  long patterns = 0;
  j["p_sign_flip"] = sign_flip_p(d, opt, &exact, &patterns);
  j["sign_flip"] = exact ? (patterns == 1 ? std::string("exact: every difference is 0 (one sign pattern)")
                                          : "exact: all " + std::to_string(patterns) + " sign patterns of the nonzero differences")
                         : "Monte Carlo: " + std::to_string(patterns) + " random sign patterns, std::mt19937_64 seed " +
                               std::to_string(opt.permutation_seed) + ", p = (hits + 1) / (resamples + 1)";
  j["p_wilcoxon"] = wilcoxon_p(d);
  nlohmann::json pw = nlohmann::json::array();
  for (int k : opt.power_n) {
    std::mt19937_64 r(opt.power_seed + static_cast<std::uint64_t>(k));
    std::vector<double> x(static_cast<std::size_t>(k));
    int detected = 0;
    for (int s = 0; s < opt.power_studies; ++s) {
      for (auto& v : x) v = d[r() % n];
      detected += wilcoxon_p(x) < opt.power_alpha;
    }
    pw.push_back({{"participants", k}, {"power", static_cast<double>(detected) / opt.power_studies}});
  }
  j["power"] = pw;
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
  std::map<std::string, int> outcomes, hint_kinds;
  std::vector<double> repairs;
  for (const auto* r : rows) {
    if (r->status != "ok") {
      ++failed;
      continue;
    }
    ++ok;
    if (!r->outcome.empty()) ++outcomes[r->outcome];
    for (const auto& [k, v] : r->hints_by_kind) hint_kinds[k] += v;
    if (r->repairs) repairs.push_back(*r->repairs);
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
  j["correct_programs"] = quality.count("correct") ? quality.at("correct") : 0;
  if (!outcomes.empty()) j["outcomes"] = outcomes;
  if (!hint_kinds.empty()) j["hints_by_kind"] = hint_kinds;
  if (!repairs.empty()) j["repairs"] = describe(repairs, opt);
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

namespace {
nlohmann::json summary_numbers(const std::vector<ParticipantRow>& rows, const std::string& study_name,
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
  // Between-groups designs: per condition, and each pair of conditions (in the study file's order,
  // which is the order of first appearance: participant p is in conditions[(p - 1) % n]).
  std::vector<std::string> order;
  std::map<std::string, std::vector<const ParticipantRow*>> by_condition;
  for (const auto& r : rows) {
    if (r.condition.empty()) continue;
    if (!by_condition.count(r.condition)) order.push_back(r.condition);
    by_condition[r.condition].push_back(&r);
  }
  if (!order.empty()) {
    nlohmann::json conds = nlohmann::json::object();
    for (const auto& c : order) conds[c] = aggregate(by_condition[c], opt);
    j["conditions"] = conds;
    j["condition_order"] = order;
    auto levels = [&](const std::string& c) {
      std::vector<double> v;
      for (const auto* r : by_condition[c])
        if (r->status == "ok" && r->pacu_level) v.push_back(*r->pacu_level);
      return v;
    };
    nlohmann::json cmp = nlohmann::json::array();
    for (std::size_t x = 0; x < order.size(); ++x)
      for (std::size_t y = x + 1; y < order.size(); ++y) {
        nlohmann::json c = compare_groups(levels(order[x]), levels(order[y]), opt);
        c["a"] = order[x];
        c["b"] = order[y];
        if (opt.paired) {
          // One person per (p - 1) / n: the persons who completed with a level in both conditions.
          const std::size_t k = order.size();
          std::map<int, double> in_x, in_y;
          for (const auto* r : by_condition[order[x]])
            if (r->status == "ok" && r->pacu_level) in_x[(r->participant - 1) / static_cast<int>(k)] = *r->pacu_level;
          for (const auto* r : by_condition[order[y]])
            if (r->status == "ok" && r->pacu_level) in_y[(r->participant - 1) / static_cast<int>(k)] = *r->pacu_level;
          std::vector<double> pa, pb;
          for (const auto& [person, level] : in_x)
            if (auto it = in_y.find(person); it != in_y.end()) pa.push_back(level), pb.push_back(it->second);
          c["paired"] = compare_paired(pa, pb, opt);
        }
        cmp.push_back(c);
      }
    j["comparisons"] = cmp;
    j["comparison_method"] =
        "PAC-U-style level of completed participants; difference = mean(a) - mean(b); ci: percentile bootstrap, each "
        "group resampled on its own, " + std::to_string(opt.bootstrap_resamples) + " resamples, std::mt19937_64 seed " +
        std::to_string(opt.bootstrap_seed) + "; p_permutation: two-sided permutation test of |mean(a) - mean(b)| (exact up to " +
        std::to_string(opt.permutation_exact_limit) + " splits); p_mann_whitney: two-sided Mann-Whitney U, normal "
        "approximation with tie and continuity correction; power: " + std::to_string(opt.power_studies) +
        " simulated real studies of n per group drawn with replacement from the simulated groups, detected when the "
        "Mann-Whitney p < " + format_double(opt.power_alpha) + " (std::mt19937_64 seed " + std::to_string(opt.power_seed) + " + n)";
    if (opt.paired)
      j["comparison_method"] = j["comparison_method"].get<std::string>() +
          ". paired (design: paired; participants p with the same (p - 1) / n are one person): the persons who completed "
          "in both conditions; mean_difference = mean of a - b per person; ci: percentile bootstrap over persons; "
          "p_sign_flip: two-sided sign-flip permutation test of |mean difference|; p_wilcoxon: two-sided Wilcoxon "
          "signed-rank, zeros dropped, normal approximation with tie correction, no continuity correction; power: real "
          "within-subject studies of n participants drawn from the persons' differences, detected when the Wilcoxon p < " +
          format_double(opt.power_alpha);
  }
  return j;
}

}  // namespace

nlohmann::json make_summary(const std::vector<ParticipantRow>& rows, const std::string& study_name,
                            const std::string& rubric_label, const SummaryOptions& opt) {
  // Through the declarations (summary_report.hpp): what is written is what they declare.
  const SummaryReport r = summary_from_json(summary_numbers(rows, study_name, rubric_label, opt));
  return nlohmann::json(fields::JsonWriter::write(r));
}

SummaryReport summary_from_json(const nlohmann::json& j) {
  try {
    return fields::JsonReader::read<SummaryReport>(j);
  } catch (const fields::JsonFieldError& e) {
    throw std::runtime_error(std::string("summary.json: ") + e.what());
  }
}

}  // namespace ersa::batch
