#include "operator/plan.hpp"

#include <filesystem>
#include <array>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "data/data_dir.hpp"
#include "config/fields_yaml.hpp"

namespace ersa::op {

const char* to_string(Action a) { return fields::enum_name(a); }

std::string shipped_plan_path() { return ersa::data::path("scenarios/dip_or_place.plan.yaml"); }

std::string plan_path_for_scenario(const std::string& s) {
  const auto dot = s.rfind(".yaml");
  const std::string beside = (dot == std::string::npos ? s : s.substr(0, dot)) + ".plan.yaml";
  std::error_code ec;
  return std::filesystem::exists(beside, ec) ? beside : shipped_plan_path();
}

namespace {

using Vec3 = std::array<double, 3>;

// The plan file as written (docs/formats/plan.md), declared once; load_plan_string turns it into
// a Plan and checks what relates fields (labels taught before they are linked to, ...).
struct PlaceFile {
  static constexpr const char* sequence_shorthand_field = "world";  // `home: [x, y, z]`
  std::optional<Vec3> world, object, container, rectangle, table, offset;
  std::optional<std::string> fixture;
  std::optional<int> cross, mark;
  std::optional<double> z;
  template <class V>
  void describe(V& v) {
    v("world", world, {.unit = "m", .doc = "a fixed point in the world"});
    v("object", object, {.unit = "m", .doc = "offset from the seen object's centre"});
    v("fixture", fixture, {.doc = "a fixture of the scenario by name, with `offset` (area, container) or `mark` and `z` (marks)"});
    v("offset", offset, {.unit = "m", .doc = "with fixture: offset in an area's own frame from its centre on the table top, or from a container's rim opening (z = 0 at the rim)"});
    v("mark", mark, {.min = 0, .doc = "with fixture (marks): the mark's index (0 first), with z"});
    v("cross", cross, {.min = 0, .doc = "the fixture `crosses`' mark (0 = rightmost), with z"});
    v("z", z, {.unit = "m", .doc = "height of the TCP above the mark"});
    v("container", container, {.unit = "m", .doc = "the fixture `container`: offset from the centre of its rim opening (z = 0 at the rim)"});
    v("rectangle", rectangle, {.unit = "m", .doc = "the fixture `rectangle`: offset in its own frame from its centre on the table top"});
    v("table", table, {.unit = "m", .doc = "offset from the table top's centre"});
  }
};

// A step of a loop's demonstrated second iteration (no label, no nested demonstration).
struct DemoStepFile {
  Action action = Action::Guide;
  std::string align, expect;
  std::optional<PlaceFile> at;
  template <class V>
  void describe(V& v) {
    v("do", action, {.required = true, .doc = "the programming action (not link)"});
    v("at", at, {.doc = "where to guide the arm first"});
    v("align", align, {.doc = "'object': turn the gripper to the object's (folded) yaw"});
    v("expect", expect, {.doc = "branch: new_input (a new sigma) or s0"});
  }
};

struct StepFile {
  Action action = Action::Guide;
  std::string label, to, align, expect;
  std::optional<PlaceFile> at;
  std::vector<DemoStepFile> demonstrate;
  template <class V>
  void describe(V& v) {
    v("do", action, {.required = true, .doc = "the programming action"});
    v("label", label, {.doc = "the state this step creates (or the input a branch adds)"});
    v("at", at, {.doc = "where to guide the arm first"});
    v("to", to, {.doc = "link: label of the target state"});
    v("align", align, {.doc = "'object': turn the gripper to the object's (folded) yaw"});
    v("expect", expect, {.doc = "branch: new_input (a new sigma) or s0"});
    v("demonstrate", demonstrate, {.doc = "link: the loop body's second iteration, taught instead of the link by participants with loops: demonstrate_twice (then LOOP rolls it)"});
  }
};

struct TeachWhenFile {
  std::string state = "start", sees;
  template <class V>
  void describe(V& v) {
    v("state", state, {.doc = "teach when a run is stuck in this state (start: at the beginning)"});
    v("sees", sees, {.doc = "... with an object of this class in the arrival rectangle"});
  }
};

struct CaseFile {
  std::string name, comment;
  std::optional<TeachWhenFile> teach_when;
  std::vector<StepFile> steps;
  template <class V>
  void describe(V& v) {
    v("name", name, {.doc = "case name"});
    v("teach_when", teach_when, {.doc = "when the case is taught"});
    v("steps", steps, {.required = true, .doc = "the steps, in order"});
    v("comment", comment, {.doc = "free text"});
  }
};

struct SetupFile {
  std::string marks = "crosses";
  std::vector<int> occupied_crosses, demonstration_crosses;
  template <class V>
  void describe(V& v) {
    v("marks", marks, {.doc = "the marks fixture the two lists below refer to"});
    v("occupied_crosses", occupied_crosses, {.min = 0, .doc = "crosses the researcher occupies before the session"});
    v("demonstration_crosses", demonstration_crosses, {.min = 0, .doc = "crosses the researcher occupies just before a loop is demonstrated twice, and clears once that case is taught"});
  }
};

struct PlanFile {
  int version = 1;
  std::string scenario, description;
  std::optional<PlaceFile> home;
  SetupFile setup;
  double link_circle_height = 0.01;
  double max_session_time_s = 1800;
  std::vector<CaseFile> cases;
  template <class V>
  void describe(V& v) {
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("scenario", scenario, {.doc = "the scenario the plan is written for"});
    v("home", home, {.doc = "where the hand starts (a place, or [x, y, z] in the world)"});
    v("setup", setup, {.doc = "the researcher's setup before the session"});
    v("link_circle_height", link_circle_height, {.unit = "m", .min = 0, .max = 0.5, .doc = "the circle is drawn this far above the target's place"});
    v("max_session_time_s", max_session_time_s, {.unit = "s", .min = 0, .min_open = true, .max = 1e6, .doc = "simulated session limit"});
    v("cases", cases, {.required = true, .doc = "the cases, taught as objects arrive"});
    v("description", description, {.doc = "free text"});
  }
};

PlaceRef place_of(const config::YamlReader& r, const PlaceFile& f, const std::string& field) {
  PlaceRef p;
  p.line = r.mark_of(field).line + 1;
  int forms = 0;
  auto take = [&](const std::optional<Vec3>& v, PlaceRef::Frame frame) {
    if (!v) return;
    ++forms;
    p.frame = frame;
    p.xyz = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
  };
  take(f.world, PlaceRef::Frame::World);
  take(f.object, PlaceRef::Frame::Object);
  take(f.table, PlaceRef::Frame::Table);
  // The study cell's words name its fixtures: container, rectangle, cross (of `crosses`).
  take(f.container, PlaceRef::Frame::Fixture);
  if (f.container) p.fixture = "container";
  take(f.rectangle, PlaceRef::Frame::Fixture);
  if (f.rectangle) p.fixture = "rectangle";
  auto mark_form = [&](const char* key, int index, const std::string& fixture) {
    ++forms;
    p.frame = PlaceRef::Frame::Fixture;
    p.fixture = fixture;
    p.mark = index;
    if (!f.z) r.fail(r.mark_of(field), field + ".z", std::string("missing (height of the TCP above the ") + key + ")");
    p.xyz = Eigen::Vector3d(0, 0, *f.z);
  };
  if (f.fixture) {
    if (f.cross) r.fail(r.mark_of(field + ".cross"), field + ".cross", "with fixture, give its mark as `mark`");
    if (f.mark && f.offset) r.fail(r.mark_of(field + ".offset"), field + ".offset", "give either mark (and z) or offset");
    if (f.mark) {
      mark_form("mark", *f.mark, *f.fixture);
    } else {
      if (!f.offset) r.fail(r.mark_of(field + ".fixture"), field + ".offset", "missing (the offset from the fixture, or mark and z for marks)");
      if (f.z) r.fail(r.mark_of(field + ".z"), field + ".z", "only with mark");
      take(f.offset, PlaceRef::Frame::Fixture);
      p.fixture = *f.fixture;
    }
  } else {
    if (f.mark) r.fail(r.mark_of(field + ".mark"), field + ".mark", "only with fixture");
    if (f.offset) r.fail(r.mark_of(field + ".offset"), field + ".offset", "only with fixture");
    if (f.cross) mark_form("cross", *f.cross, "crosses");
    else if (f.z) r.fail(r.mark_of(field + ".z"), field + ".z", "only with cross or mark");
  }
  if (forms != 1) r.fail(r.mark_of(field), field, "give exactly one of world, object, fixture, cross, container, rectangle, table");
  return p;
}

}  // namespace

Expected<Plan> load_plan_string(const std::string& text, const std::string& f) {
  try {
    config::YamlReader r(f);
    PlanFile file;
    r.read(config::parse_yaml(text, f), file);
    Plan plan;
    plan.scenario = file.scenario;
    if (file.home) {
      plan.home_place = place_of(r, *file.home, "home");
      if (plan.home_place.frame == PlaceRef::Frame::Object || plan.home_place.mark >= 0)
        r.fail(r.mark_of("home"), "home", "cannot be relative to an object or a mark");
    }
    plan.setup_marks = file.setup.marks;
    plan.occupied_crosses = file.setup.occupied_crosses;
    plan.demonstration_crosses = file.setup.demonstration_crosses;
    // The demonstration's cubes are taken away once the loop is taught: on a cross of the setup
    // that would take the setup's cube away too.
    for (std::size_t i = 0; i < plan.demonstration_crosses.size(); ++i) {
      const int k = plan.demonstration_crosses[i];
      const std::string field = "setup.demonstration_crosses[" + std::to_string(i) + "]";
      for (int c : plan.occupied_crosses)
        if (c == k) r.fail(r.mark_of(field), field, "cross " + std::to_string(k) + " is already occupied by setup.occupied_crosses");
      for (std::size_t j = 0; j < i; ++j)
        if (plan.demonstration_crosses[j] == k) r.fail(r.mark_of(field), field, "cross " + std::to_string(k) + " is listed twice");
    }
    plan.link_circle_height = file.link_circle_height;
    plan.max_session_time_s = file.max_session_time_s;
    if (file.cases.empty()) r.fail(r.mark_of("cases"), "cases", "need a non-empty list");
    std::set<std::string> labels{"start"};
    for (std::size_t i = 0; i < file.cases.size(); ++i) {
      const CaseFile& c = file.cases[i];
      const std::string ctx = "cases[" + std::to_string(i) + "]";
      PlanCase pc;
      pc.name = c.name.empty() ? "case" + std::to_string(i) : c.name;
      if (!c.teach_when) r.fail(r.mark_of(ctx), ctx + ".teach_when", "missing");
      pc.when_state = c.teach_when->state;
      pc.sees = c.teach_when->sees;
      if (!labels.count(pc.when_state))
        r.fail(r.mark_of(ctx + ".teach_when.state"), ctx + ".teach_when.state", "'" + pc.when_state + "' is not a state taught by an earlier case");
      for (std::size_t k = 0; k < c.steps.size(); ++k) {
        const StepFile& s = c.steps[k];
        const std::string sc = ctx + ".steps[" + std::to_string(k) + "]";
        PlanStep st;
        st.line = r.mark_of(sc).line + 1;
        st.action = s.action;
        st.label = s.label;
        if (s.at) st.at = place_of(r, *s.at, sc + ".at");
        st.link_to = s.to;
        if (!s.align.empty() && s.align != "object") r.fail(r.mark_of(sc + ".align"), sc + ".align", "expected 'object'");
        st.align_object = s.align == "object";
        st.expect = s.expect;
        if (st.action == Action::Link) {
          if (st.link_to.empty()) r.fail(r.mark_of(sc), sc + ".to", "a link needs the label of its target state");
          if (!labels.count(st.link_to)) r.fail(r.mark_of(sc + ".to"), sc + ".to", "'" + st.link_to + "' is not taught before this step");
        } else if (!s.demonstrate.empty()) {
          r.fail(r.mark_of(sc + ".demonstrate"), sc + ".demonstrate", "only a link has a demonstrated second iteration");
        }
        for (std::size_t d = 0; d < s.demonstrate.size(); ++d) {
          const DemoStepFile& ds = s.demonstrate[d];
          const std::string dc = sc + ".demonstrate[" + std::to_string(d) + "]";
          PlanStep dst;
          dst.line = r.mark_of(dc).line + 1;
          dst.action = ds.action;
          if (ds.at) dst.at = place_of(r, *ds.at, dc + ".at");
          if (!ds.align.empty() && ds.align != "object") r.fail(r.mark_of(dc + ".align"), dc + ".align", "expected 'object'");
          dst.align_object = ds.align == "object";
          dst.expect = ds.expect;
          if (dst.action == Action::Link) r.fail(r.mark_of(dc + ".do"), dc + ".do", "a demonstration ends where LOOP links it back; no link inside");
          if (dst.action == Action::Branch && !(dst.expect == "new_input" || dst.expect == "s0"))
            r.fail(r.mark_of(dc + ".expect"), dc + ".expect", "a branch expects new_input or s0");
          if ((dst.action == Action::AbsoluteMove || dst.action == Action::RelativeMove || dst.action == Action::ObjectMove ||
               dst.action == Action::Guide) && !dst.at)
            r.fail(r.mark_of(dc), dc + ".at", "a move needs a place");
          st.demonstrate.push_back(dst);
        }
        if (st.action == Action::Branch && !(st.expect == "new_input" || st.expect == "s0"))
          r.fail(r.mark_of(sc + ".expect"), sc + ".expect", "a branch expects new_input or s0");
        const bool creates = st.action != Action::Link && st.action != Action::Branch && st.action != Action::Guide;
        if (creates) {
          if (st.label.empty()) r.fail(r.mark_of(sc), sc + ".label", "a step that creates a state needs a label");
          if (labels.count(st.label)) r.fail(r.mark_of(sc + ".label"), sc + ".label", "'" + st.label + "' is used twice");
          labels.insert(st.label);
        }
        if ((st.action == Action::AbsoluteMove || st.action == Action::RelativeMove || st.action == Action::ObjectMove ||
             st.action == Action::Guide) && !st.at)
          r.fail(r.mark_of(sc), sc + ".at", "a move needs a place");
        pc.steps.push_back(st);
      }
      plan.cases.push_back(pc);
    }
    return plan;
  } catch (const config::ConfigError& e) {
    return Error{e.what()};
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
