#include "batch/study_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "batch/seeds.hpp"

namespace fs = std::filesystem;

namespace ersa::batch {
namespace {

struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& msg) const {
    fail_at(n.Mark(), field, msg);
  }
  [[noreturn]] void fail_at(const YAML::Mark& m, const std::string& field, const std::string& msg) const {
    std::ostringstream os;
    os << file_;
    if (!m.is_null()) os << ":" << m.line + 1 << ":" << m.column + 1;
    os << ": " << (field.empty() ? "" : field + ": ") << msg;
    throw LoadError(os.str());
  }
  void expect_keys(const YAML::Node& n, const std::string& path, const std::set<std::string>& keys) const {
    if (!n.IsMap()) fail(n, path.empty() ? "(top level)" : path, "expected a map");
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (!keys.count(k)) fail(it->first, path.empty() ? k : path + "." + k, "unknown key");
    }
  }
  template <class T>
  T scalar(const YAML::Node& n, const std::string& field, const char* what) const {
    if (!n.IsScalar()) fail(n, field, std::string("expected ") + what);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, field, std::string("expected ") + what + ", got '" + n.Scalar() + "'");
    }
  }
  double number(const YAML::Node& n, const std::string& field) const {
    double v = scalar<double>(n, field, "a number");
    if (!std::isfinite(v)) fail(n, field, "expected a finite number");
    return v;
  }
  std::vector<int> int_list(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence()) fail(n, field, "expected a list of participant numbers");
    std::vector<int> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(scalar<int>(n[i], field, "an integer"));
    return out;
  }

 private:
  std::string file_;
};

std::string resolve(const std::string& dir, const std::string& p) {
  fs::path path(p);
  if (path.is_relative()) path = fs::path(dir) / path;
  return fs::weakly_canonical(path).string();
}

Distribution read_distribution(const Reader& r, const YAML::Node& n, const std::string& field) {
  r.expect_keys(n, field, {"uniform", "normal", "choice", "min", "max"});
  Distribution d;
  int kinds = 0;
  for (const char* k : {"uniform", "normal", "choice"}) {
    if (!n[k]) continue;
    ++kinds;
    d.kind = k;
    const YAML::Node a = n[k];
    if (!a.IsSequence() || a.size() == 0) r.fail(a, field + "." + k, "expected a list of numbers");
    for (std::size_t i = 0; i < a.size(); ++i) d.args.push_back(r.number(a[i], field + "." + k));
    if (d.kind != "choice" && d.args.size() != 2)
      r.fail(a, field + "." + k, d.kind == "uniform" ? "expected [low, high]" : "expected [mean, sd]");
    if (d.kind == "uniform" && d.args[0] > d.args[1]) r.fail(a, field + "." + k, "low > high");
    if (d.kind == "normal" && d.args[1] < 0) r.fail(a, field + "." + k, "sd < 0");
  }
  if (kinds != 1) r.fail(n, field, "give exactly one of uniform, normal, choice");
  if (n["min"]) d.min = r.number(n["min"], field + ".min");
  if (n["max"]) d.max = r.number(n["max"], field + ".max");
  return d;
}

StudySpec parse(const std::string& path) {
  Reader r(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw LoadError(path + ": cannot read the study file");
  } catch (const YAML::ParserException& e) {
    std::ostringstream os;
    os << path << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": " << e.msg;
    throw LoadError(os.str());
  }
  if (!root || root.IsNull()) throw LoadError(path + ": empty study file");
  r.expect_keys(root, "", {"version", "name", "scenario", "participants", "base_seed", "population", "test",
                           "limits", "rubric", "debug"});
  StudySpec s;
  s.file = path;
  s.dir = fs::absolute(fs::path(path)).parent_path().string();

  auto need = [&](const char* key) {
    if (!root[key]) r.fail(root, key, "missing (required)");
    return root[key];
  };
  s.version = r.scalar<int>(need("version"), "version", "an integer");
  if (s.version != 1) r.fail(root["version"], "version", "unsupported version (this ersa reads version 1)");
  s.name = root["name"] ? r.scalar<std::string>(root["name"], "name", "a string")
                        : fs::path(path).stem().string();
  s.scenario_as_written = r.scalar<std::string>(need("scenario"), "scenario", "a file path");
  s.scenario = resolve(s.dir, s.scenario_as_written);
  if (!fs::is_regular_file(s.scenario)) r.fail(root["scenario"], "scenario", "no such file: " + s.scenario);
  s.participants = r.scalar<int>(need("participants"), "participants", "an integer");
  if (s.participants < 1 || s.participants > 1000000)
    r.fail(root["participants"], "participants", "expected 1 ... 1000000");
  s.base_seed = r.scalar<std::uint64_t>(need("base_seed"), "base_seed", "a non-negative integer");

  const YAML::Node pop = need("population");
  r.expect_keys(pop, "population", {"assignment", "profiles", "profile_dir"});
  if (pop["assignment"]) {
    s.assignment = r.scalar<std::string>(pop["assignment"], "population.assignment", "quota or random");
    if (s.assignment != "quota" && s.assignment != "random")
      r.fail(pop["assignment"], "population.assignment", "expected quota or random");
  }
  if (pop["profile_dir"])
    s.profile_dir = resolve(s.dir, r.scalar<std::string>(pop["profile_dir"], "population.profile_dir", "a path"));
  const YAML::Node profs = pop["profiles"];
  if (!profs) r.fail(pop, "population.profiles", "missing (required)");
  if (!profs.IsSequence() || profs.size() == 0) r.fail(profs, "population.profiles", "expected a non-empty list");
  double total = 0;
  for (std::size_t i = 0; i < profs.size(); ++i) {
    const std::string f = "population.profiles[" + std::to_string(i) + "]";
    ProfileSpec p;
    const YAML::Node n = profs[i];
    if (n.IsScalar()) {
      p.name = n.Scalar();
    } else {
      r.expect_keys(n, f, {"name", "weight", "vary"});
      if (!n["name"]) r.fail(n, f + ".name", "missing (required)");
      p.name = r.scalar<std::string>(n["name"], f + ".name", "a profile name");
      if (n["weight"]) p.weight = r.number(n["weight"], f + ".weight");
      if (p.weight < 0) r.fail(n["weight"], f + ".weight", "must be >= 0");
      if (n["vary"]) {
        const YAML::Node v = n["vary"];
        if (!v.IsMap()) r.fail(v, f + ".vary", "expected a map of profile keys to distributions");
        for (auto it = v.begin(); it != v.end(); ++it)
          p.vary[it->first.Scalar()] = read_distribution(r, it->second, f + ".vary." + it->first.Scalar());
      }
    }
    for (const auto& q : s.profiles)
      if (q.name == p.name) r.fail(n, f + ".name", "profile listed twice: " + p.name);
    total += p.weight;
    s.profiles.push_back(std::move(p));
  }
  if (!(total > 0)) r.fail(profs, "population.profiles", "the weights sum to 0");

  if (const YAML::Node t = root["test"]) {
    r.expect_keys(t, "test", {"schedule", "seed", "perception", "time_limit_s"});
    if (t["perception"]) {
      s.perception = r.scalar<std::string>(t["perception"], "test.perception", "wrist_camera or ground_truth");
      if (s.perception != "wrist_camera" && s.perception != "ground_truth")
        r.fail(t["perception"], "test.perception", "expected wrist_camera or ground_truth");
    }
    if (t["time_limit_s"]) {
      s.run_time_limit_s = r.number(t["time_limit_s"], "test.time_limit_s");
      if (*s.run_time_limit_s <= 0) r.fail(t["time_limit_s"], "test.time_limit_s", "must be > 0");
    }
    if (t["schedule"]) {
      s.schedule_as_written = r.scalar<std::string>(t["schedule"], "test.schedule", "a file path");
      s.schedule = resolve(s.dir, s.schedule_as_written);
      if (!fs::is_regular_file(s.schedule)) r.fail(t["schedule"], "test.schedule", "no such file: " + s.schedule);
    }
    if (t["seed"]) {
      s.test_seed = r.scalar<std::string>(t["seed"], "test.seed", "shared or per_participant");
      if (s.test_seed != "shared" && s.test_seed != "per_participant")
        r.fail(t["seed"], "test.seed", "expected shared or per_participant");
    }
  }
  if (const YAML::Node l = root["limits"]) {
    r.expect_keys(l, "limits", {"teach_s", "run_s"});
    if (l["teach_s"]) s.teach_limit_s = r.number(l["teach_s"], "limits.teach_s");
    if (l["run_s"]) s.run_limit_s = r.number(l["run_s"], "limits.run_s");
    if (s.teach_limit_s <= 0) r.fail(l["teach_s"], "limits.teach_s", "must be > 0");
    if (s.run_limit_s <= 0) r.fail(l["run_s"], "limits.run_s", "must be > 0");
  }
  if (root["rubric"]) {
    s.rubric_as_written = r.scalar<std::string>(root["rubric"], "rubric", "a file path");
    s.rubric = resolve(s.dir, s.rubric_as_written);
    if (!fs::is_regular_file(s.rubric)) r.fail(root["rubric"], "rubric", "no such file: " + s.rubric);
  }
  if (const YAML::Node d = root["debug"]) {
    r.expect_keys(d, "debug", {"crash_participants", "crash_after_s", "hang_participants"});
    if (d["crash_participants"]) s.crash_participants = r.int_list(d["crash_participants"], "debug.crash_participants");
    if (d["crash_after_s"]) s.crash_after_s = r.number(d["crash_after_s"], "debug.crash_after_s");
    if (d["hang_participants"]) s.hang_participants = r.int_list(d["hang_participants"], "debug.hang_participants");
    for (int p : s.crash_participants)
      if (p < 1 || p > s.participants) r.fail(d["crash_participants"], "debug.crash_participants", "no participant " + std::to_string(p));
    for (int p : s.hang_participants)
      if (p < 1 || p > s.participants) r.fail(d["hang_participants"], "debug.hang_participants", "no participant " + std::to_string(p));
  }
  return s;
}

void emit_core(YAML::Emitter& e, const StudySpec& s, bool resolved) {
  e << YAML::BeginMap;
  e << YAML::Key << "version" << YAML::Value << s.version;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "scenario" << YAML::Value << (resolved ? s.scenario : s.scenario_as_written);
  e << YAML::Key << "participants" << YAML::Value << s.participants;
  e << YAML::Key << "base_seed" << YAML::Value << s.base_seed;
  e << YAML::Key << "population" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "assignment" << YAML::Value << s.assignment;
  if (!s.profile_dir.empty() && resolved) e << YAML::Key << "profile_dir" << YAML::Value << s.profile_dir;
  e << YAML::Key << "profiles" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.profiles) {
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.name << YAML::Key << "weight" << YAML::Value
      << p.weight;
    if (!p.vary.empty()) {
      e << YAML::Key << "vary" << YAML::Value << YAML::BeginMap;
      for (const auto& [k, d] : p.vary) {
        e << YAML::Key << k << YAML::Value << YAML::BeginMap << YAML::Key << d.kind << YAML::Value << YAML::Flow
          << d.args;
        if (d.min) e << YAML::Key << "min" << YAML::Value << *d.min;
        if (d.max) e << YAML::Key << "max" << YAML::Value << *d.max;
        e << YAML::EndMap;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  e << YAML::Key << "test" << YAML::Value << YAML::BeginMap;
  if (!s.schedule.empty())
    e << YAML::Key << "schedule" << YAML::Value << (resolved ? s.schedule : s.schedule_as_written);
  e << YAML::Key << "seed" << YAML::Value << s.test_seed;
  if (!s.perception.empty()) e << YAML::Key << "perception" << YAML::Value << s.perception;
  if (s.run_time_limit_s) e << YAML::Key << "time_limit_s" << YAML::Value << *s.run_time_limit_s;
  e << YAML::EndMap;
  e << YAML::Key << "limits" << YAML::Value << YAML::BeginMap << YAML::Key << "teach_s" << YAML::Value
    << s.teach_limit_s << YAML::Key << "run_s" << YAML::Value << s.run_limit_s << YAML::EndMap;
  if (!s.rubric.empty()) e << YAML::Key << "rubric" << YAML::Value << (resolved ? s.rubric : s.rubric_as_written);
  if (!s.crash_participants.empty() || !s.hang_participants.empty()) {
    e << YAML::Key << "debug" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "crash_participants" << YAML::Value << YAML::Flow << s.crash_participants;
    e << YAML::Key << "crash_after_s" << YAML::Value << s.crash_after_s;
    e << YAML::Key << "hang_participants" << YAML::Value << YAML::Flow << s.hang_participants;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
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
  } catch (const LoadError& e) {
    return make_error(e.what());
  }
}

std::string resolved_study_yaml(const StudySpec& s) {
  YAML::Emitter e;
  emit_core(e, s, true);
  return std::string("# The study as run, every default filled in (ersa study). Format: docs/formats/study.md\n") +
         e.c_str() + "\n";
}

std::string study_fingerprint(const StudySpec& s) {
  YAML::Emitter e;
  emit_core(e, s, false);
  std::string text = e.c_str();
  for (const std::string* f : {&s.scenario, &s.schedule, &s.rubric})
    if (!f->empty()) text += "\n--file--\n" + read_bytes(*f);
  std::uint64_t h = fnv1a64(text);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace ersa::batch
