#include "batch/study_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <memory>
#include <utility>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "batch/seeds.hpp"
#include "config/fields_yaml.hpp"
#include "operator/profile.hpp"
#include "study/configuration.hpp"

namespace fs = std::filesystem;

namespace ersa::batch {
using config::ConfigError;

// The study file as written (docs/formats/study.md), declared once: the reader, the writer of
// study.yaml and the fingerprint all go through these declarations.
enum class Assignment { Quota, Random };
constexpr auto enum_table(Assignment) { return std::array{std::pair{Assignment::Quota, "quota"}, std::pair{Assignment::Random, "random"}}; }
enum class TestSeed { Shared, PerParticipant };
constexpr auto enum_table(TestSeed) {
  return std::array{std::pair{TestSeed::Shared, "shared"}, std::pair{TestSeed::PerParticipant, "per_participant"}};
}
enum class Design { Between, Paired };
constexpr auto enum_table(Design) { return std::array{std::pair{Design::Between, "between"}, std::pair{Design::Paired, "paired"}}; }
enum class Perception { WristCamera, GroundTruth };
constexpr auto enum_table(Perception) {
  return std::array{std::pair{Perception::WristCamera, "wrist_camera"}, std::pair{Perception::GroundTruth, "ground_truth"}};
}

struct DistributionFile {
  std::optional<std::vector<double>> uniform, normal, choice;
  std::optional<double> min, max;
  template <class V>
  void describe(V& v) {
    v("uniform", uniform, {.doc = "[low, high]"});
    v("normal", normal, {.doc = "[mean, sd]"});
    v("choice", choice, {.doc = "values drawn with equal probability"});
    v("min", min, {.doc = "clamp after drawing"});
    v("max", max, {.doc = "clamp after drawing"});
  }
};

struct ProfileEntry {
  static constexpr const char* shorthand_field = "name";  // `- expert` is `- {name: expert}`
  std::string name;
  double weight = 1.0;
  std::map<std::string, DistributionFile> vary;
  template <class V>
  void describe(V& v) {
    v("name", name, {.required = true, .doc = "profile name (scenarios/profiles/NAME.yaml) or a .yaml path"});
    v("weight", weight, {.min = 0, .doc = "share of the participants"});
    v("vary", vary, {.doc = "profile keys drawn per participant"});
  }
};

struct PopulationFile {
  Assignment assignment = Assignment::Quota;
  std::string profile_dir;
  std::vector<ProfileEntry> profiles;
  template <class V>
  void describe(V& v) {
    v("assignment", assignment, {.doc = "quota: exact shares in a seeded order; random: drawn per participant"});
    v("profile_dir", profile_dir, {.doc = "where vary finds base profiles (default: the scenario directory's profiles/)"});
    v("profiles", profiles, {.required = true, .doc = "the profiles and their weights"});
  }
};

struct ConditionFile {
  std::string name;
  std::map<std::string, std::string> set;
  std::map<std::string, std::string> profile;
  template <class V>
  void describe(V& v) {
    v("name", name, {.required = true, .doc = "group name (rows' condition column)"});
    v("set", set, {.doc = "run-configuration settings of the group, KEY: VALUE as for --set"});
    v("profile", profile, {.doc = "fixed profile values of the group (dotted keys as in vary; numbers, or words such as loops: demonstrate_twice)"});
  }
};

struct TestFile {
  std::string schedule;
  TestSeed seed = TestSeed::Shared;
  std::optional<Perception> perception;
  std::optional<double> time_limit_s;
  template <class V>
  void describe(V& v) {
    v("schedule", schedule, {.doc = "schedule YAML of the test run (empty: the scenario's arrivals)"});
    v("seed", seed, {.doc = "shared: one test seed for all; per_participant"});
    v("perception", perception, {.doc = "ersa run --perception"});
    v("time_limit_s", time_limit_s, {.unit = "s", .min = 0, .min_open = true, .doc = "ersa run --time-limit"});
  }
};

struct LimitsFile {
  double teach_s = 1800.0, run_s = 900.0;
  template <class V>
  void describe(V& v) {
    v("teach_s", teach_s, {.unit = "s", .min = 0, .min_open = true, .doc = "CPU-time limit of a teach stage (wall-clock guard: 4 times it)"});
    v("run_s", run_s, {.unit = "s", .min = 0, .min_open = true, .doc = "CPU-time limit of a run stage (wall-clock guard: 4 times it)"});
  }
};

struct DebugFile {
  std::vector<int> crash_participants;
  double crash_after_s = 0.0;
  std::vector<int> hang_participants;
  template <class V>
  void describe(V& v) {
    v("crash_participants", crash_participants, {.min = 1, .doc = "their teach process gets SIGSEGV after crash_after_s"});
    v("crash_after_s", crash_after_s, {.unit = "s", .min = 0, .doc = "see crash_participants"});
    v("hang_participants", hang_participants, {.min = 1, .doc = "their teach process is stopped (a hang)"});
  }
};

struct StudyFile {
  int version = 1;
  std::string name;
  std::string scenario;
  int participants = 0;
  std::uint64_t base_seed = 0;
  PopulationFile population;
  std::vector<ConditionFile> conditions;
  std::optional<Design> design;  // unset: between (kept out of study.yaml, so older studies keep their fingerprint)
  TestFile test;
  LimitsFile limits;
  std::string rubric;
  std::optional<bool> keyframes;  // unset: true (kept out of study.yaml, so older studies keep their fingerprint)
  std::optional<DebugFile> debug;
  template <class V>
  void describe(V& v) {
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("name", name, {.doc = "study name (default: the file's stem)"});
    v("scenario", scenario, {.required = true, .doc = "scenario YAML (relative to the study file)"});
    v("participants", participants, {.min = 1, .max = 1000000, .required = true, .doc = "number of participants"});
    v("base_seed", base_seed, {.required = true, .doc = "every participant's seeds derive from it"});
    v("population", population, {.required = true, .doc = "who the participants are"});
    v("conditions", conditions, {.doc = "design experiment: participant p is in conditions[(p - 1) % n]"});
    v("design", design, {.doc = "between (default): every participant another simulated person; paired: participants p with the same (p - 1) / n (n conditions) are one simulated person (same seed, profile draws and test) taught once in each condition, so the difference per person is the conditions' effect alone"});
    v("test", test, {.doc = "the test run of each participant's program"});
    v("limits", limits, {.doc = "CPU-time limits of the stages"});
    v("rubric", rubric, {.doc = "PAC-U-style rubric YAML (default: the built-in one)"});
    v("keyframes", keyframes, {.doc = "true (default): the teach and run stages write their study-camera keyframes; false: none (ersa teach/run --no-keyframes), for studies read only by their rows, which do not depend on them"});
    v("debug", debug, {.doc = "fault injection for tests"});
  }
};

namespace {

// "" when the KEY=VALUE overrides are valid, one by one and together (a mapping of
// system.interface can be wrong only as a whole), of the run configuration, else why not.
std::string check_system_setting(const std::vector<std::string>& assignments) {
  study::RunConfiguration c;
  auto r = study::apply_overrides(c, assignments);
  if (r) return "";
  std::string m = r.error().message;
  if (m.rfind("--set ", 0) == 0) m = m.substr(m.find(": ") + 2);
  return m;
}

Distribution distribution_of(const config::YamlReader& r, const DistributionFile& d, const std::string& field) {
  Distribution out;
  int kinds = 0;
  for (const auto& [kind, args] : {std::pair{"uniform", &d.uniform}, std::pair{"normal", &d.normal}, std::pair{"choice", &d.choice}}) {
    if (!*args) continue;
    ++kinds;
    out.kind = kind;
    out.args = **args;
    const std::string f = field + "." + kind;
    if (out.args.empty()) r.fail(r.mark_of(f), f, "expected a list of numbers");
    if (out.kind != "choice" && out.args.size() != 2) r.fail(r.mark_of(f), f, out.kind == "uniform" ? "expected [low, high]" : "expected [mean, sd]");
    if (out.kind == "uniform" && out.args[0] > out.args[1]) r.fail(r.mark_of(f), f, "low > high");
    if (out.kind == "normal" && out.args[1] < 0) r.fail(r.mark_of(f), f, "sd < 0");
  }
  if (kinds != 1) r.fail(r.mark_of(field), field, "give exactly one of uniform, normal, choice");
  out.min = d.min;
  out.max = d.max;
  return out;
}

StudySpec parse(const std::string& path) {
  config::YamlReader r(path);
  StudyFile f;
  r.read(config::parse_yaml(config::read_text_file(path, "study"), path), f);
  StudySpec s;
  s.as_written = std::make_shared<StudyFile>(f);
  s.file = path;
  s.dir = fs::absolute(fs::path(path)).parent_path().string();
  s.version = f.version;
  s.name = f.name.empty() ? fs::path(path).stem().string() : f.name;
  s.scenario_as_written = f.scenario;
  s.scenario = resolve_path(s.dir, f.scenario);
  if (auto why = file_problem(s.scenario); !why.empty()) r.fail(r.mark_of("scenario"), "scenario", why);
  s.participants = f.participants;
  s.base_seed = f.base_seed;
  s.assignment = fields::enum_name(f.population.assignment);
  if (!f.population.profile_dir.empty()) s.profile_dir = resolve_path(s.dir, f.population.profile_dir);
  if (f.population.profiles.empty()) r.fail(r.mark_of("population.profiles"), "population.profiles", "expected a non-empty list");
  double total = 0;
  for (std::size_t i = 0; i < f.population.profiles.size(); ++i) {
    const auto& e = f.population.profiles[i];
    const std::string field = "population.profiles[" + std::to_string(i) + "]";
    ProfileSpec p;
    p.name = e.name;
    p.weight = e.weight;
    for (const auto& [key, d] : e.vary) {
      const std::string vf = field + ".vary." + key;
      p.vary[key] = distribution_of(r, d, vf);
      // Typed against the profile's declarations, once, here (not per participant).
      if (const std::string err = check_profile_setting(key, p.vary[key].args[0]); !err.empty()) r.fail(r.mark_of(vf), vf, err);
    }
    for (const auto& q : s.profiles)
      if (q.name == p.name) r.fail(r.mark_of(field), field + ".name", "profile listed twice: " + p.name);
    total += p.weight;
    s.profiles.push_back(std::move(p));
  }
  if (!(total > 0)) r.fail(r.mark_of("population.profiles"), "population.profiles", "the weights sum to 0");
  std::set<std::string> names;
  for (std::size_t i = 0; i < f.conditions.size(); ++i) {
    const auto& c = f.conditions[i];
    const std::string field = "conditions[" + std::to_string(i) + "]";
    if (c.name.empty() || !names.insert(c.name).second)
      r.fail(r.mark_of(field + ".name"), field + ".name", "empty or listed twice: '" + c.name + "'");
    ConditionSpec cs;
    cs.name = c.name;
    std::vector<std::string> all;
    for (const auto& [key, value] : c.set) {
      if (const std::string e = check_system_setting({key + "=" + value}); !e.empty())
        r.fail(r.mark_of(field + ".set." + key), field + ".set." + key, e);
      cs.set.emplace_back(key, value);
      all.push_back(key + "=" + value);
    }
    if (const std::string e = check_system_setting(all); !e.empty()) r.fail(r.mark_of(field + ".set"), field + ".set", e);
    for (const auto& [key, value] : c.profile) {
      if (const std::string e = check_profile_setting(key, value); !e.empty())
        r.fail(r.mark_of(field + ".profile." + key), field + ".profile." + key, e);
      cs.profile[key] = value;
    }
    s.conditions.push_back(std::move(cs));
  }
  s.paired = f.design && *f.design == Design::Paired;
  if (s.paired) {
    if (s.conditions.size() < 2) r.fail(r.mark_of("design"), "design", "paired needs at least two conditions");
    else if (f.participants % static_cast<int>(s.conditions.size()) != 0)
      r.fail(r.mark_of("participants"), "participants",
             "a paired design runs every person in each of the " + std::to_string(s.conditions.size()) +
                 " conditions: participants must be a multiple of " + std::to_string(s.conditions.size()) + ", got " +
                 std::to_string(f.participants));
  }
  s.perception = f.test.perception ? fields::enum_name(*f.test.perception) : "";
  s.run_time_limit_s = f.test.time_limit_s;
  if (!f.test.schedule.empty()) {
    s.schedule_as_written = f.test.schedule;
    s.schedule = resolve_path(s.dir, f.test.schedule);
    if (auto why = file_problem(s.schedule); !why.empty()) r.fail(r.mark_of("test.schedule"), "test.schedule", why);
  }
  s.test_seed = fields::enum_name(f.test.seed);
  s.teach_limit_s = f.limits.teach_s;
  s.keyframes = f.keyframes.value_or(true);
  s.run_limit_s = f.limits.run_s;
  if (!f.rubric.empty()) {
    s.rubric_as_written = f.rubric;
    s.rubric = resolve_path(s.dir, f.rubric);
    if (auto why = file_problem(s.rubric); !why.empty()) r.fail(r.mark_of("rubric"), "rubric", why);
  }
  // A between-groups design over several profiles: the quota's order can fall in step with the
  // conditions' (p - 1) % k, so that each condition gets other profiles. Say so when it does.
  // (Paired: every person is in every condition, so nothing can be confounded.)
  if (!s.paired && s.conditions.size() > 1 && s.profiles.size() > 1 && s.assignment == "quota") {
    std::vector<double> weights;
    for (const auto& p : s.profiles) weights.push_back(p.weight);
    const std::size_t k = s.conditions.size(), np = s.profiles.size();
    std::vector<std::vector<int>> count(k, std::vector<int>(np, 0));
    for (int p = 1; p <= s.participants; ++p)
      ++count[std::size_t(p - 1) % k][std::size_t(assign_profile(weights, p, s.base_seed, s.assignment == "quota"))];
    for (std::size_t j = 0; j < np; ++j) {
      int lo = s.participants, hi = 0;
      for (std::size_t c = 0; c < k; ++c) lo = std::min(lo, count[c][j]), hi = std::max(hi, count[c][j]);
      const int group = s.participants / int(k);
      if (hi - lo > std::max(1, group / 10)) {
        std::ostringstream w;
        w << s.file << ": population and conditions: profile '" << s.profiles[j].name << "' has";
        for (std::size_t c = 0; c < k; ++c) w << (c ? ", " : " ") << count[c][j] << " in " << s.conditions[c].name;
        w << " - the profiles are confounded with the conditions (participant p is in conditions[(p - 1) % "
          << k << "]); use one profile with `vary`, or assignment: random";
        s.warnings.push_back(w.str());
      }
    }
  }
  if (f.debug) {
    s.crash_participants = f.debug->crash_participants;
    s.crash_after_s = f.debug->crash_after_s;
    s.hang_participants = f.debug->hang_participants;
    for (const auto* list : {&s.crash_participants, &s.hang_participants})
      for (int p : *list)
        if (p > s.participants) r.fail(r.mark_of("debug"), "debug", "no participant " + std::to_string(p));
  }
  return s;
}

// The study as written, or with every path resolved (study.yaml next to the results).
std::string emit_core(const StudySpec& s, bool resolved) {
  StudyFile f = *s.as_written;
  f.name = s.name;
  if (resolved) {
    f.scenario = s.scenario;
    f.population.profile_dir = s.profile_dir;
    f.test.schedule = s.schedule;
    f.rubric = s.rubric;
  }
  return config::emit(config::YamlWriter::write(f));
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

}  // namespace

Expected<StudySpec> load_study_file(const std::string& path) {
  try {
    return parse(path);
  } catch (const ConfigError& e) {
    return make_error(e.what());
  }
}

std::string study_variant_yaml(const StudySpec& s, const StudyVariant& v, const std::string& relative_to) {
  StudyFile f = *s.as_written;
  const auto place = [&](const std::string& abs) {
    if (abs.empty() || relative_to.empty()) return abs;
    return fs::relative(fs::path(abs), fs::weakly_canonical(fs::absolute(relative_to))).string();
  };
  f.name = v.name;
  f.participants = v.participants;
  f.base_seed = v.base_seed;
  f.scenario = place(s.scenario);
  f.population.profile_dir = place(s.profile_dir);
  f.test.schedule = place(s.schedule);
  f.rubric = place(s.rubric);
  for (auto& e : f.population.profiles)
    for (const auto& [key, d] : v.vary) {
      DistributionFile df;
      if (d.kind == "uniform") df.uniform = d.args;
      else if (d.kind == "normal") df.normal = d.args;
      else df.choice = d.args;
      df.min = d.min;
      df.max = d.max;
      e.vary[key] = df;
    }
  std::string head;
  std::istringstream lines(v.comment);
  for (std::string line; std::getline(lines, line);) head += line.empty() ? "#\n" : "# " + line + "\n";
  return head + config::emit(config::YamlWriter::write(f));
}

std::string resolved_study_yaml(const StudySpec& s) {
  return std::string("# The study as run, every default filled in (ersa study). Format: docs/formats/study.md\n") +
         emit_core(s, true);
}

std::string study_fingerprint(const StudySpec& s) {
  std::string text = emit_core(s, false);
  for (const std::string* f : {&s.scenario, &s.schedule, &s.rubric})
    if (!f->empty()) text += "\n--file--\n" + read_bytes(*f);
  std::uint64_t h = fnv1a64(text);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string resolve_path(const std::string& dir, const std::string& p) {
  fs::path path(p);
  if (path.is_relative()) path = fs::path(dir) / path;
  std::error_code ec;  // e.g. a component longer than NAME_MAX: file_problem() then names it
  fs::path resolved = fs::weakly_canonical(path, ec);
  return ec ? path.lexically_normal().string() : resolved.string();
}

std::string file_problem(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return "";
  if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) return ec.message() + ": " + path;
  return "no such file: " + path;
}

std::string check_profile_setting(const std::string& key, double value) {
  return check_profile_setting(key, fields::format_plain(value));
}

std::string check_profile_setting(const std::string& key, const std::string& scalar) {
  op::Profile p;
  config::YamlReader r("profile");
  try {
    r.read_path(p, key, YAML::Node(scalar));
  } catch (const ConfigError& e) {
    std::string m = e.what();
    if (auto k = m.find(": "); k != std::string::npos) m = m.substr(k + 2);
    return "not a profile setting that takes '" + scalar + "': " + m;
  }
  return "";
}

void print_warnings(const StudySpec& s, std::ostream& err, const std::string& command) {
  for (const auto& w : s.warnings) err << command << ": warning: " << w << "\n";
}

}  // namespace ersa::batch
