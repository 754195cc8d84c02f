#include "study/schedule.hpp"

#include <optional>
#include <vector>

#include "config/fields_yaml.hpp"

#include <cstdio>
#include <sstream>

#include "task/scenario_yaml.hpp"

namespace study {
namespace {
ersa::Expected<bool> check_classes(const task::Scenario& s, const std::string& prefix) {
  for (const auto& c : s.arrivals.sequence)
    if (!s.find_class(c)) return ersa::make_error(prefix + "unknown object class '" + c + "'");
  std::string field;
  const std::string problem = task::check_scenario(s, &field);
  if (!problem.empty()) return ersa::make_error(prefix + problem);
  return true;
}
}  // namespace

// A schedule file (docs/running.md): the test arrivals of a run, applied over the scenario's.
struct ScheduleFile {
  int version = 1;
  std::vector<std::string> sequence;
  std::optional<std::vector<int>> occupied;
  std::string marks = "crosses";
  std::optional<world::Vec2> position_range, yaw_range;
  std::optional<std::uint64_t> seed;
  template <class V>
  void describe(V& v) {
    v("version", version, {.min = 1, .max = 1, .doc = "format version"});
    v("sequence", sequence, {.required = true, .doc = "classes in order of arrival"});
    v("occupied", occupied, {.doc = "marks (of the fixture `marks`) that carry an object at the start (replaces the scenario's)"});
    v("marks", marks, {.doc = "the marks fixture `occupied` refers to"});
    v("position_range", position_range, {.unit = "m", .min = 0, .doc = "half-widths of the arrival offsets"});
    v("yaw_range", yaw_range, {.unit = "rad", .doc = "[min, max] arrival yaw"});
    v("seed", seed, {.doc = "the scenario's random_seed for this run"});
  }
};

ersa::Expected<bool> apply_schedule_string(task::Scenario& s, const std::string& text, const std::string& file) {
  try {
    ersa::config::YamlReader r(file);
    ScheduleFile f;
    r.read(ersa::config::parse_yaml(text, file), f);
    for (std::size_t i = 0; i < f.sequence.size(); ++i)
      if (!s.find_class(f.sequence[i]))
        r.fail(r.mark_of("sequence[" + std::to_string(i) + "]"), "sequence", "unknown object class '" + f.sequence[i] + "'");
    s.arrivals.mode = task::ArrivalsConfig::Mode::List;
    s.arrivals.sequence = f.sequence;
    if (f.occupied) {
      world::FixtureConfig* marks = nullptr;
      for (auto& fx : s.fixtures)
        if (fx.name == f.marks && fx.kind == world::FixtureKind::Marks) marks = &fx;
      if (!marks) r.fail(r.mark_of("occupied"), "marks", "scenario '" + s.name + "' has no marks fixture '" + f.marks + "'");
      for (std::size_t i = 0; i < f.occupied->size(); ++i)
        if ((*f.occupied)[i] < 0 || (*f.occupied)[i] >= int(marks->positions.size()))
          r.fail(r.mark_of("occupied[" + std::to_string(i) + "]"), "occupied[" + std::to_string(i) + "]",
                 "no mark " + std::to_string((*f.occupied)[i]) + " in '" + f.marks + "' (it has " + std::to_string(marks->positions.size()) + ")");
      marks->occupied = *f.occupied;
    }
    if (f.position_range) s.arrivals.position_range = *f.position_range;
    if (f.yaw_range) s.arrivals.yaw_range = *f.yaw_range;
    if (f.seed) s.random_seed = *f.seed;
    return check_classes(s, file + ": ");
  } catch (const ersa::config::ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

ersa::Expected<bool> apply_schedule_file(task::Scenario& s, const std::string& path) {
  try {
    return apply_schedule_string(s, ersa::config::read_text_file(path, "schedule"), path);
  } catch (const ersa::config::ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

ersa::Expected<bool> apply_arrival_list(task::Scenario& s, const std::string& list) {
  s.arrivals.mode = task::ArrivalsConfig::Mode::List;
  s.arrivals.sequence.clear();
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) return ersa::make_error("--arrivals: empty class name in '" + list + "'");
    s.arrivals.sequence.push_back(item);
  }
  return check_classes(s, "--arrivals: ");
}

}  // namespace study
