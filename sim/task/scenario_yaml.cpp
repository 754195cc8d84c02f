#include "task/scenario_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "config/fields_yaml.hpp"
#include "task/scenario_legacy.hpp"

namespace task {
namespace {

using world::FixtureConfig;
using world::FixtureKind;
using world::ObjectClassConfig;
using world::Shape;

// ---- checks that relate fields -----------------------------------------------------------

struct Box2 {
  double x0, y0, x1, y1;
  bool inside(const Box2& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
  bool overlaps(const Box2& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};
Box2 box_around(const Vec2& c, double hx, double hy) { return {c[0] - hx, c[1] - hy, c[0] + hx, c[1] + hy}; }
Box2 box_of(const std::array<Eigen::Vector2d, 4>& corners) {
  Box2 b{1e9, 1e9, -1e9, -1e9};
  for (const auto& c : corners) b = {std::min(b.x0, c.x()), std::min(b.y0, c.y()), std::max(b.x1, c.x()), std::max(b.y1, c.y())};
  return b;
}

struct Problem {
  std::string field, message;
};

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Whether the file being checked used the older sections (set by read_scenario for its check).
thread_local const Scenario* t_legacy = nullptr;
bool legacy_file(const Scenario& s) { return t_legacy == &s; }

// The study cell's three fixtures keep their sections' field names and words when the file used
// the older sections (scenario_legacy.hpp), so their errors read as they always did.
bool study_name(const FixtureConfig& f) { return f.name == "rectangle" || f.name == "container" || f.name == "crosses"; }
bool legacy_name(const Scenario& s, const FixtureConfig& f) { return legacy_file(s) && study_name(f); }
std::string fixture_field(const Scenario& s, std::size_t i, const std::string& field = "") {
  const FixtureConfig& f = s.fixtures[i];
  if (legacy_name(s, f)) {
    const std::string section = f.name == "rectangle" ? "arrival_rectangle" : f.name;
    std::string fld = field;
    if (f.name == "container" && fld == "size") fld = "inner_size";
    if (f.name == "crosses" && fld == "mark_size") fld = "size";
    return fld.empty() ? section : section + "." + fld;
  }
  const std::string base = "fixtures[" + std::to_string(i) + "]";
  return field.empty() ? base : base + "." + field;
}
std::string noun(const Scenario&, const FixtureConfig& f) {
  if (study_name(f)) return f.name == "rectangle" ? "the arrival rectangle" : f.name == "container" ? "the container" : "the crosses";
  return "fixture '" + f.name + "'";
}
std::string mark_noun(const Scenario&, const FixtureConfig& f, std::size_t i) {
  if (study_name(f)) return "cross " + std::to_string(i);
  return "mark " + std::to_string(i) + " of '" + f.name + "'";
}

std::optional<Problem> find_problem(const Scenario& s) {
  // Ranges of single fields come from the declarations (scenario.hpp); what follows relates fields.
  if (auto [field, problem] = ersa::fields::first_range_problem(s); !problem.empty()) return Problem{field, problem};
  // table
  if (s.table.height <= s.table.thickness) return Problem{"table.height", "must exceed the table's thickness (the floor is at z = -height)"};
  if (2 * s.table.leg_width > std::min(s.table.size[0], s.table.size[1]))
    return Problem{"table.leg_width", "must fit twice under the table"};
  const Box2 table = box_around(s.table.center, 0.5 * s.table.size[0], 0.5 * s.table.size[1]);
  // robot
  if (s.robot.urdf.empty()) return Problem{"robot.urdf", "must not be empty"};
  if (s.robot.initial_q.size() != 7) return Problem{"robot.initial_q", "expected 7 joint angles, got " + std::to_string(s.robot.initial_q.size())};
  if (!box_around({s.robot.base.xyz[0], s.robot.base.xyz[1]}, 0, 0).inside(table))
    return Problem{"robot.base", "the robot base lies off the table"};
  // object classes
  if (s.object_classes.empty()) return Problem{"object_classes", "at least one object class is needed"};
  std::set<std::string> names;
  for (std::size_t i = 0; i < s.object_classes.size(); ++i) {
    const auto& k = s.object_classes[i];
    const std::string f = "object_classes[" + std::to_string(i) + "]";
    if (k.name.empty()) return Problem{f + ".name", "must not be empty"};
    if (!names.insert(k.name).second) return Problem{f + ".name", "duplicate class name '" + k.name + "'"};
    const std::size_t want = k.shape == Shape::Box ? 3 : 2;
    if (k.size.size() != want)
      return Problem{f + ".size", k.shape == Shape::Box ? "a box needs [x, y, z]" : "a cylinder needs [diameter, height]"};
    if (!k.symmetry.continuous && !(k.symmetry.period > 0 && k.symmetry.period <= 2 * M_PI + 1e-9))
      return Problem{f + ".symmetry.period", "must lie in (0, 2 pi] when the symmetry is not continuous"};
  }
  // fixtures: each on the table, none over another (the marks' crosses may not overlap either:
  // objects start on occupied marks and would start inside each other)
  std::set<std::string> fixture_names;
  std::vector<Box2> boxes;  // per fixture (marks: none, their crosses are checked one by one)
  for (std::size_t i = 0; i < s.fixtures.size(); ++i) {
    const FixtureConfig& f = s.fixtures[i];
    if (f.name.empty()) return Problem{fixture_field(s, i, "name"), "must not be empty"};
    if (!fixture_names.insert(f.name).second) return Problem{fixture_field(s, i, "name"), "duplicate fixture name '" + f.name + "'"};
    if (f.kind == FixtureKind::Container && f.rim_height <= f.bottom_thickness)
      return Problem{fixture_field(s, i, "rim_height"), "must exceed the bottom thickness"};
    if (f.kind == FixtureKind::Area && 2 * f.line_width >= std::min(f.size[0], f.size[1]))
      return Problem{fixture_field(s, i, "line_width"), "must be less than half the area's size"};
    const Box2 b = box_of(world::footprint_corners(f));
    boxes.push_back(b);
    if (f.kind != FixtureKind::Marks) {
      if (!b.inside(table)) return Problem{fixture_field(s, i), noun(s, f) + " lies (partly) off the table"};
      for (std::size_t j = 0; j < i; ++j)
        if (s.fixtures[j].kind != FixtureKind::Marks && b.overlaps(boxes[j]))
          return Problem{fixture_field(s, i), noun(s, f) + " overlaps " + noun(s, s.fixtures[j])};
    }
  }
  // The older files list the container after the rectangle and before the crosses: "the container
  // overlaps the arrival rectangle" is reported on the container whatever the order.
  for (std::size_t i = 0; i < s.fixtures.size(); ++i) {
    const FixtureConfig& x = s.fixtures[i];
    if (x.kind != FixtureKind::Marks) continue;
    if (x.line_width >= x.mark_size) return Problem{fixture_field(s, i, "line_width"), "must lie in (0, " + std::string(legacy_name(s, x) ? "size" : "mark_size") + ")"};
    std::vector<Box2> marks;
    for (std::size_t m = 0; m < x.positions.size(); ++m) {
      const Eigen::Vector2d c = world::mark_xy(x, m);
      const Box2 b = box_around({c.x(), c.y()}, 0.5 * x.mark_size, 0.5 * x.mark_size);
      const std::string f = fixture_field(s, i, "positions[" + std::to_string(m) + "]");
      if (!b.inside(table)) return Problem{f, mark_noun(s, x, m) + " lies off the table"};
      for (std::size_t j = 0; j < s.fixtures.size(); ++j) {
        if (j == i) continue;
        const FixtureConfig& o = s.fixtures[j];
        if (o.kind != FixtureKind::Marks && b.overlaps(boxes[j])) {
          const std::string other = study_name(o) ? (o.name == "rectangle" ? "the arrival rectangle" : "the container") : noun(s, o);
          return Problem{f, mark_noun(s, x, m) + " overlaps " + other};
        }
        if (o.kind == FixtureKind::Marks && j < i)
          for (std::size_t n = 0; n < o.positions.size(); ++n) {
            const Eigen::Vector2d d = world::mark_xy(o, n);
            if (b.overlaps(box_around({d.x(), d.y()}, 0.5 * o.mark_size, 0.5 * o.mark_size)))
              return Problem{f, mark_noun(s, x, m) + " overlaps " + mark_noun(s, o, n)};
          }
      }
      for (std::size_t n = 0; n < m; ++n)
        if (b.overlaps(marks[n]))
          return Problem{f, mark_noun(s, x, m) + " overlaps " + mark_noun(s, x, n) +
                                " (objects on them would start inside each other)"};
      marks.push_back(b);
    }
    // An object on an occupied mark must fit on it without touching its neighbours' objects.
    if (const auto* k = s.find_class(x.occupied_class); k && !x.occupied.empty()) {
      const double rad = k->footprint_radius();
      for (std::size_t a = 0; a < x.occupied.size(); ++a)
        for (std::size_t b = 0; b < a; ++b) {
          const int ia = x.occupied[a], ib = x.occupied[b];
          if (ia < 0 || ib < 0 || ia >= int(x.positions.size()) || ib >= int(x.positions.size())) continue;
          const double d = (world::mark_xy(x, std::size_t(ia)) - world::mark_xy(x, std::size_t(ib))).norm();
          if (d < 2 * rad)
            return Problem{fixture_field(s, i, "occupied[" + std::to_string(a) + "]"),
                           "the objects on " + mark_noun(s, x, std::size_t(ib)) + " and " + std::to_string(ia) + " would start inside each other (" + fmt(d) + " m apart)"};
        }
    }
    std::set<int> occ;
    for (std::size_t a = 0; a < x.occupied.size(); ++a) {
      const int k = x.occupied[a];
      const std::string f = fixture_field(s, i, "occupied[" + std::to_string(a) + "]");
      if (k < 0 || k >= int(x.positions.size()))
        return Problem{f, "no " + std::string(study_name(x) ? "cross" : "mark") + " with index " + std::to_string(k) + " (there are " +
                              std::to_string(x.positions.size()) + ")"};
      if (!occ.insert(k).second) return Problem{f, mark_noun(s, x, std::size_t(k)) + " listed twice"};
    }
    if (!x.occupied.empty() && !s.find_class(x.occupied_class))
      return Problem{fixture_field(s, i, "occupied_class"), "unknown object class '" + x.occupied_class + "'"};
  }
  // roles: a registered kind, over a fixture of the kind it needs; every class has one
  std::set<std::string> role_names;
  for (std::size_t i = 0; i < s.roles.size(); ++i) {
    const RoleConfig& r = s.roles[i];
    const std::string f = "roles[" + std::to_string(i) + "]";
    if (r.name.empty()) return Problem{f + ".name", "must not be empty"};
    if (!role_names.insert(r.name).second) return Problem{f + ".name", "duplicate role name '" + r.name + "'"};
    const RoleKindInfo& info = role_kind(r.kind);
    const FixtureConfig* fx = s.find_fixture(r.fixture);
    if (!fx) {
      std::string known;
      for (const auto& x : s.fixtures) known += (known.empty() ? "" : ", ") + x.name;
      return Problem{f + ".fixture", "unknown fixture '" + r.fixture + "' (the scenario's fixtures: " + known + ")"};
    }
    if (fx->kind != info.fixture_kind)
      return Problem{f + ".fixture", "a " + std::string(info.name) + " role needs a " + std::string(ersa::fields::enum_name(info.fixture_kind)) +
                                         " fixture; '" + fx->name + "' is a " + std::string(ersa::fields::enum_name(fx->kind))};
    if (r.kind == RoleKind::DipAndReturn && r.depth >= fx->rim_height - fx->bottom_thickness) {
      const std::string field = legacy_file(s) && r.fixture == "container" ? "container.dip_depth" : f + ".depth";
      return Problem{field, "must lie between 0 and the inner depth (" + fmt(fx->rim_height - fx->bottom_thickness) + " m)"};
    }
  }
  for (std::size_t i = 0; i < s.object_classes.size(); ++i)
    if (!s.find_role(s.object_classes[i].role)) {
      std::string known;
      for (const auto& r : s.roles) known += (known.empty() ? "" : ", ") + r.name;
      return Problem{"object_classes[" + std::to_string(i) + "].role", "unknown role '" + s.object_classes[i].role + "' (the scenario's roles: " + known + ")"};
    }
  // arrivals
  const auto& a = s.arrivals;
  const FixtureConfig* area = s.find_fixture(a.area);
  if (!area) return Problem{"arrivals.area", "unknown fixture '" + a.area + "'"};
  if (area->kind != FixtureKind::Area) return Problem{"arrivals.area", "'" + a.area + "' is not an area fixture"};
  if (a.yaw_range[0] > a.yaw_range[1]) return Problem{"arrivals.yaw_range", "the minimum exceeds the maximum"};
  std::vector<const ObjectClassConfig*> arriving;
  if (a.mode == ArrivalsConfig::Mode::List) {
    for (std::size_t i = 0; i < a.sequence.size(); ++i) {
      const auto* k = s.find_class(a.sequence[i]);
      if (!k) return Problem{"arrivals.sequence[" + std::to_string(i) + "]", "unknown object class '" + a.sequence[i] + "'"};
      arriving.push_back(k);
    }
  } else {
    for (const auto& k : s.object_classes) arriving.push_back(&k);
  }
  // The offsets are in the area's own frame (sim/task/arrivals.cpp), so the test is there too:
  // against its world bounding box, a turned area refused offsets along its long side and let
  // others reach over its corners.
  const std::string area_noun = study_name(*area) ? "the arrival rectangle" : "arrival area '" + area->name + "'";
  for (const auto* k : arriving) {
    const double rad = k->footprint_radius();
    if (a.position_range[0] + rad > 0.5 * area->size[0] || a.position_range[1] + rad > 0.5 * area->size[1])
      return Problem{"arrivals.position_range", "an object of class '" + k->name + "' could arrive (partly) outside " + area_noun +
                                                    " (offset + footprint radius " + fmt(rad) + " m must stay within half its size " +
                                                    fmt(0.5 * area->size[0]) + " x " + fmt(0.5 * area->size[1]) + " m, in its own frame)"};
  }
  // cameras
  std::set<std::string> cams;
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    const auto& cam = s.cameras[i];
    const std::string f = "cameras[" + std::to_string(i) + "]";
    if (cam.name.empty()) return Problem{f + ".name", "must not be empty"};
    if (!cams.insert(cam.name).second) return Problem{f + ".name", "duplicate camera name '" + cam.name + "'"};
    if (cam.pose.has_value() == cam.mount.has_value())
      return Problem{f, "give exactly one of 'pose' (fixed in the world) or 'mount' (on a robot link)"};
  }
  return std::nullopt;
}

const std::set<std::string> kLegacySections{"arrival_rectangle", "container", "crosses"};

// The fields a fixture or a role has beyond those of every kind: a key of another kind is refused
// where it stands (the flat description would read it and ignore it).
// The kind as written, before the reader (an unknown kind is the reader's to refuse).
template <class E>
std::optional<E> kind_in(const YAML::Node& n) {
  if (!n.IsMap() || !n["kind"] || !n["kind"].IsScalar()) return std::nullopt;
  const std::string k = n["kind"].as<std::string>();
  for (const auto& [e, name] : enum_table(E{}))
    if (k == name) return e;
  return std::nullopt;
}

void check_kind_fields(ersa::config::YamlReader& r, const YAML::Node& root) {
  if (const YAML::Node fx = root["fixtures"]; fx && fx.IsSequence())
    for (std::size_t i = 0; i < fx.size(); ++i) {
      const auto kind = kind_in<FixtureKind>(fx[i]);
      if (!kind) continue;
      const auto& own = world::fixture_fields(*kind);
      for (const auto& kv : fx[i]) {
        const std::string key = kv.first.as<std::string>();
        if (key == "name" || key == "kind" || key == "center" || key == "yaw" || key == "colour") continue;
        if (std::find(own.begin(), own.end(), key) == own.end()) {
          std::string list;
          for (const auto& k : own) list += (list.empty() ? "" : ", ") + k;
          r.fail(kv.first.Mark(), "fixtures[" + std::to_string(i) + "]." + key,
                 "a " + std::string(ersa::fields::enum_name(*kind)) + " fixture has no field '" + key + "' (its own: " + list + ")");
        }
      }
    }
  if (const YAML::Node rs = root["roles"]; rs && rs.IsSequence())
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const auto kind = kind_in<RoleKind>(rs[i]);
      if (!kind) continue;
      const RoleKindInfo& info = role_kind(*kind);
      for (const auto& kv : rs[i]) {
        const std::string key = kv.first.as<std::string>();
        if (key == "name" || key == "kind" || key == "fixture") continue;
        if (std::find(info.params.begin(), info.params.end(), key) == info.params.end())
          r.fail(kv.first.Mark(), "roles[" + std::to_string(i) + "]." + key,
                 "a " + std::string(info.name) + " role has no parameter '" + key + "'" + (info.params.empty() ? " (it has none)" : ""));
      }
    }
}

// The older sections into the fixtures and roles they describe.
bool read_legacy_sections(ersa::config::YamlReader& r, const YAML::Node& root, Scenario& s) {
  bool any = false;
  for (const auto& k : kLegacySections) any = any || bool(root[k]);
  if (!any) return false;
  if (root["fixtures"]) {
    for (const auto& k : kLegacySections)
      if (root[k]) r.fail(root[k].Mark(), k, "give the fixtures in `fixtures:` or in the older sections (arrival_rectangle, container, crosses), not both");
  }
  s.fixtures = world::CellConfig::default_fixtures();
  LegacyRectangle rect;
  LegacyContainer cont;
  LegacyCrosses cr;
  if (root["arrival_rectangle"]) r.read_value(root["arrival_rectangle"], "arrival_rectangle", rect, {});
  if (root["container"]) r.read_value(root["container"], "container", cont, {});
  if (root["crosses"]) r.read_value(root["crosses"], "crosses", cr, {});
  FixtureConfig& fr = s.fixture("rectangle");
  fr.center = rect.center, fr.size = rect.size, fr.yaw = rect.yaw, fr.colour = rect.colour;
  FixtureConfig& fc = s.fixture("container");
  fc.center = cont.center, fc.size = cont.inner_size, fc.rim_height = cont.rim_height, fc.wall_thickness = cont.wall_thickness;
  fc.bottom_thickness = cont.bottom_thickness, fc.colour = cont.colour;
  FixtureConfig& fx = s.fixture("crosses");
  fx.positions = cr.positions, fx.mark_size = cr.size, fx.line_width = cr.line_width, fx.occupied = cr.occupied;
  fx.occupied_class = cr.occupied_class, fx.colour = cr.colour;
  if (!root["roles"])
    for (auto& role : s.roles)
      if (role.kind == RoleKind::DipAndReturn && role.fixture == "container") role.depth = cont.dip_depth;
  return true;
}

}  // namespace

std::string indexed_path(const Scenario& s, const std::string& path) {
  const auto dot = path.find('.');
  if (dot == std::string::npos) return path;
  const std::string head = path.substr(0, dot), rest = path.substr(dot + 1);
  auto fixture_index = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < s.fixtures.size(); ++i)
      if (s.fixtures[i].name == name) return int(i);
    return -1;
  };
  auto role_index = [&](auto&& pred) -> int {
    for (std::size_t i = 0; i < s.roles.size(); ++i)
      if (pred(s.roles[i])) return int(i);
    return -1;
  };
  const auto sub = rest.find('.');
  const std::string name = rest.substr(0, sub), tail = sub == std::string::npos ? "" : rest.substr(sub);
  if (head == "fixtures" && fixture_index(name) >= 0) return "fixtures[" + std::to_string(fixture_index(name)) + "]" + tail;
  if (head == "roles") {
    const int r = role_index([&](const RoleConfig& x) { return x.name == name; });
    if (r >= 0) return "roles[" + std::to_string(r) + "]" + tail;
  }
  // The older sections' fields under their new names.
  std::string field = rest;
  const std::string fname = head == "arrival_rectangle" ? "rectangle" : head;
  if (!kLegacySections.count(head) || fixture_index(fname) < 0) return path;
  if (head == "container" && field == "dip_depth") {
    const int r = role_index([](const RoleConfig& x) { return x.kind == RoleKind::DipAndReturn && x.fixture == "container"; });
    return r >= 0 ? "roles[" + std::to_string(r) + "].depth" : path;
  }
  if (head == "container" && field.rfind("inner_size", 0) == 0) field = "size" + field.substr(10);
  if (head == "crosses" && (field == "size" || field.rfind("size[", 0) == 0)) field = "mark_size" + field.substr(4);
  return "fixtures[" + std::to_string(fixture_index(fname)) + "]." + field;
}

std::string check_scenario(const Scenario& s, std::string* field) {
  auto p = find_problem(s);
  if (!p) return "";
  if (field) *field = p->field;
  return p->field + ": " + p->message;
}

bool read_scenario(ersa::config::YamlReader& r, const YAML::Node& root, Scenario& s) {
  for (const auto& k : kLegacySections) r.ignore_top_level_key(k);
  if (root && root.IsMap()) check_kind_fields(r, root);
  r.read(root, s);
  if (s.version != 1) r.fail(r.mark_of("version"), "version", "unsupported version " + std::to_string(s.version) + " (this program reads version 1)");
  if (!root.IsMap()) return false;
  return read_legacy_sections(r, root, s);
}

void check_scenario_or_throw(ersa::config::YamlReader& r, const Scenario& s, bool legacy_sections) {
  t_legacy = legacy_sections ? &s : nullptr;
  auto p = find_problem(s);
  t_legacy = nullptr;
  if (p) r.fail(r.mark_of(p->field), p->field, p->message);
}

ersa::Expected<Scenario> load_scenario_string(const std::string& text, const std::string& file_name) {
  try {
    ersa::config::YamlReader r(file_name);
    r.ignore_top_level_key("system");  // read by the run configuration (study/configuration.hpp)
    Scenario s;
    const bool legacy = read_scenario(r, ersa::config::parse_yaml(text, file_name), s);
    check_scenario_or_throw(r, s, legacy);
    return s;
  } catch (const ersa::config::ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

ersa::Expected<Scenario> load_scenario_file(const std::string& path) {
  try {
    return load_scenario_string(ersa::config::read_text_file(path, "scenario"), path);
  } catch (const ersa::config::ConfigError& e) {
    return ersa::make_error(e.what());
  }
}

std::string scenario_to_yaml(const Scenario& s) { return ersa::config::emit(ersa::config::YamlWriter::write(s)); }

}  // namespace task
