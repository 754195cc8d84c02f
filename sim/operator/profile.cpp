#include "operator/profile.hpp"
#include "data/data_dir.hpp"

#include <fstream>
#include <sstream>

#include "operator/yaml_read.hpp"

namespace ersa::op {

std::string profile_path(const std::string& n) {
  if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") return n;
  return ersa::data::path("scenarios/profiles/" + n + ".yaml");
}

Expected<Profile> load_profile_string(const std::string& text, const std::string& f) {
  using namespace yaml;
  try {
    const YAML::Node root = load(f, text);
    check_keys(f, root, "", {"version", "name", "speed", "precision", "gestures", "errors", "recovery", "description"});
    if (get<int>(f, root, "version", "", 0) != 1) fail(f, root["version"] ? root["version"] : root, "version", "must be 1");
    Profile p;
    p.name = get<std::string>(f, root, "name", "", p.name);
    if (const auto s = root["speed"]) {
      check_keys(f, s, "speed", {"reach_peak_speed", "pause", "think", "hesitation_probability"});
      if (const auto r = s["reach_peak_speed"]) {
        if (!r.IsSequence() || r.size() != 2) fail(f, r, "speed.reach_peak_speed", "expected [min, max]");
        p.reach_speed_min = r[0].as<double>(), p.reach_speed_max = r[1].as<double>();
        if (!(p.reach_speed_min > 0.02 && p.reach_speed_max >= p.reach_speed_min && p.reach_speed_max <= 1.5))
          fail(f, r, "speed.reach_peak_speed", "need 0.02 < min <= max <= 1.5 m/s");
      }
      if (const auto r = s["pause"]) {
        if (!r.IsSequence() || r.size() != 2) fail(f, r, "speed.pause", "expected [min, max]");
        p.pause_min = r[0].as<double>(), p.pause_max = r[1].as<double>();
        if (!(p.pause_min >= 0.5 && p.pause_max >= p.pause_min))
          fail(f, r, "speed.pause", "need 0.5 <= min <= max (the recognizer needs a 0.3 s standstill plus settling)");
      }
      if (const auto r = s["think"]) {
        if (!r.IsSequence() || r.size() != 2) fail(f, r, "speed.think", "expected [min, max]");
        p.think_min = r[0].as<double>(), p.think_max = r[1].as<double>();
        if (!(p.think_min >= 0 && p.think_max >= p.think_min)) fail(f, r, "speed.think", "need 0 <= min <= max");
      }
      p.hesitation_probability = get_prob(f, s, "hesitation_probability", "speed", p.hesitation_probability);
    }
    if (const auto s = root["precision"]) {
      check_keys(f, s, "precision", {"position_sd_m"});
      p.position_sd_m = get<double>(f, s, "position_sd_m", "precision", p.position_sd_m);
      if (!(p.position_sd_m >= 0 && p.position_sd_m <= 0.02)) fail(f, s["position_sd_m"], "precision.position_sd_m", "must be in [0, 0.02] m");
    }
    if (const auto g = root["gestures"]) {
      check_keys(f, g, "gestures", {"pin_depth_m", "pin_time_s", "twist_angle_rad", "twist_time_s", "circle_radius_m",
                                    "circle_time_s", "circle_turns", "amplitude_spread", "timing_spread", "sloppiness"});
      auto& st = p.gestures;
      st.pin_depth_m = get_pos(f, g, "pin_depth_m", "gestures", st.pin_depth_m);
      st.pin_time_s = get_pos(f, g, "pin_time_s", "gestures", st.pin_time_s);
      st.twist_angle_rad = get_pos(f, g, "twist_angle_rad", "gestures", st.twist_angle_rad);
      st.twist_time_s = get_pos(f, g, "twist_time_s", "gestures", st.twist_time_s);
      st.circle_radius_m = get_pos(f, g, "circle_radius_m", "gestures", st.circle_radius_m);
      st.circle_time_s = get_pos(f, g, "circle_time_s", "gestures", st.circle_time_s);
      st.circle_turns = get_pos(f, g, "circle_turns", "gestures", st.circle_turns);
      st.amplitude_spread = get<double>(f, g, "amplitude_spread", "gestures", st.amplitude_spread);
      st.timing_spread = get<double>(f, g, "timing_spread", "gestures", st.timing_spread);
      st.sloppiness = get<double>(f, g, "sloppiness", "gestures", st.sloppiness);
    }
    if (const auto e = root["errors"]) {
      check_keys(f, e, "errors", {"forget_save", "wrong_link", "forget_branch", "botch_gesture"});
      p.errors.forget_save = get_prob(f, e, "forget_save", "errors", 0.0);
      p.errors.wrong_link = get_prob(f, e, "wrong_link", "errors", 0.0);
      p.errors.forget_branch = get_prob(f, e, "forget_branch", "errors", 0.0);
      p.errors.botch_gesture = get_prob(f, e, "botch_gesture", "errors", 0.0);
    }
    if (const auto r = root["recovery"]) {
      check_keys(f, r, "recovery", {"notice_probability", "test_run_after_teaching", "hint_after_failures", "max_attempts"});
      p.notice_probability = get_prob(f, r, "notice_probability", "recovery", p.notice_probability);
      p.test_run_after_teaching = get<bool>(f, r, "test_run_after_teaching", "recovery", p.test_run_after_teaching);
      p.hint_after_failures = get<int>(f, r, "hint_after_failures", "recovery", p.hint_after_failures);
      p.max_attempts = get<int>(f, r, "max_attempts", "recovery", p.max_attempts);
      if (p.hint_after_failures < 1) fail(f, r["hint_after_failures"], "recovery.hint_after_failures", "must be >= 1");
      if (p.max_attempts <= p.hint_after_failures) fail(f, r["max_attempts"] ? r["max_attempts"] : r, "recovery.max_attempts", "must be > hint_after_failures");
    }
    return p;
  } catch (const ReadError& e) {
    return Error{e.what()};
  } catch (const YAML::Exception& e) {
    return Error{f + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

Expected<Profile> load_profile_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open profile"};
  std::stringstream ss;
  ss << in.rdbuf();
  return load_profile_string(ss.str(), path);
}

}  // namespace ersa::op
