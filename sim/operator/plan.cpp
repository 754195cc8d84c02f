#include "operator/plan.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "data/data_dir.hpp"
#include "operator/yaml_read.hpp"

namespace ersa::op {

const char* to_string(Action a) {
  switch (a) {
    case Action::AbsoluteMove: return "absolute_move";
    case Action::RelativeMove: return "relative_move";
    case Action::ObjectMove: return "object_move";
    case Action::Save: return "save";
    case Action::Restore: return "restore";
    case Action::Gripper: return "gripper";
    case Action::Link: return "link";
    case Action::Branch: return "branch";
    case Action::Guide: return "guide";
  }
  return "?";
}

std::string shipped_plan_path() { return ersa::data::path("scenarios/dip_or_place.plan.yaml"); }

std::string plan_path_for_scenario(const std::string& s) {
  const auto dot = s.rfind(".yaml");
  const std::string beside = (dot == std::string::npos ? s : s.substr(0, dot)) + ".plan.yaml";
  std::error_code ec;
  return std::filesystem::exists(beside, ec) ? beside : shipped_plan_path();
}

namespace {
PlaceRef read_place(const std::string& f, const YAML::Node& n, const std::string& field) {
  using namespace yaml;
  check_keys(f, n, field, {"world", "object", "cross", "z", "container", "rectangle", "table"});
  PlaceRef p;
  p.line = n.Mark().line + 1;
  int forms = 0;
  for (const char* k : {"world", "object", "cross", "container", "rectangle", "table"}) forms += n[k] ? 1 : 0;
  if (forms > 1) fail(f, n, field, "give exactly one of world, object, cross, container, rectangle, table");
  if (n["container"]) {
    p.frame = PlaceRef::Frame::Container;
    p.xyz = get_vec3(f, n["container"], field + ".container");
  } else if (n["rectangle"]) {
    p.frame = PlaceRef::Frame::Rectangle;
    p.xyz = get_vec3(f, n["rectangle"], field + ".rectangle");
  } else if (n["table"]) {
    p.frame = PlaceRef::Frame::Table;
    p.xyz = get_vec3(f, n["table"], field + ".table");
  } else if (n["world"]) {
    p.frame = PlaceRef::Frame::World;
    p.xyz = get_vec3(f, n["world"], field + ".world");
  } else if (n["object"]) {
    p.frame = PlaceRef::Frame::Object;
    p.xyz = get_vec3(f, n["object"], field + ".object");
  } else if (n["cross"]) {
    p.frame = PlaceRef::Frame::Cross;
    p.cross = get<int>(f, n, "cross", field, -1);
    if (p.cross < 0) fail(f, n["cross"], field + ".cross", "must be a cross index >= 0");
    if (!n["z"]) fail(f, n, field + ".z", "missing (height of the TCP above the cross)");
    p.xyz.z() = get<double>(f, n, "z", field, 0.0);
  } else {
    fail(f, n, field, "needs one of world, object, cross, container, rectangle, table");
  }
  return p;
}
}  // namespace

Expected<Plan> load_plan_string(const std::string& text, const std::string& f) {
  using namespace yaml;
  try {
    const YAML::Node root = load(f, text);
    check_keys(f, root, "", {"version", "scenario", "home", "setup", "link_circle_height", "max_session_time_s", "cases", "description"});
    if (get<int>(f, root, "version", "", 0) != 1) fail(f, root["version"] ? root["version"] : root, "version", "must be 1");
    Plan plan;
    plan.scenario = get<std::string>(f, root, "scenario", "", "");
    if (root["home"]) {
      if (root["home"].IsMap()) {
        plan.home_place = read_place(f, root["home"], "home");
        if (plan.home_place.frame == PlaceRef::Frame::Object || plan.home_place.frame == PlaceRef::Frame::Cross)
          if (plan.home_place.frame == PlaceRef::Frame::Object) fail(f, root["home"], "home", "cannot be relative to an object");
      } else {
        plan.home = get_vec3(f, root["home"], "home");
        plan.home_place = PlaceRef{PlaceRef::Frame::World, plan.home, -1, root["home"].Mark().line + 1};
      }
    }
    if (const auto s = root["setup"]) {
      check_keys(f, s, "setup", {"occupied_crosses"});
      if (s["occupied_crosses"]) plan.occupied_crosses = s["occupied_crosses"].as<std::vector<int>>();
    }
    plan.link_circle_height = get<double>(f, root, "link_circle_height", "", plan.link_circle_height);
    plan.max_session_time_s = get_pos(f, root, "max_session_time_s", "", plan.max_session_time_s);
    const auto cases = root["cases"];
    if (!cases || !cases.IsSequence() || cases.size() == 0) fail(f, cases ? cases : root, "cases", "need a non-empty list");
    std::set<std::string> labels{"start"};
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const auto c = cases[i];
      const std::string ctx = "cases[" + std::to_string(i) + "]";
      check_keys(f, c, ctx, {"name", "teach_when", "steps", "comment"});
      PlanCase pc;
      pc.name = get<std::string>(f, c, "name", ctx, "case" + std::to_string(i));
      const auto w = c["teach_when"];
      if (!w) fail(f, c, ctx + ".teach_when", "missing");
      check_keys(f, w, ctx + ".teach_when", {"state", "sees"});
      pc.when_state = get<std::string>(f, w, "state", ctx + ".teach_when", "start");
      pc.sees = get<std::string>(f, w, "sees", ctx + ".teach_when", "");
      if (!labels.count(pc.when_state)) fail(f, w["state"] ? w["state"] : w, ctx + ".teach_when.state", "'" + pc.when_state + "' is not a state taught by an earlier case");
      const auto steps = c["steps"];
      if (!steps || !steps.IsSequence()) fail(f, c, ctx + ".steps", "need a list");
      for (std::size_t k = 0; k < steps.size(); ++k) {
        const auto s = steps[k];
        const std::string sc = ctx + ".steps[" + std::to_string(k) + "]";
        check_keys(f, s, sc, {"do", "label", "at", "to", "align", "expect"});
        PlanStep st;
        st.line = s.Mark().line + 1;
        const std::string d = get<std::string>(f, s, "do", sc, "");
        static const std::pair<const char*, Action> names[] = {
            {"absolute_move", Action::AbsoluteMove}, {"relative_move", Action::RelativeMove}, {"object_move", Action::ObjectMove},
            {"save", Action::Save}, {"restore", Action::Restore}, {"gripper", Action::Gripper}, {"link", Action::Link},
            {"branch", Action::Branch}, {"guide", Action::Guide}};
        bool found = false;
        for (const auto& [n, a] : names)
          if (d == n) st.action = a, found = true;
        if (!found) fail(f, s["do"] ? s["do"] : s, sc + ".do", "unknown action '" + d + "'");
        st.label = get<std::string>(f, s, "label", sc, "");
        if (s["at"]) st.at = read_place(f, s["at"], sc + ".at");
        st.link_to = get<std::string>(f, s, "to", sc, "");
        st.align_object = get<std::string>(f, s, "align", sc, "") == "object";
        st.expect = get<std::string>(f, s, "expect", sc, "");
        if (st.action == Action::Link) {
          if (st.link_to.empty()) fail(f, s, sc + ".to", "a link needs the label of its target state");
          if (!labels.count(st.link_to)) fail(f, s["to"], sc + ".to", "'" + st.link_to + "' is not taught before this step");
        }
        if (st.action == Action::Branch && !(st.expect == "new_input" || st.expect == "s0"))
          fail(f, s["expect"] ? s["expect"] : s, sc + ".expect", "a branch expects new_input or s0");
        const bool creates = st.action != Action::Link && st.action != Action::Branch && st.action != Action::Guide;
        if (creates) {
          if (st.label.empty()) fail(f, s, sc + ".label", "a step that creates a state needs a label");
          if (labels.count(st.label)) fail(f, s["label"], sc + ".label", "'" + st.label + "' is used twice");
          labels.insert(st.label);
        }
        if ((st.action == Action::AbsoluteMove || st.action == Action::RelativeMove || st.action == Action::ObjectMove ||
             st.action == Action::Guide) && !st.at)
          fail(f, s, sc + ".at", "a move needs a place");
        pc.steps.push_back(st);
      }
      plan.cases.push_back(pc);
    }
    return plan;
  } catch (const ReadError& e) {
    return Error{e.what()};
  } catch (const YAML::Exception& e) {
    return Error{f + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

Expected<Plan> load_plan_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open plan"};
  std::stringstream ss;
  ss << in.rdbuf();
  return load_plan_string(ss.str(), path);
}

}  // namespace ersa::op
