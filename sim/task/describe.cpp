#include "task/describe.hpp"

#include <iomanip>
#include <sstream>

namespace task {
namespace {
std::string xy(const world::Vec2& v) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << "(" << v[0] << ", " << v[1] << ")";
  return o.str();
}
std::string m(double v) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3) << v << " m";
  return o.str();
}
}  // namespace

std::string describe_task(const Scenario& s) {
  std::ostringstream o;
  o << "scenario '" << s.name << "': " << s.fixtures.size() << " fixtures, " << s.roles.size() << " roles, " << s.object_classes.size()
    << " object classes\n\nfixtures:\n";
  for (const auto& f : s.fixtures) {
    o << "  " << std::left << std::setw(14) << f.name << std::setw(10) << ersa::fields::enum_name(f.kind) << " at " << xy(f.center);
    if (f.yaw != 0.0) o << " turned " << f.yaw << " rad";
    switch (f.kind) {
      case world::FixtureKind::Area: o << ", " << m(f.size[0]) << " x " << m(f.size[1]); break;
      case world::FixtureKind::Container:
        o << ", inside " << m(f.size[0]) << " x " << m(f.size[1]) << ", rim " << m(f.rim_height);
        break;
      case world::FixtureKind::Marks:
        o << ", " << f.positions.size() << " marks";
        if (!f.occupied.empty()) {
          o << " (" << f.occupied.size() << " carry a " << f.occupied_class << " object at the start)";
        }
        break;
    }
    if (f.name == s.arrivals.area) o << "; objects arrive here";
    o << "\n";
  }
  o << "\nroles:\n";
  for (const auto& r : s.roles) {
    const RoleKindInfo& k = role_kind(r.kind);
    std::string classes;
    for (const auto& c : s.object_classes)
      if (c.role == r.name) classes += (classes.empty() ? "" : ", ") + c.name;
    o << "  " << r.name << ": " << k.name << " with fixture " << r.fixture;
    if (r.kind == RoleKind::DipAndReturn) o << ", depth " << m(r.depth);
    if (r.kind == RoleKind::DeliverInto) o << (r.take_away ? ", emptied by the attendant" : ", kept in the fixture");
    o << "; classes: " << (classes.empty() ? "none" : classes) << "\n";
    o << "    done when: " << k.judge << "\n    attendant: " << k.attendant << "\n";
  }
  o << "\narrivals: " << (s.arrivals.mode == ArrivalsConfig::Mode::List ? "list of " + std::to_string(s.arrivals.sequence.size())
                                                                          : std::to_string(s.arrivals.count) + " drawn at random")
    << " in '" << s.arrivals.area << "'\n";
  return o.str();
}

std::string describe_role_kinds() {
  std::ostringstream o;
  o << "registered role kinds:\n";
  for (const auto& k : role_kinds()) {
    o << "  " << k.name << " (fixture: " << ersa::fields::enum_name(k.fixture_kind) << "; parameters:";
    if (k.params.empty()) o << " none";
    for (const auto& p : k.params) o << " " << p;
    o << ")\n    done when: " << k.judge << "\n    attendant: " << k.attendant << "\n";
  }
  return o.str();
}

}  // namespace task
