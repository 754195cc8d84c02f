#include "operator/profile.hpp"
#include "data/data_dir.hpp"

#include <fstream>
#include <sstream>

#include "config/fields_yaml.hpp"

namespace ersa::op {

std::string profile_path(const std::string& n) {
  if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") return n;
  return ersa::data::path("scenarios/profiles/" + n + ".yaml");
}

std::string check_profile(const Profile& p) {
  for (const auto& [field, r] : {std::pair{"speed.reach_peak_speed", p.speed.reach_peak_speed}, std::pair{"speed.pause", p.speed.pause},
                                 std::pair{"speed.think", p.speed.think}})
    if (r[0] > r[1]) return std::string(field) + ": the minimum exceeds the maximum";
  if (p.recovery.max_attempts <= p.recovery.hint_after_failures) return "recovery.max_attempts: must be > hint_after_failures";
  return "";
}

Expected<Profile> load_profile_string(const std::string& text, const std::string& f) {
  try {
    config::YamlReader r(f);
    Profile p;
    r.read(config::parse_yaml(text, f), p);
    if (const std::string problem = check_profile(p); !problem.empty()) {
      const std::string field = problem.substr(0, problem.find(':'));
      r.fail(r.mark_of(field), "", problem);
    }
    return p;
  } catch (const config::ConfigError& e) {
    return Error{e.what()};
  }
}

Expected<Profile> load_profile_file(const std::string& path) {
  try {
    return load_profile_string(config::read_text_file(path, "profile"), path);
  } catch (const config::ConfigError& e) {
    return Error{e.what()};
  }
}

}  // namespace ersa::op
