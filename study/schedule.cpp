#include "study/schedule.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <sstream>

#include "world/scenario_yaml.hpp"

namespace study {
namespace {
std::string where(const std::string& file, const YAML::Node& n) {
  const auto m = n.Mark();
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": ";
}

ersa::Expected<bool> check_classes(const world::Scenario& s, const std::string& prefix) {
  for (const auto& c : s.arrivals.sequence)
    if (!s.find_class(c)) return ersa::make_error(prefix + "unknown object class '" + c + "'");
  std::string field;
  const std::string problem = world::check_scenario(s, &field);
  if (!problem.empty()) return ersa::make_error(prefix + problem);
  return true;
}
}  // namespace

ersa::Expected<bool> apply_schedule_string(world::Scenario& s, const std::string& text, const std::string& file) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return ersa::make_error(file + ": a schedule must be a mapping");
    bool have_sequence = false;
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      auto pair = [&](world::Vec2& out) -> std::string {
        if (!v.IsSequence() || v.size() != 2) return where(file, v) + key + ": expected [a, b]";
        out = {v[0].as<double>(), v[1].as<double>()};
        return "";
      };
      if (key == "version") {
        if (v.as<int>() != 1) return ersa::make_error(where(file, v) + "version: only 1 is read");
      } else if (key == "sequence") {
        if (!v.IsSequence()) return ersa::make_error(where(file, v) + "sequence: expected a list of class names");
        s.arrivals.mode = world::ArrivalsConfig::Mode::List;
        s.arrivals.sequence.clear();
        for (const auto& c : v) {
          const std::string name = c.as<std::string>();
          if (!s.find_class(name)) return ersa::make_error(where(file, c) + "sequence: unknown object class '" + name + "'");
          s.arrivals.sequence.push_back(name);
        }
        have_sequence = true;
      } else if (key == "occupied") {
        if (!v.IsSequence()) return ersa::make_error(where(file, v) + "occupied: expected a list of cross indices");
        s.crosses.occupied.clear();
        for (const auto& i : v) s.crosses.occupied.push_back(i.as<int>());
      } else if (key == "position_range") {
        if (auto e = pair(s.arrivals.position_range); !e.empty()) return ersa::make_error(e);
      } else if (key == "yaw_range") {
        if (auto e = pair(s.arrivals.yaw_range); !e.empty()) return ersa::make_error(e);
      } else if (key == "seed") {
        s.random_seed = v.as<std::uint64_t>();
      } else {
        return ersa::make_error(where(file, kv.first) + "unknown key '" + key + "'");
      }
    }
    if (!have_sequence) return ersa::make_error(file + ": sequence: missing");
    return check_classes(s, file + ": ");
  } catch (const YAML::Exception& e) {
    return ersa::make_error(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

ersa::Expected<bool> apply_schedule_file(world::Scenario& s, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return ersa::make_error(path + ": cannot read the file");
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return apply_schedule_string(s, text, path);
}

ersa::Expected<bool> apply_arrival_list(world::Scenario& s, const std::string& list) {
  s.arrivals.mode = world::ArrivalsConfig::Mode::List;
  s.arrivals.sequence.clear();
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) return ersa::make_error("--arrivals: empty class name in '" + list + "'");
    s.arrivals.sequence.push_back(item);
  }
  return check_classes(s, "--arrivals: ");
}

}  // namespace study
