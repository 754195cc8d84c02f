#include "batch/calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "batch/runner.hpp"
#include "batch/seeds.hpp"
#include "batch/study_spec.hpp"
#include "config/fields_yaml.hpp"
#include "operator/profile.hpp"

namespace fs = std::filesystem;

namespace ersa::batch {
using config::ConfigError;

namespace {

// The error type names of the profile (teach.json "errors"), from its declarations.
struct NameCollector {
  std::set<std::string> names;
  template <class T>
  void operator()(const char* n, T&, const fields::Meta& = {}) { names.insert(n); }
  template <class F>
  void hook(F&&) {}
};
std::set<std::string> error_type_names() {
  NameCollector v;
  op::ErrorRates e;
  e.describe(v);
  return v.names;
}

const std::set<std::string>& assumption_measures() {
  static const std::set<std::string> m{"teach_time_s", "hints", "undos", "repairs"};
  return m;
}

CalibrationSpec parse(const std::string& path) {
  config::YamlReader r(path);
  CalibrationSpec s;
  r.read(config::parse_yaml(config::read_text_file(path, "calibration"), path), s.file);
  CalibrationFile& f = s.file;
  s.path = path;
  s.dir = fs::absolute(fs::path(path)).parent_path().string();
  if (f.name.empty()) f.name = fs::path(path).stem().string();
  s.study = resolve_path(s.dir, f.study);
  if (auto why = file_problem(s.study); !why.empty()) r.fail(r.mark_of("study"), "study", why);
  if (f.parameters.empty()) r.fail(r.mark_of("parameters"), "parameters", "expected at least one parameter");
  if (f.parameters.size() > 6) r.fail(r.mark_of("parameters"), "parameters", "at most 6 parameters (the design grows as points^d)");
  std::set<std::string> keys;
  for (std::size_t i = 0; i < f.parameters.size(); ++i) {
    auto& p = f.parameters[i];
    const std::string field = "parameters[" + std::to_string(i) + "]";
    if (!keys.insert(p.key).second) r.fail(r.mark_of(field + ".key"), field + ".key", "listed twice: " + p.key);
    if (!(p.range[0] < p.range[1])) r.fail(r.mark_of(field + ".range"), field + ".range", "expected low < high");
    if (!p.initial) p.initial = 0.5 * (p.range[0] + p.range[1]);
    if (*p.initial < p.range[0] || *p.initial > p.range[1])
      r.fail(r.mark_of(field + ".initial"), field + ".initial", "outside range");
    // The key must be a numeric profile field that takes every value of the range.
    for (double v : {p.range[0], p.range[1]})
      if (const std::string err = check_profile_setting(p.key, v); !err.empty())
        r.fail(r.mark_of(field + ".key"), field + ".key", err + " (the range's " + fields::format_plain(v) + ")");
  }
  const auto types = error_type_names();
  if (f.targets.error_ranking) {
    if (f.targets.error_ranking->order.empty()) r.fail(r.mark_of("targets.error_ranking.order"), "targets.error_ranking.order", "expected error types");
    auto& rk = *f.targets.error_ranking;
    std::set<std::string> seen, among;
    for (const auto& t : rk.among)
      if (!types.count(t) || !among.insert(t).second)
        r.fail(r.mark_of("targets.error_ranking.among"), "targets.error_ranking.among", "unknown or repeated error type '" + t + "'");
    if (rk.among.empty()) rk.among.assign(types.begin(), types.end());
    for (const auto& t : rk.order)
      if (!types.count(t) || !seen.insert(t).second || std::find(rk.among.begin(), rk.among.end(), t) == rk.among.end())
        r.fail(r.mark_of("targets.error_ranking.order"), "targets.error_ranking.order", "unknown, repeated or not in among: error type '" + t + "'");
  }
  for (std::size_t i = 0; i < f.assumptions.size(); ++i) {
    const auto& a = f.assumptions[i];
    const std::string field = "assumptions[" + std::to_string(i) + "]";
    if (!assumption_measures().count(a.measure))
      r.fail(r.mark_of(field + ".measure"), field + ".measure", "expected teach_time_s, hints, undos or repairs, got '" + a.measure + "'");
    if (a.range[0] > a.range[1]) r.fail(r.mark_of(field + ".range"), field + ".range", "expected low <= high");
  }
  if (f.output.base_seed == f.design.seed)
    r.fail(r.mark_of("output.base_seed"), "output.base_seed", "must differ from design.seed (running the population is the held-out check)");
  s.population = resolve_path(s.dir, f.output.population);
  if (f.output.name.empty()) f.output.name = fs::path(s.population).stem().string();
  auto st = load_study_file(s.study);
  if (!st) throw ConfigError(path + ": study: " + st.error().message);
  if (!st->conditions.empty()) r.fail(r.mark_of("study"), "study", "the base study has conditions; a calibration fits one population");
  return s;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ---- the design: points in unit coordinates u in [0, 1]^d ---------------------------------------

double radical_inverse(int k, int base) {
  double inv = 1.0 / base, f = inv, x = 0;
  for (; k > 0; k /= base, f *= inv) x += f * (k % base);
  return x;
}
constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13};

using Vec = Eigen::VectorXd;

// Point k of a round around centre c with half-width h: the centre first, then a Halton sequence
// from its second element (the first, 1/2 in base 2, would repeat the centre's first coordinate).
// The box is moved inside the range rather than cut by it, so that no two points pile up on a bound.
// The centre of a box of half-width h around `centre`, moved so that the box lies inside [0, 1]^d.
Vec box_centre(const Vec& centre, double h) {
  Vec c = centre;
  for (int i = 0; i < c.size(); ++i) c[i] = h < 0.5 ? std::clamp(c[i], h, 1 - h) : 0.5;
  return c;
}

Vec design_point(const Vec& centre, double h, int k) {
  const Vec c = box_centre(centre, h);
  Vec u = c;
  if (k == 0) return u;
  for (int i = 0; i < c.size(); ++i) u[i] = std::clamp(c[i] + h * (2 * radical_inverse(k + 1, kPrimes[i]) - 1), 0.0, 1.0);
  return u;
}

struct Evaluated {
  std::string id;  // r1p2, check
  int round = 0;
  Vec u;
  std::vector<double> values;  // in parameter units
  PointStats stats;
};

// A response surface: statistic ≈ φ(u)·β, φ = [1, u, u² (when the points allow)].
struct Surface {
  bool quadratic = false;
  std::map<std::string, Vec> beta;
  Vec features(const Vec& u) const {
    const int d = u.size();
    Vec f(1 + d + (quadratic ? d : 0));
    f[0] = 1;
    for (int i = 0; i < d; ++i) f[1 + i] = u[i];
    if (quadratic)
      for (int i = 0; i < d; ++i) f[1 + d + i] = u[i] * u[i];
    return f;
  }
  double at(const std::string& stat, const Vec& u) const {
    auto it = beta.find(stat);
    const double v = it == beta.end() ? 0.0 : features(u).dot(it->second);
    // Shares and counts cannot leave their ranges, whatever a fitted polynomial says.
    if (stat.size() > 6 && stat.compare(stat.size() - 6, 6, "_share") == 0) return std::clamp(v, 0.0, 1.0);
    if (stat.rfind("errors.", 0) == 0) return std::max(v, 0.0);
    if (stat == "mean_level") return std::clamp(v, 0.0, 5.0);
    return v;
  }
};

std::map<std::string, double> stat_values(const PointStats& s, const std::set<std::string>& types) {
  std::map<std::string, double> m{{"mean_level", s.mean_level}, {"hint_share", s.hint_share}, {"finished_share", s.finished_share}};
  for (const auto& t : types) {
    auto it = s.errors_per_participant.find(t);
    m["errors." + t] = it == s.errors_per_participant.end() ? 0.0 : it->second;
  }
  return m;
}

Surface fit_surface(const std::vector<Evaluated>& pts, int d, const std::set<std::string>& types) {
  Surface s;
  std::vector<const Evaluated*> use;
  for (const auto& p : pts)
    if (p.stats.participants > 0) use.push_back(&p);
  s.quadratic = int(use.size()) >= 2 * d + 2;
  const int nf = 1 + d + (s.quadratic ? d : 0);
  Eigen::MatrixXd A(use.size(), nf);
  std::map<std::string, Vec> rhs;
  for (std::size_t r = 0; r < use.size(); ++r) {
    const double w = std::sqrt(double(use[r]->stats.participants));
    A.row(r) = w * s.features(use[r]->u).transpose();
    for (const auto& [k, v] : stat_values(use[r]->stats, types)) {
      auto& b = rhs[k];
      if (b.size() == 0) b = Vec::Zero(use.size());
      b[r] = w * v;
    }
  }
  // A small ridge keeps the fit defined with fewer distinct points than coefficients.
  const Eigen::MatrixXd AtA = A.transpose() * A + 1e-6 * Eigen::MatrixXd::Identity(nf, nf);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(AtA);
  for (const auto& [k, b] : rhs) s.beta[k] = ldlt.solve(A.transpose() * b);
  return s;
}

struct LossTerms {
  double total = 0;
  std::map<std::string, double> parts;
};

LossTerms loss(const CalibrationFile& f, const std::set<std::string>& types, const Vec& u, const Vec& u0,
               const std::function<double(const std::string&)>& stat) {
  LossTerms L;
  const auto& t = f.targets;
  L.parts["mean_level"] = std::pow((stat("mean_level") - t.mean_level.value) / t.mean_level.tolerance, 2);
  if (t.hint_share) L.parts["hint_share"] = std::pow(std::max(0.0, t.hint_share->min - stat("hint_share")) / 0.05, 2);
  if (t.finished) L.parts["finished"] = std::pow(std::max(0.0, t.finished->min - stat("finished_share")) / 0.05, 2);
  if (t.error_ranking) {
    double r = 0;
    const auto& order = t.error_ranking->order;
    for (std::size_t i = 0; i + 1 < order.size(); ++i)
      r += std::pow(std::max(0.0, stat("errors." + order[i + 1]) - stat("errors." + order[i])) / 0.1, 2);
    for (const auto& x : t.error_ranking->among)
      if (std::find(order.begin(), order.end(), x) == order.end())
        r += std::pow(std::max(0.0, stat("errors." + x) - stat("errors." + order.back())) / 0.1, 2);
    L.parts["error_ranking"] = r;
  }
  L.parts["prior"] = f.design.prior_weight * (u - u0).squaredNorm();
  for (const auto& [k, v] : L.parts) L.total += v;
  return L;
}

// The best point of the surface's loss in the box around c (grid of 21^d, or Halton beyond d = 3).
Vec argmin_in_box(const CalibrationFile& f, const std::set<std::string>& types, const Surface& s, const Vec& c, double h, const Vec& u0) {
  const int d = c.size();
  Vec best = c;
  double best_loss = INFINITY;
  const auto consider = [&](const Vec& u) {
    const double l = loss(f, types, u, u0, [&](const std::string& k) { return s.at(k, u); }).total;
    if (l < best_loss - 1e-12) best_loss = l, best = u;
  };
  if (d <= 3) {
    const int g = 21;
    int total = 1;
    for (int i = 0; i < d; ++i) total *= g;
    const Vec centre = box_centre(c, h);
    for (int idx = 0; idx < total; ++idx) {
      Vec u(d);
      for (int i = 0, rest = idx; i < d; ++i, rest /= g)
        u[i] = std::clamp(centre[i] + h * (2.0 * (rest % g) / (g - 1) - 1), 0.0, 1.0);
      consider(u);
    }
  } else {
    for (int k = 0; k < 4000; ++k) consider(design_point(c, h, k));
  }
  return best;
}

std::vector<double> to_values(const CalibrationFile& f, const Vec& u) {
  std::vector<double> v;
  for (std::size_t i = 0; i < f.parameters.size(); ++i) {
    const auto& r = f.parameters[i].range;
    // Rounded to 4 decimals so that the files read well and points repeat exactly.
    v.push_back(std::round((r[0] + u[i] * (r[1] - r[0])) * 1e4) / 1e4);
  }
  return v;
}

Vec to_unit(const CalibrationFile& f, const std::vector<double>& v) {
  Vec u(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& r = f.parameters[i].range;
    u[i] = (v[i] - r[0]) / (r[1] - r[0]);
  }
  return u;
}

std::map<std::string, Distribution> vary_of(const CalibrationFile& f, const std::vector<double>& values, bool rounded = false) {
  std::map<std::string, Distribution> m;
  for (std::size_t i = 0; i < f.parameters.size(); ++i) {
    const auto& p = f.parameters[i];
    Distribution d;
    d.kind = "uniform";
    // Cut to the range (the profile's own bounds may be tighter than v +- spread).
    d.args = {std::max(p.range[0], values[i] - p.spread), std::min(p.range[1], values[i] + p.spread)};
    // The population file is read by people: no binary tails (0.24999999999999997).
    if (rounded)
      for (double& a : d.args) a = std::round(a * 1e6) / 1e6;
    d.min = p.range[0];
    d.max = p.range[1];
    m[p.key] = d;
  }
  return m;
}

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

nlohmann::json stats_json(const PointStats& s) {
  return {{"participants", s.participants}, {"mean_level", s.mean_level}, {"hint_share", s.hint_share},
          {"finished_share", s.finished_share}, {"errors_per_participant", s.errors_per_participant},
          {"medians", s.medians}, {"levels", s.levels}, {"standard_errors", s.standard_errors}};
}

bool write_text(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream o(tmp, std::ios::binary);
    o << text;
    if (!o) return false;
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  return !ec;
}

}  // namespace

Expected<CalibrationSpec> load_calibration_file(const std::string& path) {
  try {
    return parse(path);
  } catch (const ConfigError& e) {
    return make_error(e.what());
  }
}

PointStats point_stats(const std::vector<ParticipantRow>& rows) {
  PointStats s;
  std::map<std::string, std::vector<double>> med;
  int with_hint = 0, finished = 0;
  std::map<std::string, double> errors;
  for (const auto& r : rows) {
    if (r.status != "ok" || !r.pacu_level) continue;
    ++s.participants;
    s.levels.push_back(*r.pacu_level);
    s.mean_level += *r.pacu_level;
    if (r.hints.value_or(0) > 0) ++with_hint;
    if (r.outcome.empty() || r.outcome == "completed") ++finished;
    for (const auto& [k, n] : r.errors) errors[k] += n;
    if (r.teach_time_s) med["teach_time_s"].push_back(*r.teach_time_s);
    med["hints"].push_back(r.hints.value_or(0));
    med["undos"].push_back(r.undos.value_or(0));
    med["repairs"].push_back(r.repairs.value_or(0));
  }
  if (s.participants == 0) return s;
  const double n = s.participants;
  s.mean_level /= n;
  s.hint_share = double(with_hint) / n;
  s.finished_share = double(finished) / n;
  for (const auto& [k, c] : errors) s.errors_per_participant[k] = c / n;
  for (const auto& [k, v] : med) s.medians[k] = median_of(v);
  // Standard errors: sample sd / sqrt(n) of the per-participant values (a share's is
  // sqrt(p (1 - p) / n)); 0 for a single participant.
  auto se_of = [&](const std::vector<double>& v) {
    if (v.size() < 2) return 0.0;
    double m = 0, ss = 0;
    for (double x : v) m += x;
    m /= v.size();
    for (double x : v) ss += (x - m) * (x - m);
    return std::sqrt(ss / (v.size() - 1) / v.size());
  };
  std::vector<double> lv(s.levels.begin(), s.levels.end());
  s.standard_errors["mean_level"] = se_of(lv);
  s.standard_errors["hint_share"] = std::sqrt(s.hint_share * (1 - s.hint_share) / n);
  s.standard_errors["finished_share"] = std::sqrt(s.finished_share * (1 - s.finished_share) / n);
  for (const auto& [k, total] : errors) {
    std::vector<double> per;
    for (const auto& r : rows) {
      if (r.status != "ok" || !r.pacu_level) continue;
      const auto it = r.errors.find(k);
      per.push_back(it == r.errors.end() ? 0.0 : it->second);
    }
    s.standard_errors["errors." + k] = se_of(per);
  }
  return s;
}

std::array<double, 3> mean_of_n_quantiles(const std::vector<int>& levels, int n, std::uint64_t seed, int draws) {
  if (levels.empty()) return {NAN, NAN, NAN};
  std::vector<double> means(draws);
  std::uint64_t state = seed;
  for (int k = 0; k < draws; ++k) {
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      state = splitmix64(state);
      sum += levels[std::size_t(unit_double(state) * levels.size())];
    }
    means[k] = sum / n;
  }
  std::sort(means.begin(), means.end());
  const auto q = [&](double p) {
    const double x = p * (draws - 1);
    const int i = int(x);
    return means[i] + (x - i) * (means[std::min(i + 1, draws - 1)] - means[i]);
  };
  return {q(0.25), q(0.5), q(0.75)};
}

int run_calibration(const CalibrationOptions& opt) {
  auto spec = load_calibration_file(opt.file);
  if (!spec) {
    std::cerr << "ersa calibrate: " << spec.error().message << "\n";
    return 2;
  }
  CalibrationFile& f = spec->file;
  // Everything goes under --out: the shipped population (output.population) is only named.
  const std::string shipped = spec->population;
  spec->population = opt.population.empty() ? (fs::absolute(opt.out_dir) / fs::path(shipped).filename()).string()
                                            : fs::absolute(opt.population).string();
  auto base = load_study_file(spec->study);
  if (!base) {
    std::cerr << "ersa calibrate: " << base.error().message << "\n";
    return 2;
  }
  const fs::path out = opt.out_dir;
  std::error_code ec;
  fs::create_directories(out / "points", ec);
  if (ec) {
    std::cerr << "ersa calibrate: cannot create " << (out / "points").string() << ": " << ec.message() << "\n";
    return 2;
  }
  write_text(out / "calibration.yaml", "# The calibration as run, every default filled in (ersa calibrate). Format: docs/formats/calibration.md\n" +
                                           config::emit(config::YamlWriter::write(f)));

  const int d = int(f.parameters.size());
  const auto types = error_type_names();
  Vec u0(d);
  for (int i = 0; i < d; ++i) {
    const auto& r = f.parameters[i].range;
    u0[i] = (*f.parameters[i].initial - r[0]) / (r[1] - r[0]);
  }

  std::vector<Evaluated> pts;
  // Runs one point as a study of its own (continues an interrupted one); false: stop with `code`.
  int code = 0;
  const auto evaluate = [&](const std::string& id, int round, const std::vector<double>& values) -> bool {
    for (const auto& p : pts)
      if (p.values == values && p.id != id) {  // the same point again: reuse its people
        Evaluated e = p;
        e.id = id;
        e.round = round;
        pts.push_back(e);
        return true;
      }
    StudyVariant v;
    v.name = f.name + "_" + id;
    v.participants = f.design.participants;
    v.base_seed = f.design.seed;
    v.vary = vary_of(f, values);
    std::ostringstream c;
    c << "Calibration " << f.name << ", point " << id << " (ersa calibrate):";
    for (int i = 0; i < d; ++i) c << " " << f.parameters[i].key << "=" << fields::format_plain(values[i]);
    v.comment = c.str();
    const fs::path study_file = out / "points" / (id + ".study.yaml");
    if (!write_text(study_file, study_variant_yaml(*base, v))) {
      std::cerr << "ersa calibrate: cannot write " << study_file.string() << "\n";
      code = 2;
      return false;
    }
    std::cerr << "ersa calibrate: point " << id << ":" << c.str().substr(c.str().find(':') + 1) << "\n";
    StudyOptions so;
    so.study_file = study_file.string();
    so.out_dir = (out / "points" / id).string();
    so.jobs = opt.jobs;
    so.report = false;
    so.exe = opt.exe;
    so.version = opt.version;
    const int rc = run_study(so);
    if (rc != 0) {
      std::cerr << "ersa calibrate: point " << id << ": the study stopped (exit " << rc << "); rerun the same command to continue\n";
      code = rc;
      return false;
    }
    Evaluated e;
    e.id = id;
    e.round = round;
    e.values = values;
    e.u = to_unit(f, values);
    e.stats = point_stats(read_study_rows(so.out_dir));
    pts.push_back(e);
    return true;
  };

  Vec c = u0;
  double h = 0.5;
  Surface surface;
  std::vector<nlohmann::json> rounds_json;
  for (int r = 1; r <= f.design.rounds; ++r) {
    for (int k = 0; k < f.design.points_per_round; ++k)
      if (!evaluate("r" + std::to_string(r) + "p" + std::to_string(k + 1), r, to_values(f, design_point(c, h, k)))) return code;
    surface = fit_surface(pts, d, types);
    const Vec next = argmin_in_box(f, types, surface, c, h, u0);
    rounds_json.push_back({{"round", r}, {"centre", to_values(f, c)}, {"half_width", h}, {"best", to_values(f, next)},
                           {"quadratic", surface.quadratic}});
    c = next;
    h *= f.design.shrink;
  }
  const std::vector<double> fitted = to_values(f, c);
  const Vec uf = to_unit(f, fitted);
  const auto predicted = [&](const std::string& k) { return surface.at(k, uf); };
  const LossTerms predicted_loss = loss(f, types, uf, u0, predicted);

  const Evaluated* check = nullptr;
  if (f.design.check) {
    if (!evaluate("check", f.design.rounds + 1, fitted)) return code;
    check = &pts.back();
  }

  // ---- outputs: the population file, fit.json, fit_report.md
  std::ostringstream head;
  head << "The population fitted by `ersa calibrate " << fs::relative(fs::absolute(spec->path), fs::absolute(spec->population).parent_path()).string()
       << "` (calibration '" << f.name << "',\n"
       << f.design.rounds << " rounds x " << f.design.points_per_round << " points x " << f.design.participants
       << " participants, seed " << f.design.seed << "). Fitted:\n";
  for (int i = 0; i < d; ++i)
    head << "  " << f.parameters[i].key << " = " << fields::format_plain(fitted[i]) << " (spread +-" << fields::format_plain(f.parameters[i].spread) << ")\n";
  head << "base_seed differs from the calibration's: running this study is a held-out check. Fit report: docs/study.md.";
  StudyVariant pop;
  pop.name = f.output.name;
  pop.participants = f.output.participants;
  pop.base_seed = f.output.base_seed;
  pop.vary = vary_of(f, fitted, true);
  pop.comment = head.str();
  fs::create_directories(fs::path(spec->population).parent_path(), ec);
  if (!write_text(spec->population, study_variant_yaml(*base, pop, fs::path(spec->population).parent_path().string()))) {
    std::cerr << "ersa calibrate: cannot write " << spec->population << "\n";
    return 2;
  }

  nlohmann::json j;
  j["format"] = "ersa-calibration-fit";
  j["version"] = 1;
  j["calibration"] = f.name;
  j["parameters"] = nlohmann::json::array();
  for (int i = 0; i < d; ++i)
    j["parameters"].push_back({{"key", f.parameters[i].key}, {"range", f.parameters[i].range}, {"initial", *f.parameters[i].initial},
                               {"spread", f.parameters[i].spread}, {"fitted", fitted[i]}});
  j["points"] = nlohmann::json::array();
  for (const auto& p : pts) j["points"].push_back({{"id", p.id}, {"round", p.round}, {"values", p.values}, {"stats", stats_json(p.stats)}});
  j["rounds"] = rounds_json;
  nlohmann::json pred;
  for (const auto& k : stat_values(PointStats{}, types)) pred[k.first] = predicted(k.first);
  j["predicted"] = pred;
  j["predicted_loss"] = predicted_loss.parts;
  j["population_file"] = spec->population;
  // The targets, at the check point (measured) or else as predicted.
  const auto measured = [&](const std::string& k) {
    if (!check) return predicted(k);
    const auto m = stat_values(check->stats, types);
    return m.count(k) ? m.at(k) : 0.0;
  };
  // " +- se" of a statistic at the check point (its Monte Carlo error: another sample of as many
  // people may put it that far away); nothing for a prediction.
  const auto se = [&](const std::string& k, int prec) {
    if (!check || !check->stats.standard_errors.count(k)) return std::string();
    return " +- " + fmt(check->stats.standard_errors.at(k), prec);
  };
  const auto se_value = [&](const std::string& k) {
    return check && check->stats.standard_errors.count(k) ? check->stats.standard_errors.at(k) : 0.0;
  };
  struct TargetRow {
    std::string name, wanted, got, source;
    bool met;
  };
  std::vector<TargetRow> rows;
  const auto& t = f.targets;
  std::array<double, 3> q{NAN, NAN, NAN};
  if (check) q = mean_of_n_quantiles(check->stats.levels, t.mean_level.n, f.design.seed ^ 0x6d65616e6f666eull);
  const bool central = check && q[0] <= t.mean_level.value && t.mean_level.value <= q[2];
  rows.push_back({"mean level (mean of " + std::to_string(t.mean_level.n) + " in its central 50 %)", fmt(t.mean_level.value, 2),
                  check ? fmt(measured("mean_level"), 2) + se("mean_level", 2) + " (mean of " + std::to_string(t.mean_level.n) + ": quartiles " + fmt(q[0], 2) + "-" + fmt(q[2], 2) + ")"
                        : fmt(predicted("mean_level"), 2) + " (predicted)",
                  t.mean_level.source, check ? central : std::abs(predicted("mean_level") - t.mean_level.value) <= t.mean_level.tolerance});
  if (t.hint_share)
    rows.push_back({"share with >= 1 hint", ">= " + fmt(t.hint_share->min, 2), fmt(measured("hint_share"), 2) + se("hint_share", 2), t.hint_share->source,
                    measured("hint_share") >= t.hint_share->min});
  if (t.error_ranking) {
    std::string order, got;
    bool ok = true;
    const auto& o = t.error_ranking->order;
    for (std::size_t i = 0; i < o.size(); ++i) {
      order += (i ? " > " : "") + o[i];
      if (i + 1 < o.size() && !(measured("errors." + o[i]) > measured("errors." + o[i + 1]))) ok = false;
    }
    std::vector<std::string> unlisted;
    for (const auto& x : t.error_ranking->among)
      if (std::find(o.begin(), o.end(), x) == o.end()) {
        unlisted.push_back(x);
        if (!(measured("errors." + o.back()) > measured("errors." + x))) ok = false;
      }
    for (std::size_t i = 0; i < unlisted.size(); ++i) order += (i ? ", " : " > {") + unlisted[i] + (i + 1 == unlisted.size() ? "}" : "");
    std::vector<std::pair<double, std::string>> by;
    for (const auto& x : t.error_ranking->among) by.push_back({-measured("errors." + x), x});
    std::sort(by.begin(), by.end());
    for (std::size_t i = 0; i < by.size(); ++i) got += (i ? ", " : "") + by[i].second + " " + fmt(-by[i].first, 2) + se("errors." + by[i].second, 2);
    // Whether the sample ranks them for a reason: the first two orders' difference in units of its
    // standard error (independent-sample bound; the same people make it smaller).
    if (check && o.size() >= 2) {
      const double diff = measured("errors." + o[0]) - measured("errors." + o[1]);
      const double sd = std::hypot(se_value("errors." + o[0]), se_value("errors." + o[1]));
      got += "; " + o[0] + " - " + o[1] + " = " + fmt(diff, 2) + (sd > 0 ? " (" + fmt(diff / sd, 1) + " standard errors)" : "");
    }
    rows.push_back({"error ranking (per participant)", order, got, t.error_ranking->source, ok});
  }
  if (t.finished)
    rows.push_back({"share finished (outcome completed)", ">= " + fmt(t.finished->min, 2), fmt(measured("finished_share"), 2) + se("finished_share", 2), t.finished->source,
                    measured("finished_share") >= t.finished->min});
  j["targets"] = nlohmann::json::array();
  for (const auto& r : rows) j["targets"].push_back({{"target", r.name}, {"wanted", r.wanted}, {"got", r.got}, {"source", r.source}, {"met", r.met}});
  if (check) {
    j["check"] = {{"stats", stats_json(check->stats)}, {"mean_of_n_quartiles", q}, {"n", t.mean_level.n}};
  }
  j["assumptions"] = nlohmann::json::array();
  for (const auto& a : f.assumptions) {
    const double got = check && check->stats.medians.count(a.measure) ? check->stats.medians.at(a.measure) : NAN;
    j["assumptions"].push_back({{"measure", a.measure}, {"range", a.range}, {"source", a.source},
                                {"median", std::isfinite(got) ? nlohmann::json(got) : nlohmann::json()},
                                {"within", std::isfinite(got) && got >= a.range[0] && got <= a.range[1]}});
  }
  write_text(out / "fit.json", j.dump(2) + "\n");

  std::ostringstream md;
  md << "# Calibration " << f.name << ": fit report\n\n"
     << "Base study `" << fs::path(spec->study).filename().string() << "`; " << f.design.rounds << " rounds of " << f.design.points_per_round
     << " points, " << f.design.participants << " simulated participants per point, the same people (seed " << f.design.seed
     << ") at every point; a response surface (" << (surface.quadratic ? "quadratic" : "linear")
     << " in each parameter) fitted to all points, minimised in each round's box. Fitted population: `" << spec->population << "`.\n\n"
     << "## Fitted parameters\n\n| parameter | range | initial | fitted | spread between people | stands for |\n|---|---|---|---|---|---|\n";
  for (int i = 0; i < d; ++i) {
    const auto& p = f.parameters[i];
    md << "| `" << p.key << "` | " << fields::format_plain(p.range[0]) << "-" << fields::format_plain(p.range[1]) << " | "
       << fields::format_plain(*p.initial) << " | **" << fields::format_plain(fitted[i]) << "** | +-" << fields::format_plain(p.spread) << " | " << p.doc << " |\n";
  }
  md << "\n## Targets " << (check ? "at the check point (" + std::to_string(check->stats.participants) + " participants, seed " + std::to_string(f.design.seed) + ")" : "(predicted by the surface)")
     << "\n\n| target | wanted | simulated | met | source |\n|---|---|---|---|---|\n";
  for (const auto& r : rows) md << "| " << r.name << " | " << r.wanted << " | " << r.got << " | " << (r.met ? "yes" : "**no**") << " | " << r.source << " |\n";
  if (!f.assumptions.empty()) {
    md << "\n## The project's assumptions (reported, not fitted)\n\n| measure (median) | assumed | simulated | within | why |\n|---|---|---|---|---|\n";
    for (const auto& a : j["assumptions"])
      md << "| " << a["measure"].get<std::string>() << " | " << fmt(a["range"][0].get<double>(), 0) << "-" << fmt(a["range"][1].get<double>(), 0) << " | "
         << (a["median"].is_null() ? std::string("n/a") : fmt(a["median"].get<double>(), 1)) << " | " << (a["within"].get<bool>() ? "yes" : "no") << " | "
         << a["source"].get<std::string>() << " |\n";
  }
  md << "\n## Points\n\n| point |";
  for (int i = 0; i < d; ++i) md << " " << f.parameters[i].key << " |";
  md << " mean level | >= 1 hint | finished |";
  for (const auto& x : types) md << " " << x << " |";
  md << "\n|---|";
  for (int i = 0; i < d + 3 + int(types.size()); ++i) md << "---|";
  md << "\n";
  for (const auto& p : pts) {
    md << "| " << p.id << " |";
    for (double v : p.values) md << " " << fields::format_plain(v) << " |";
    md << " " << fmt(p.stats.mean_level, 2) << " | " << fmt(p.stats.hint_share, 2) << " | " << fmt(p.stats.finished_share, 2) << " |";
    for (const auto& x : types) md << " " << fmt(p.stats.errors_per_participant.count(x) ? p.stats.errors_per_participant.at(x) : 0.0, 2) << " |";
    md << "\n";
  }
  md << "\nPredicted at the fitted point: mean level " << fmt(predicted("mean_level"), 2) << ", >= 1 hint " << fmt(predicted("hint_share"), 2)
     << ", finished " << fmt(predicted("finished_share"), 2) << " (loss " << fmt(predicted_loss.total, 3) << ").\n";
  write_text(out / "fit_report.md", md.str());

  int met = 0;
  for (const auto& r : rows) met += r.met;
  std::cout << "ersa calibrate: fitted";
  for (int i = 0; i < d; ++i) std::cout << " " << f.parameters[i].key << "=" << fields::format_plain(fitted[i]);
  std::cout << "; " << met << "/" << rows.size() << " targets met" << (check ? " at the check point" : " (predicted)") << "; population "
            << spec->population << "; report " << (out / "fit_report.md").string() << "\n";
  if (fs::absolute(spec->population).lexically_normal() != fs::path(shipped).lexically_normal())
    // Rerunning continues (nothing is run again) and writes the file there, its paths relative to it.
    std::cout << "ersa calibrate: to make it the shipped population, rerun with --population " << shipped << "\n";
  return 0;
}

}  // namespace ersa::batch
