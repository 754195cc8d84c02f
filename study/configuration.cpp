#include "study/configuration.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "config/fields_doc.hpp"
#include "config/fields_yaml.hpp"
#include "task/scenario_yaml.hpp"

namespace study {
namespace {

using ersa::config::ConfigError;
using ersa::config::YamlReader;

// Cross-field checks of the system section (the recognizer's hysteresis and min <= max pairs).
void check_system(const SystemConfig& s, const YamlReader& r) {
  if (auto v = ersa::validated(s.recognizer); !v) {
    std::string m = v.error().message;
    if (m.rfind("recognizer config: ", 0) == 0) m = m.substr(19);
    r.fail(r.mark_of("system.recognizer"), "system.recognizer", m);
  }
  if (auto p = ersa::interface_problem(s.interface)) {
    const std::string field = "system.interface." + p->field;
    r.fail(r.mark_of(field), field, p->message);
  }
  if (s.programmer.range_min_factor >= s.programmer.range_max_factor)
    r.fail(r.mark_of("system.programmer.range_min_factor"), "system.programmer.range_min_factor", "must be below range_max_factor");
}

// The physics steps a run may need: its time limit over the step. 1e8 steps take
// about an hour of CPU time; a configuration asking for more is refused before anything runs.
constexpr double kMaxRunSteps = 1e8;

void check_steps(const RunConfiguration& c, const YamlReader& r) {
  const double dt = c.scenario.physics.dt;
  auto check = [&](double limit, const char* field) {
    const double steps = limit / dt;
    if (!(steps <= kMaxRunSteps))
      r.fail(r.mark_of(field), field,
             ersa::fields::format_plain(limit) + " s at physics.dt = " + ersa::fields::format_plain(dt) + " s needs " +
                 ersa::fields::format_plain(std::round(steps)) + " physics steps, beyond the limit of " + ersa::fields::format_plain(kMaxRunSteps) +
                 " steps a run may need (lower the time limit or raise physics.dt)");
  };
  check(c.system.run.time_limit, "system.run.time_limit");
  check(c.system.programmer.run.time_limit, "system.programmer.run.time_limit");
}

void apply_override(RunConfiguration& c, const std::string& o) {
  const auto eq = o.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + o + ": expected KEY=VALUE");
  const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
  YamlReader r("--set " + key);
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": cannot read the value '" + value + "': " + e.msg);
  }
  if (!v || v.IsNull()) throw ConfigError("--set " + key + ": missing value");
  // Fixtures and roles by name (and the study cell's older sections) as their indexed paths.
  const std::string path = key.rfind("system.", 0) == 0 ? key : task::indexed_path(c.scenario, key);
  r.read_path(c, path, v);
}

RunConfiguration load(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  YamlReader r(file);
  r.ignore_top_level_key("system");
  RunConfiguration c;
  const YAML::Node root = ersa::config::parse_yaml(text, file);
  const bool legacy_sections = task::read_scenario(r, root, c.scenario);
  if (const YAML::Node sys = root.IsMap() ? root["system"] : YAML::Node(); sys) r.read_value(sys, "system", c.system, {});
  for (const auto& o : overrides) apply_override(c, o);
  task::check_scenario_or_throw(r, c.scenario, legacy_sections);
  check_system(c.system, r);
  check_steps(c, r);
  return c;
}

}  // namespace

CellRunConfig RunConfiguration::cell_run_config() const {
  CellRunConfig out = system.run;
  out.robot = system.motion;
  out.checker = system.checker;
  return out;
}

ersa::Expected<RunConfiguration> load_run_configuration_string(const std::string& text, const std::string& file_name,
                                                               const std::vector<std::string>& overrides) {
  try {
    return load(text, file_name, overrides);
  } catch (const ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

ersa::Expected<RunConfiguration> load_run_configuration(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    return load(ersa::config::read_text_file(path, "scenario"), path, overrides);
  } catch (const ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

ersa::Expected<bool> apply_overrides(RunConfiguration& c, const std::vector<std::string>& overrides) {
  try {
    for (const auto& o : overrides) apply_override(c, o);
    YamlReader r("--set");
    if (const std::string p = task::check_scenario(c.scenario); !p.empty()) throw ConfigError("--set: " + p);
    check_system(c.system, r);
    check_steps(c, r);
    return true;
  } catch (const ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

std::string to_yaml(const RunConfiguration& c) { return ersa::config::emit(ersa::config::YamlWriter::write(c)); }

ersa::Expected<bool> save_configuration(const RunConfiguration& c, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path final_path = fs::path(dir) / "config.yaml", tmp = fs::path(dir) / ".config.yaml.tmp";
  {
    std::ofstream out(tmp);
    out << "# The fully resolved configuration of this result (scenario + system settings).\n"
           "# Reproduce with: ersa <command> " << final_path.filename().string() << " ...\n"
        << to_yaml(c);
    if (!out) return ersa::make_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, final_path, ec);
  if (ec) return ersa::make_error(final_path.string() + ": cannot write: " + ec.message());
  return true;
}

std::string configuration_reference() {
  RunConfiguration defaults;
  std::string out;
  out += "## Scenario (top level)\n\n" + ersa::config::markdown_table(ersa::config::list_settings(defaults.scenario)) + "\n";
  out += "## System (`system:`)\n\n" + ersa::config::markdown_table(ersa::config::list_settings(defaults.system, "system")) + "\n";
  return out;
}

}  // namespace study
