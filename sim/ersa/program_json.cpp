#include "ersa/program_json.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "ersa/json_fields.hpp"

namespace ersa {

using nlohmann::json;
using nlohmann::ordered_json;
namespace jf = json_fields;

namespace {

// `comment` is allowed where the schema allows it (program, state, input, condition,
// transition) and must be a string there; everywhere else it is an unknown key.
void comment(const json& j, const std::string& path) {
  if (auto it = j.find("comment"); it != j.end() && !it->is_string())
    jf::fail(path + "/comment", "comment must be a string, got " + std::string(it->type_name()));
}

void limit(const json& list, const std::string& path, int max, const char* what) {
  if (list.size() > std::size_t(max))
    jf::fail(path, std::to_string(list.size()) + " " + what + " exceed the limit of " + std::to_string(max));
}

Pose read_pose(const json& j, const std::string& path) {
  jf::object(j, path);
  jf::only_keys(j, path, {"position", "orientation", "tool"});
  Pose p;
  p.X_world_tcp.setIdentity();
  p.X_world_tcp.translation() = jf::vector3(jf::member(j, path, "position"), path + "/position");
  p.X_world_tcp.linear() = jf::quaternion(jf::member(j, path, "orientation"), path + "/orientation").toRotationMatrix();
  const std::string tool = jf::string(jf::member(j, path, "tool"), path + "/tool");
  auto t = tool_state_from_string(tool);
  if (!t) jf::fail(path + "/tool", "tool must be \"open\" or \"closed\", got \"" + tool + "\"");
  p.tool = *t;
  return p;
}

AcceptanceRegion read_region(const json& j, const std::string& path) {
  jf::object(j, path);
  const std::string type = jf::string(jf::member(j, path, "type"), path + "/type");
  if (type == "cone") {
    jf::only_keys(j, path, {"type", "bearing", "half_angle", "range_min", "range_max"});
    ConeRegion c;
    c.bearing_camera = jf::vector3(jf::member(j, path, "bearing"), path + "/bearing");
    if (c.bearing_camera.norm() < 1e-9) jf::fail(path + "/bearing", "bearing must not be the zero vector");
    // Keep a unit vector as written (exact round trip); normalise only what is visibly off.
    if (std::abs(c.bearing_camera.norm() - 1.0) > 1e-12) c.bearing_camera.normalize();
    c.half_angle = jf::number(jf::member(j, path, "half_angle"), path + "/half_angle");
    if (c.half_angle <= 0.0 || c.half_angle >= M_PI) jf::fail(path + "/half_angle", "half_angle must be in (0, pi) rad");
    c.range_min = jf::number(jf::member(j, path, "range_min"), path + "/range_min");
    c.range_max = jf::number(jf::member(j, path, "range_max"), path + "/range_max");
    if (c.range_min < 0.0 || c.range_max <= c.range_min) jf::fail(path, "need 0 <= range_min < range_max");
    return c;
  }
  if (type == "world_box") {
    jf::only_keys(j, path, {"type", "min", "max"});
    WorldBoxRegion b;
    b.min_world = jf::vector3(jf::member(j, path, "min"), path + "/min");
    b.max_world = jf::vector3(jf::member(j, path, "max"), path + "/max");
    if (!(b.min_world.array() <= b.max_world.array()).all()) jf::fail(path, "min must not exceed max");
    return b;
  }
  jf::fail(path + "/type", "region type must be \"cone\" or \"world_box\", got \"" + type + "\"");
}

Update read_update(const json& j, const std::string& path) {
  jf::object(j, path);
  const std::string kind = jf::string(jf::member(j, path, "kind"), path + "/kind");
  auto k = update_kind_from_string(kind);
  if (!k) jf::fail(path + "/kind", "unknown update kind \"" + kind +
                                   "\" (absolute, relative, relative_to_object, save, restore)");
  Update u;
  u.kind = *k;
  if (u.kind == UpdateKind::Save || u.kind == UpdateKind::Restore) {
    jf::only_keys(j, path, {"kind", "variable"});
    u.variable = jf::integer(jf::member(j, path, "variable"), path + "/variable");
    if (u.variable < 1 || u.variable > kMaxProgramVariables)
      jf::fail(path + "/variable", "pose variable " + std::to_string(u.variable) + " outside 1.." + std::to_string(kMaxProgramVariables) +
                                       " (variables are numbered from 1; the limit is " + std::to_string(kMaxProgramVariables) + ")");
  } else {
    jf::only_keys(j, path, {"kind", "pose"});
    u.p_bar = read_pose(jf::member(j, path, "pose"), path + "/pose");
  }
  return u;
}

Program read_program(const json& root) {
  jf::object(root, "");
  jf::only_keys(root, "", {"comment", "format", "version", "name", "description", "variables", "initial_state", "states",
                           "inputs", "transitions"});
  comment(root, "");
  const std::string format = jf::string(jf::member(root, "", "format"), "/format");
  if (format != "ersa-program") jf::fail("/format", "expected \"ersa-program\", got \"" + format + "\"");
  const int version = jf::integer(jf::member(root, "", "version"), "/version");
  if (version != kProgramFormatVersion)
    jf::fail("/version", "unsupported version " + std::to_string(version) + " (this build reads version 1)");

  ProgramSpec spec;
  if (root.contains("name")) spec.name = jf::string(root["name"], "/name");
  if (root.contains("description")) spec.description = jf::string(root["description"], "/description");
  spec.variables = jf::integer(jf::member(root, "", "variables"), "/variables");
  if (spec.variables < 0) jf::fail("/variables", "must be >= 0");
  if (spec.variables > kMaxProgramVariables)
    jf::fail("/variables", std::to_string(spec.variables) + " pose variables exceed the limit of " + std::to_string(kMaxProgramVariables));

  std::map<std::string, StateId> state_index;
  const json& states = jf::array(jf::member(root, "", "states"), "/states");
  limit(states, "/states", kMaxProgramStates, "states");
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::string path = "/states/" + std::to_string(i);
    jf::object(states[i], path);
    jf::only_keys(states[i], path, {"comment", "name", "taught_position"});
    comment(states[i], path);
    State s;
    s.name = jf::string(jf::member(states[i], path, "name"), path + "/name");
    if (s.name.empty()) jf::fail(path + "/name", "state name must not be empty");
    if (state_index.count(s.name)) jf::fail(path + "/name", "duplicate state name \"" + s.name + "\"");
    if (states[i].contains("taught_position"))
      s.taught_position = jf::vector3(states[i]["taught_position"], path + "/taught_position");
    state_index[s.name] = static_cast<StateId>(spec.states.size());
    spec.states.push_back(std::move(s));
  }

  std::map<std::string, int> input_index;
  if (root.contains("inputs")) {
    const json& inputs = jf::array(root["inputs"], "/inputs");
    limit(inputs, "/inputs", kMaxProgramInputs, "inputs");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::string path = "/inputs/" + std::to_string(i);
      jf::object(inputs[i], path);
      jf::only_keys(inputs[i], path, {"comment", "name", "conditions"});
      comment(inputs[i], path);
      BranchInput sigma;
      sigma.name = jf::string(jf::member(inputs[i], path, "name"), path + "/name");
      if (sigma.name.empty() || sigma.name == "epsilon" || sigma.name == "s0")
        jf::fail(path + "/name", "input name must be non-empty and not \"epsilon\" or \"s0\"");
      if (input_index.count(sigma.name)) jf::fail(path + "/name", "duplicate input name \"" + sigma.name + "\"");
      const json& conds = jf::array(jf::member(inputs[i], path, "conditions"), path + "/conditions");
      if (conds.empty()) jf::fail(path + "/conditions", "an input needs at least one (object class, region) pair");
      limit(conds, path + "/conditions", kMaxInputConditions, "conditions");
      for (std::size_t c = 0; c < conds.size(); ++c) {
        const std::string cpath = path + "/conditions/" + std::to_string(c);
        jf::object(conds[c], cpath);
        jf::only_keys(conds[c], cpath, {"comment", "object_class", "region", "reference_yaw"});
        comment(conds[c], cpath);
        ObjectCondition oc;
        oc.object_class = jf::string(jf::member(conds[c], cpath, "object_class"), cpath + "/object_class");
        if (oc.object_class.empty()) jf::fail(cpath + "/object_class", "object class must not be empty");
        oc.region = read_region(jf::member(conds[c], cpath, "region"), cpath + "/region");
        if (conds[c].contains("reference_yaw")) oc.reference_yaw = jf::number(conds[c]["reference_yaw"], cpath + "/reference_yaw");
        sigma.conditions.push_back(std::move(oc));
      }
      input_index[sigma.name] = static_cast<int>(spec.inputs.size());
      spec.inputs.push_back(std::move(sigma));
    }
  }

  const std::string init = jf::string(jf::member(root, "", "initial_state"), "/initial_state");
  if (init.empty()) jf::fail("/initial_state", "must not be empty");
  auto init_it = state_index.find(init);
  spec.initial_state = init_it == state_index.end() ? -1 : init_it->second;

  const json& transitions = jf::array(jf::member(root, "", "transitions"), "/transitions");
  limit(transitions, "/transitions", kMaxProgramTransitions, "transitions");
  for (std::size_t i = 0; i < transitions.size(); ++i) {
    const std::string path = "/transitions/" + std::to_string(i);
    const json& tj = jf::object(transitions[i], path);
    jf::only_keys(tj, path, {"comment", "from", "to", "input", "update", "rolled_loop"});
    comment(tj, path);
    Transition t;
    t.from_ref = jf::string(jf::member(tj, path, "from"), path + "/from");
    t.to_ref = jf::string(jf::member(tj, path, "to"), path + "/to");
    t.from = state_index.count(t.from_ref) ? state_index[t.from_ref] : -1;
    t.to = state_index.count(t.to_ref) ? state_index[t.to_ref] : -1;
    const std::string input = jf::string(jf::member(tj, path, "input"), path + "/input");
    if (input == "epsilon") t.input = Input::epsilon();
    else if (input == "s0") t.input = Input::no_object();
    else if (input_index.count(input)) t.input = Input::branch(input_index[input]);
    else jf::fail(path + "/input", "unknown input \"" + input + "\" (epsilon, s0 or a name from /inputs)");
    t.update = read_update(jf::member(tj, path, "update"), path + "/update");
    if (auto it = tj.find("rolled_loop"); it != tj.end()) {
      if (!it->is_boolean()) jf::fail(path + "/rolled_loop", "rolled_loop must be true or false, got " + std::string(it->type_name()));
      t.rolled_loop = it->get<bool>();
    }
    spec.transitions.push_back(std::move(t));
  }
  return Program(std::move(spec));
}

ordered_json pose_json(const Pose& p) {
  ordered_json j;
  j["position"] = jf::to_json(Eigen::Vector3d(p.X_world_tcp.translation()));
  j["orientation"] = jf::to_json(Eigen::Quaterniond(p.X_world_tcp.linear()));
  j["tool"] = std::string(to_string(p.tool));
  return j;
}

std::string state_ref(const Program& p, StateId q, const std::string& ref) {
  return p.valid_state(q) ? p.states()[q].name : ref;
}

}  // namespace

Expected<Program> parse_program_json(const std::string& text, const std::string& source) {
  if (text.size() > kMaxProgramBytes)
    return make_error(source + ": " + std::to_string(text.size()) + " bytes exceed the limit of " + std::to_string(kMaxProgramBytes) +
                      " bytes of a program file");
  if (auto at = jf::json_depth_exceeded(text); at != std::string::npos)
    return make_error(source + ": arrays/objects nested deeper than " + std::to_string(jf::kMaxJsonDepth) + " levels at " +
                      jf::line_column(text, at + 1) + " (the limit of a program file)");
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    return make_error(source + ": malformed JSON at " + jf::line_column(text, e.byte) + ": " + e.what());
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    return make_error(source + ": malformed JSON: " + e.what());
  }
  try {
    return read_program(root);
  } catch (const jf::JsonFieldError& e) {
    return make_error(source + ": " + e.what());
  } catch (const json::exception& e) {  // a type nlohmann refuses to convert (should not happen)
    return make_error(source + ": " + e.what());
  }
}

Expected<Program> load_program_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_program_json(ss.str(), path);
}

std::string program_to_json(const Program& program) {
  ordered_json root;
  root["format"] = "ersa-program";
  root["version"] = kProgramFormatVersion;
  root["name"] = program.name();
  if (!program.spec().description.empty()) root["description"] = program.spec().description;
  root["variables"] = program.variables();
  root["initial_state"] = state_ref(program, program.initial_state(), "");
  ordered_json states = ordered_json::array();
  for (const State& s : program.states()) {
    ordered_json sj;
    sj["name"] = s.name;
    if (s.taught_position) sj["taught_position"] = jf::to_json(*s.taught_position);
    states.push_back(sj);
  }
  root["states"] = states;
  ordered_json inputs = ordered_json::array();
  for (const BranchInput& sigma : program.inputs()) {
    ordered_json ij;
    ij["name"] = sigma.name;
    ordered_json conds = ordered_json::array();
    for (const ObjectCondition& c : sigma.conditions) {
      ordered_json cj;
      cj["object_class"] = c.object_class;
      ordered_json rj;
      if (const auto* cone = std::get_if<ConeRegion>(&c.region)) {
        rj["type"] = "cone";
        rj["bearing"] = jf::to_json(cone->bearing_camera);
        rj["half_angle"] = cone->half_angle;
        rj["range_min"] = cone->range_min;
        rj["range_max"] = cone->range_max;
      } else {
        const auto& box = std::get<WorldBoxRegion>(c.region);
        rj["type"] = "world_box";
        rj["min"] = jf::to_json(box.min_world);
        rj["max"] = jf::to_json(box.max_world);
      }
      cj["region"] = rj;
      if (c.reference_yaw) cj["reference_yaw"] = *c.reference_yaw;
      conds.push_back(cj);
    }
    ij["conditions"] = conds;
    inputs.push_back(ij);
  }
  root["inputs"] = inputs;
  ordered_json transitions = ordered_json::array();
  for (const Transition& t : program.transitions()) {
    ordered_json tj;
    tj["from"] = state_ref(program, t.from, t.from_ref);
    tj["to"] = state_ref(program, t.to, t.to_ref);
    tj["input"] = program.describe_input(t.input);
    ordered_json uj;
    uj["kind"] = std::string(to_string(t.update.kind));
    if (t.update.kind == UpdateKind::Save || t.update.kind == UpdateKind::Restore) uj["variable"] = t.update.variable;
    else uj["pose"] = pose_json(t.update.p_bar);
    tj["update"] = uj;
    if (t.rolled_loop) tj["rolled_loop"] = true;  // only then: files without loops stay as they were
    transitions.push_back(tj);
  }
  root["transitions"] = transitions;
  return root.dump(2) + "\n";
}

Expected<bool> save_program_file(const Program& program, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return make_error(path + ": cannot write (opening " + tmp + ")");
    out << program_to_json(program);
    if (!out.flush()) return make_error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return make_error(path + ": cannot rename " + tmp);
  return true;
}

}  // namespace ersa
