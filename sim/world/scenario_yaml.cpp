#include "world/scenario_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace world {
namespace {

struct LoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads one document, remembering where each field was so later geometry checks can point at it.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& field, const std::string& msg) const {
    std::ostringstream os;
    os << file_;
    if (!m.is_null()) os << ":" << m.line + 1 << ":" << m.column + 1;
    os << ": " << (field.empty() ? std::string() : field + ": ") << msg;
    throw LoadError(os.str());
  }

  // The mark of `field` or of its nearest parent that appeared in the file.
  YAML::Mark mark_of(std::string field) const {
    while (true) {
      auto it = marks_.find(field);
      if (it != marks_.end()) return it->second;
      auto cut = field.find_last_of(".[");
      if (cut == std::string::npos) break;
      field = field.substr(0, cut);
    }
    auto it = marks_.find("");
    return it == marks_.end() ? YAML::Mark::null_mark() : it->second;
  }

  void remember(const std::string& field, const YAML::Node& n) { marks_[field] = n.Mark(); }

  // A map section: every key must be one of those read through it (checked in finish()).
  class Map {
   public:
    Map(Reader& r, const YAML::Node& n, std::string path) : r_(r), n_(n), path_(std::move(path)) {
      if (!n.IsMap()) r_.fail(n.Mark(), path_.empty() ? "(top level)" : path_, "expected a map");
      r_.remember(path_, n);
    }
    std::string sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    YAML::Node child(const std::string& key) {
      used_.insert(key);
      YAML::Node c = n_[key];
      if (c) r_.remember(sub(key), c);
      return c;
    }
    bool has(const std::string& key) const { return bool(n_[key]); }
    void finish() const {
      for (auto it = n_.begin(); it != n_.end(); ++it) {
        const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
        if (!used_.count(k)) r_.fail(it->first.Mark(), sub(k), "unknown key");
      }
    }
    template <class T>
    void get(const std::string& key, T& out) {
      YAML::Node c = child(key);
      if (c) r_.read(c, sub(key), out);
    }

   private:
    Reader& r_;
    YAML::Node n_;
    std::string path_;
    std::set<std::string> used_;
  };

  void read(const YAML::Node& n, const std::string& f, double& out) {
    if (!n.IsScalar()) fail(n.Mark(), f, "expected a number");
    try {
      out = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n.Mark(), f, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(out)) fail(n.Mark(), f, "expected a finite number");
  }
  void read(const YAML::Node& n, const std::string& f, int& out) {
    if (!n.IsScalar()) fail(n.Mark(), f, "expected an integer");
    try {
      out = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n.Mark(), f, "expected an integer, got '" + n.Scalar() + "'");
    }
  }
  void read(const YAML::Node& n, const std::string& f, std::uint64_t& out) {
    if (!n.IsScalar()) fail(n.Mark(), f, "expected a non-negative integer");
    try {
      if (!n.Scalar().empty() && n.Scalar()[0] == '-') throw YAML::Exception(n.Mark(), "negative");
      out = n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(n.Mark(), f, "expected a non-negative integer, got '" + n.Scalar() + "'");
    }
  }
  void read(const YAML::Node& n, const std::string& f, bool& out) {
    if (!n.IsScalar()) fail(n.Mark(), f, "expected true or false");
    try {
      out = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n.Mark(), f, "expected true or false, got '" + n.Scalar() + "'");
    }
  }
  void read(const YAML::Node& n, const std::string& f, std::string& out) {
    if (!n.IsScalar()) fail(n.Mark(), f, "expected a string");
    out = n.Scalar();
  }
  template <std::size_t N>
  void read(const YAML::Node& n, const std::string& f, std::array<double, N>& out) {
    if (!n.IsSequence() || n.size() != N)
      fail(n.Mark(), f, "expected a list of " + std::to_string(N) + " numbers");
    for (std::size_t i = 0; i < N; ++i) read(n[i], f + "[" + std::to_string(i) + "]", out[i]);
  }
  template <class T>
  void read(const YAML::Node& n, const std::string& f, std::vector<T>& out) {
    if (!n.IsSequence()) fail(n.Mark(), f, "expected a list");
    out.assign(n.size(), T{});
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string fi = f + "[" + std::to_string(i) + "]";
      remember(fi, n[i]);
      read(n[i], fi, out[i]);
    }
  }
  void read(const YAML::Node& n, const std::string& f, PoseConfig& out) {
    Map m(*this, n, f);
    m.get("xyz", out.xyz);
    m.get("rpy", out.rpy);
    m.finish();
  }
  void read(const YAML::Node& n, const std::string& f, Shape& out) {
    std::string s;
    read(n, f, s);
    if (s == "box") out = Shape::Box;
    else if (s == "cylinder") out = Shape::Cylinder;
    else fail(n.Mark(), f, "expected 'box' or 'cylinder', got '" + s + "'");
  }
  void read(const YAML::Node& n, const std::string& f, Role& out) {
    std::string s;
    read(n, f, s);
    if (s == "dip") out = Role::Dip;
    else if (s == "place") out = Role::Place;
    else fail(n.Mark(), f, "expected 'dip' or 'place', got '" + s + "'");
  }
  void read(const YAML::Node& n, const std::string& f, ArrivalsConfig::Mode& out) {
    std::string s;
    read(n, f, s);
    if (s == "list") out = ArrivalsConfig::Mode::List;
    else if (s == "random") out = ArrivalsConfig::Mode::Random;
    else fail(n.Mark(), f, "expected 'list' or 'random', got '" + s + "'");
  }
  void read(const YAML::Node& n, const std::string& f, SymmetryConfig& out) {
    Map m(*this, n, f);
    m.get("continuous", out.continuous);
    m.get("period", out.period);
    m.finish();
  }
  void read(const YAML::Node& n, const std::string& f, ObjectClassConfig& c) {
    Map m(*this, n, f);
    if (!m.has("name")) fail(n.Mark(), f, "missing 'name'");
    m.get("name", c.name);
    m.get("role", c.role);
    m.get("shape", c.shape);
    // Shape-dependent default size so a class may give only its shape.
    c.size = c.shape == Shape::Box ? std::vector<double>{0.04, 0.04, 0.04} : std::vector<double>{0.04, 0.06};
    m.get("size", c.size);
    m.get("mass", c.mass);
    m.get("colour", c.colour);
    m.get("friction", c.friction);
    if (c.shape == Shape::Cylinder) c.symmetry = {true, 0.0};
    m.get("symmetry", c.symmetry);
    m.finish();
  }
  void read(const YAML::Node& n, const std::string& f, CameraConfig& c) {
    Map m(*this, n, f);
    if (!m.has("name")) fail(n.Mark(), f, "missing 'name'");
    m.get("name", c.name);
    m.get("width", c.width);
    m.get("height", c.height);
    m.get("fx", c.fx);
    m.get("fy", c.fy);
    m.get("cx", c.cx);
    m.get("cy", c.cy);
    if (m.has("pose") == m.has("mount"))
      fail(n.Mark(), f, "give exactly one of 'pose' (fixed in the world) or 'mount' (on a robot link)");
    if (m.has("pose")) {
      c.pose = PoseConfig{};
      m.get("pose", *c.pose);
    } else {
      YAML::Node mn = m.child("mount");
      Map mm(*this, mn, f + ".mount");
      if (!mm.has("link")) fail(mn.Mark(), f + ".mount", "missing 'link'");
      mm.get("link", c.mount_link);
      mm.get("pose", c.pose_in_link);
      mm.finish();
    }
    m.finish();
  }

  Scenario read_scenario(const YAML::Node& root) {
    Scenario s;
    Map m(*this, root, "");
    m.get("version", s.version);
    if (s.version != 1) fail(mark_of("version"), "version", "unsupported version " + std::to_string(s.version) + " (this program reads version 1)");
    m.get("name", s.name);
    m.get("random_seed", s.random_seed);
    if (auto n = m.child("table")) {
      Map t(*this, n, "table");
      t.get("center", s.table.center);
      t.get("size", s.table.size);
      t.get("thickness", s.table.thickness);
      t.get("friction", s.table.friction);
      t.get("colour", s.table.colour);
      t.finish();
    }
    if (auto n = m.child("robot")) {
      Map t(*this, n, "robot");
      t.get("urdf", s.robot.urdf);
      t.get("base", s.robot.base);
      t.get("initial_q", s.robot.initial_q);
      t.get("pad_friction", s.robot.pad_friction);
      t.get("link_friction", s.robot.link_friction);
      t.get("grip_force", s.robot.grip_force);
      t.get("finger_speed", s.robot.finger_speed);
      t.finish();
    }
    if (auto n = m.child("arrival_rectangle")) {
      Map t(*this, n, "arrival_rectangle");
      t.get("center", s.arrival_rectangle.center);
      t.get("size", s.arrival_rectangle.size);
      t.get("colour", s.arrival_rectangle.colour);
      t.finish();
    }
    if (auto n = m.child("container")) {
      Map t(*this, n, "container");
      t.get("center", s.container.center);
      t.get("inner_size", s.container.inner_size);
      t.get("rim_height", s.container.rim_height);
      t.get("wall_thickness", s.container.wall_thickness);
      t.get("bottom_thickness", s.container.bottom_thickness);
      t.get("dip_depth", s.container.dip_depth);
      t.get("colour", s.container.colour);
      t.finish();
    }
    if (auto n = m.child("crosses")) {
      Map t(*this, n, "crosses");
      t.get("positions", s.crosses.positions);
      t.get("size", s.crosses.size);
      t.get("line_width", s.crosses.line_width);
      t.get("occupied", s.crosses.occupied);
      t.get("occupied_class", s.crosses.occupied_class);
      t.get("colour", s.crosses.colour);
      t.finish();
    }
    m.get("object_classes", s.object_classes);
    if (auto n = m.child("arrivals")) {
      Map t(*this, n, "arrivals");
      t.get("mode", s.arrivals.mode);
      t.get("sequence", s.arrivals.sequence);
      t.get("seed", s.arrivals.seed);
      t.get("count", s.arrivals.count);
      t.get("position_range", s.arrivals.position_range);
      t.get("yaw_range", s.arrivals.yaw_range);
      t.get("first_delay", s.arrivals.first_delay);
      t.get("delay", s.arrivals.delay);
      t.finish();
    }
    if (auto n = m.child("attendant")) {
      Map t(*this, n, "attendant");
      t.get("remove_returned_dip", s.attendant.remove_returned_dip);
      t.get("gripper_clear_distance", s.attendant.gripper_clear_distance);
      t.get("lift_height", s.attendant.lift_height);
      t.get("settle_time", s.attendant.settle_time);
      t.get("rest_speed", s.attendant.rest_speed);
      t.finish();
    }
    if (auto n = m.child("physics")) {
      Map t(*this, n, "physics");
      t.get("dt", s.physics.dt);
      t.get("solver_iterations", s.physics.solver_iterations);
      t.get("erp2", s.physics.erp2);
      t.get("friction_erp", s.physics.friction_erp);
      t.get("collision_margin", s.physics.collision_margin);
      t.get("restitution", s.physics.restitution);
      t.get("rolling_friction", s.physics.rolling_friction);
      t.get("spinning_friction", s.physics.spinning_friction);
      t.get("warm_starting", s.physics.warm_starting);
      t.get("friction_anchors", s.physics.friction_anchors);
      t.get("gravity", s.physics.gravity);
      t.get("object_sleeping", s.physics.object_sleeping);
      t.get("sleep_linear_speed", s.physics.sleep_linear_speed);
      t.get("sleep_angular_speed", s.physics.sleep_angular_speed);
      t.get("skip_quiet", s.physics.skip_quiet);
      t.get("quiet_joint_speed", s.physics.quiet_joint_speed);
      t.get("quiet_object_speed", s.physics.quiet_object_speed);
      t.get("quiet_time", s.physics.quiet_time);
      t.finish();
    }
    m.get("cameras", s.cameras);
    m.finish();
    return s;
  }

 private:
  std::string file_;
  std::map<std::string, YAML::Mark> marks_;
};

// ---- semantic checks -------------------------------------------------------------------------

struct Box2 {
  double x0, y0, x1, y1;
  bool inside(const Box2& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
  bool overlaps(const Box2& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};
Box2 box_around(const Vec2& c, double hx, double hy) { return {c[0] - hx, c[1] - hy, c[0] + hx, c[1] + hy}; }

struct Problem {
  std::string field, message;
};

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::optional<Problem> find_problem(const Scenario& s) {
  auto colour_ok = [](const Rgb& c) { return std::all_of(c.begin(), c.end(), [](double v) { return v >= 0 && v <= 1; }); };
  // table
  if (s.table.size[0] <= 0 || s.table.size[1] <= 0) return Problem{"table.size", "must be positive"};
  if (s.table.thickness <= 0) return Problem{"table.thickness", "must be positive"};
  if (s.table.friction < 0) return Problem{"table.friction", "must not be negative"};
  if (!colour_ok(s.table.colour)) return Problem{"table.colour", "components must lie in [0, 1]"};
  const Box2 table = box_around(s.table.center, 0.5 * s.table.size[0], 0.5 * s.table.size[1]);
  // robot
  if (s.robot.urdf.empty()) return Problem{"robot.urdf", "must not be empty"};
  if (s.robot.initial_q.size() != 7) return Problem{"robot.initial_q", "expected 7 joint angles, got " + std::to_string(s.robot.initial_q.size())};
  if (!box_around({s.robot.base.xyz[0], s.robot.base.xyz[1]}, 0, 0).inside(table))
    return Problem{"robot.base", "the robot base lies off the table"};
  if (s.robot.grip_force < 1 || s.robot.grip_force > 235) return Problem{"robot.grip_force", "must lie in [1, 235] N (2F-85 range is 20-235 N)"};
  if (s.robot.finger_speed <= 0 || s.robot.finger_speed > 0.15) return Problem{"robot.finger_speed", "must lie in (0, 0.15] m/s"};
  if (s.robot.pad_friction < 0) return Problem{"robot.pad_friction", "must not be negative"};
  if (s.robot.link_friction < 0) return Problem{"robot.link_friction", "must not be negative"};
  // rectangle
  const auto& r = s.arrival_rectangle;
  if (r.size[0] <= 0 || r.size[1] <= 0) return Problem{"arrival_rectangle.size", "must be positive"};
  const Box2 rect = box_around(r.center, 0.5 * r.size[0], 0.5 * r.size[1]);
  if (!rect.inside(table)) return Problem{"arrival_rectangle", "the arrival rectangle lies (partly) off the table"};
  if (!colour_ok(r.colour)) return Problem{"arrival_rectangle.colour", "components must lie in [0, 1]"};
  // container
  const auto& c = s.container;
  if (c.inner_size[0] <= 0 || c.inner_size[1] <= 0) return Problem{"container.inner_size", "must be positive"};
  if (c.wall_thickness <= 0) return Problem{"container.wall_thickness", "must be positive"};
  if (c.bottom_thickness <= 0) return Problem{"container.bottom_thickness", "must be positive"};
  if (c.rim_height <= c.bottom_thickness) return Problem{"container.rim_height", "must exceed the bottom thickness"};
  if (c.dip_depth <= 0 || c.dip_depth >= c.rim_height - c.bottom_thickness)
    return Problem{"container.dip_depth", "must lie between 0 and the inner depth (" + fmt(c.rim_height - c.bottom_thickness) + " m)"};
  const Box2 cont = box_around(c.center, 0.5 * c.inner_size[0] + c.wall_thickness, 0.5 * c.inner_size[1] + c.wall_thickness);
  if (!cont.inside(table)) return Problem{"container", "the container lies (partly) off the table"};
  if (cont.overlaps(rect)) return Problem{"container", "the container overlaps the arrival rectangle"};
  if (!colour_ok(c.colour)) return Problem{"container.colour", "components must lie in [0, 1]"};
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
    for (double v : k.size)
      if (v <= 0 || v > 0.085) return Problem{f + ".size", "sizes must lie in (0, 0.085] m (the gripper stroke)"};
    if (k.mass <= 0) return Problem{f + ".mass", "must be positive"};
    if (k.friction < 0) return Problem{f + ".friction", "must not be negative"};
    if (!colour_ok(k.colour)) return Problem{f + ".colour", "components must lie in [0, 1]"};
    if (!k.symmetry.continuous && !(k.symmetry.period > 0 && k.symmetry.period <= 2 * M_PI + 1e-9))
      return Problem{f + ".symmetry.period", "must lie in (0, 2 pi] when the symmetry is not continuous"};
  }
  // crosses
  const auto& x = s.crosses;
  if (x.size <= 0) return Problem{"crosses.size", "must be positive"};
  if (x.line_width <= 0 || x.line_width >= x.size) return Problem{"crosses.line_width", "must lie in (0, size)"};
  for (std::size_t i = 0; i < x.positions.size(); ++i) {
    const Box2 b = box_around(x.positions[i], 0.5 * x.size, 0.5 * x.size);
    const std::string f = "crosses.positions[" + std::to_string(i) + "]";
    if (!b.inside(table)) return Problem{f, "cross " + std::to_string(i) + " lies off the table"};
    if (b.overlaps(rect)) return Problem{f, "cross " + std::to_string(i) + " overlaps the arrival rectangle"};
    if (b.overlaps(cont)) return Problem{f, "cross " + std::to_string(i) + " overlaps the container"};
  }
  std::set<int> occ;
  for (std::size_t i = 0; i < x.occupied.size(); ++i) {
    const int k = x.occupied[i];
    const std::string f = "crosses.occupied[" + std::to_string(i) + "]";
    if (k < 0 || k >= int(x.positions.size())) return Problem{f, "no cross with index " + std::to_string(k) + " (there are " + std::to_string(x.positions.size()) + ")"};
    if (!occ.insert(k).second) return Problem{f, "cross " + std::to_string(k) + " listed twice"};
  }
  if (!x.occupied.empty() && !s.find_class(x.occupied_class))
    return Problem{"crosses.occupied_class", "unknown object class '" + x.occupied_class + "'"};
  // arrivals
  const auto& a = s.arrivals;
  if (a.position_range[0] < 0 || a.position_range[1] < 0) return Problem{"arrivals.position_range", "must not be negative"};
  if (a.yaw_range[0] > a.yaw_range[1]) return Problem{"arrivals.yaw_range", "the minimum exceeds the maximum"};
  if (a.first_delay < 0) return Problem{"arrivals.first_delay", "must not be negative"};
  if (a.delay < 0) return Problem{"arrivals.delay", "must not be negative"};
  std::vector<const ObjectClassConfig*> arriving;
  if (a.mode == ArrivalsConfig::Mode::List) {
    for (std::size_t i = 0; i < a.sequence.size(); ++i) {
      const auto* k = s.find_class(a.sequence[i]);
      if (!k) return Problem{"arrivals.sequence[" + std::to_string(i) + "]", "unknown object class '" + a.sequence[i] + "'"};
      arriving.push_back(k);
    }
  } else {
    if (a.count < 0) return Problem{"arrivals.count", "must not be negative"};
    for (const auto& k : s.object_classes) arriving.push_back(&k);
  }
  for (const auto* k : arriving) {
    const double rad = k->footprint_radius();
    const Box2 reach = box_around(r.center, a.position_range[0] + rad, a.position_range[1] + rad);
    if (!reach.inside(rect))
      return Problem{"arrivals.position_range", "an object of class '" + k->name + "' could arrive (partly) outside the arrival rectangle"};
  }
  // attendant
  if (s.attendant.gripper_clear_distance < 0) return Problem{"attendant.gripper_clear_distance", "must not be negative"};
  if (s.attendant.lift_height <= 0) return Problem{"attendant.lift_height", "must be positive"};
  if (s.attendant.settle_time < 0) return Problem{"attendant.settle_time", "must not be negative"};
  if (s.attendant.rest_speed <= 0) return Problem{"attendant.rest_speed", "must be positive"};
  // physics
  const auto& p = s.physics;
  if (p.dt <= 0 || p.dt > 0.01) return Problem{"physics.dt", "must lie in (0, 0.01] s"};
  if (p.solver_iterations < 1 || p.solver_iterations > 1000) return Problem{"physics.solver_iterations", "must lie in [1, 1000]"};
  if (p.erp2 < 0 || p.erp2 > 1) return Problem{"physics.erp2", "must lie in [0, 1]"};
  if (p.friction_erp < 0 || p.friction_erp > 1) return Problem{"physics.friction_erp", "must lie in [0, 1]"};
  if (p.collision_margin <= 0 || p.collision_margin > 0.01)
    return Problem{"physics.collision_margin", "must lie in (0, 0.01] m (Bullet's 0.04 m default is far too large for a gripper)"};
  if (p.restitution < 0 || p.restitution > 1) return Problem{"physics.restitution", "must lie in [0, 1]"};
  if (p.rolling_friction < 0) return Problem{"physics.rolling_friction", "must not be negative"};
  if (p.spinning_friction < 0) return Problem{"physics.spinning_friction", "must not be negative"};
  if (p.sleep_linear_speed < 0) return Problem{"physics.sleep_linear_speed", "must not be negative"};
  if (p.sleep_angular_speed < 0) return Problem{"physics.sleep_angular_speed", "must not be negative"};
  if (p.quiet_joint_speed < 0) return Problem{"physics.quiet_joint_speed", "must not be negative"};
  if (p.quiet_object_speed < 0) return Problem{"physics.quiet_object_speed", "must not be negative"};
  if (p.quiet_time < 0) return Problem{"physics.quiet_time", "must not be negative"};
  // cameras
  std::set<std::string> cams;
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    const auto& cam = s.cameras[i];
    const std::string f = "cameras[" + std::to_string(i) + "]";
    if (cam.name.empty()) return Problem{f + ".name", "must not be empty"};
    if (!cams.insert(cam.name).second) return Problem{f + ".name", "duplicate camera name '" + cam.name + "'"};
    if (cam.width <= 0 || cam.height <= 0) return Problem{f, "width and height must be positive"};
    if (cam.fx <= 0 || cam.fy <= 0) return Problem{f, "fx and fy must be positive"};
    if (cam.pose.has_value() == !cam.mount_link.empty()) return Problem{f, "give exactly one of 'pose' or 'mount'"};
  }
  return std::nullopt;
}

// ---- writer --------------------------------------------------------------------------------

std::string num(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest form that reads back exactly
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

void put(YAML::Emitter& e, const std::string& key, double v) { e << YAML::Key << key << YAML::Value << num(v); }
template <std::size_t N>
void put(YAML::Emitter& e, const std::string& key, const std::array<double, N>& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << num(x);
  e << YAML::EndSeq;
}
void put(YAML::Emitter& e, const std::string& key, const std::vector<double>& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << num(x);
  e << YAML::EndSeq;
}
void put_pose(YAML::Emitter& e, const std::string& key, const PoseConfig& p) {
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  put(e, "xyz", p.xyz);
  put(e, "rpy", p.rpy);
  e << YAML::EndMap;
}

}  // namespace

std::string check_scenario(const Scenario& s, std::string* field) {
  auto p = find_problem(s);
  if (!p) return "";
  if (field) *field = p->field;
  return p->field + ": " + p->message;
}

ersa::Expected<Scenario> load_scenario_string(const std::string& text, const std::string& file_name) {
  Reader r(file_name);
  try {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      r.fail(e.mark, "", "YAML syntax error: " + e.msg);
    }
    if (!root || root.IsNull()) r.fail(YAML::Mark::null_mark(), "", "empty scenario file");
    Scenario s = r.read_scenario(root);
    if (auto p = find_problem(s)) r.fail(r.mark_of(p->field), p->field, p->message);
    return s;
  } catch (const LoadError& e) {
    return ersa::make_error(e.what());
  }
}

ersa::Expected<Scenario> load_scenario_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return ersa::make_error(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_scenario_string(ss.str(), path);
}

std::string scenario_to_yaml(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "version" << YAML::Value << s.version;
  e << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "random_seed" << YAML::Value << s.random_seed;

  e << YAML::Key << "table" << YAML::Value << YAML::BeginMap;
  put(e, "center", s.table.center);
  put(e, "size", s.table.size);
  put(e, "thickness", s.table.thickness);
  put(e, "friction", s.table.friction);
  put(e, "colour", s.table.colour);
  e << YAML::EndMap;

  e << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "urdf" << YAML::Value << s.robot.urdf;
  put_pose(e, "base", s.robot.base);
  put(e, "initial_q", s.robot.initial_q);
  put(e, "pad_friction", s.robot.pad_friction);
  put(e, "link_friction", s.robot.link_friction);
  put(e, "grip_force", s.robot.grip_force);
  put(e, "finger_speed", s.robot.finger_speed);
  e << YAML::EndMap;

  e << YAML::Key << "arrival_rectangle" << YAML::Value << YAML::BeginMap;
  put(e, "center", s.arrival_rectangle.center);
  put(e, "size", s.arrival_rectangle.size);
  put(e, "colour", s.arrival_rectangle.colour);
  e << YAML::EndMap;

  const auto& c = s.container;
  e << YAML::Key << "container" << YAML::Value << YAML::BeginMap;
  put(e, "center", c.center);
  put(e, "inner_size", c.inner_size);
  put(e, "rim_height", c.rim_height);
  put(e, "wall_thickness", c.wall_thickness);
  put(e, "bottom_thickness", c.bottom_thickness);
  put(e, "dip_depth", c.dip_depth);
  put(e, "colour", c.colour);
  e << YAML::EndMap;

  e << YAML::Key << "crosses" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "positions" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.crosses.positions) e << YAML::Flow << YAML::BeginSeq << num(p[0]) << num(p[1]) << YAML::EndSeq;
  e << YAML::EndSeq;
  put(e, "size", s.crosses.size);
  put(e, "line_width", s.crosses.line_width);
  e << YAML::Key << "occupied" << YAML::Value << YAML::Flow << s.crosses.occupied;
  e << YAML::Key << "occupied_class" << YAML::Value << s.crosses.occupied_class;
  put(e, "colour", s.crosses.colour);
  e << YAML::EndMap;

  e << YAML::Key << "object_classes" << YAML::Value << YAML::BeginSeq;
  for (const auto& k : s.object_classes) {
    e << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << k.name;
    e << YAML::Key << "role" << YAML::Value << to_string(k.role);
    e << YAML::Key << "shape" << YAML::Value << to_string(k.shape);
    put(e, "size", k.size);
    put(e, "mass", k.mass);
    put(e, "colour", k.colour);
    put(e, "friction", k.friction);
    e << YAML::Key << "symmetry" << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "continuous" << YAML::Value << k.symmetry.continuous;
    put(e, "period", k.symmetry.period);
    e << YAML::EndMap;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;

  const auto& a = s.arrivals;
  e << YAML::Key << "arrivals" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mode" << YAML::Value << (a.mode == ArrivalsConfig::Mode::List ? "list" : "random");
  e << YAML::Key << "sequence" << YAML::Value << YAML::Flow << a.sequence;
  e << YAML::Key << "seed" << YAML::Value << a.seed;
  e << YAML::Key << "count" << YAML::Value << a.count;
  put(e, "position_range", a.position_range);
  put(e, "yaw_range", a.yaw_range);
  put(e, "first_delay", a.first_delay);
  put(e, "delay", a.delay);
  e << YAML::EndMap;

  const auto& t = s.attendant;
  e << YAML::Key << "attendant" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "remove_returned_dip" << YAML::Value << t.remove_returned_dip;
  put(e, "gripper_clear_distance", t.gripper_clear_distance);
  put(e, "lift_height", t.lift_height);
  put(e, "settle_time", t.settle_time);
  put(e, "rest_speed", t.rest_speed);
  e << YAML::EndMap;

  const auto& p = s.physics;
  e << YAML::Key << "physics" << YAML::Value << YAML::BeginMap;
  put(e, "dt", p.dt);
  e << YAML::Key << "solver_iterations" << YAML::Value << p.solver_iterations;
  put(e, "erp2", p.erp2);
  put(e, "friction_erp", p.friction_erp);
  put(e, "collision_margin", p.collision_margin);
  put(e, "restitution", p.restitution);
  put(e, "rolling_friction", p.rolling_friction);
  put(e, "spinning_friction", p.spinning_friction);
  e << YAML::Key << "warm_starting" << YAML::Value << p.warm_starting;
  e << YAML::Key << "friction_anchors" << YAML::Value << p.friction_anchors;
  put(e, "gravity", p.gravity);
  e << YAML::Key << "object_sleeping" << YAML::Value << p.object_sleeping;
  put(e, "sleep_linear_speed", p.sleep_linear_speed);
  put(e, "sleep_angular_speed", p.sleep_angular_speed);
  e << YAML::Key << "skip_quiet" << YAML::Value << p.skip_quiet;
  put(e, "quiet_joint_speed", p.quiet_joint_speed);
  put(e, "quiet_object_speed", p.quiet_object_speed);
  put(e, "quiet_time", p.quiet_time);
  e << YAML::EndMap;

  e << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const auto& cam : s.cameras) {
    e << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << cam.name;
    e << YAML::Key << "width" << YAML::Value << cam.width;
    e << YAML::Key << "height" << YAML::Value << cam.height;
    put(e, "fx", cam.fx);
    put(e, "fy", cam.fy);
    put(e, "cx", cam.cx);
    put(e, "cy", cam.cy);
    if (cam.pose) {
      put_pose(e, "pose", *cam.pose);
    } else {
      e << YAML::Key << "mount" << YAML::Value << YAML::BeginMap;
      e << YAML::Key << "link" << YAML::Value << cam.mount_link;
      put_pose(e, "pose", cam.pose_in_link);
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace world
