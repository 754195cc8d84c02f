#include "world/scenario.hpp"
#include "data/data_dir.hpp"

#include <cmath>
#include <filesystem>

namespace world {

double ObjectClassConfig::footprint_radius() const {
  if (shape == Shape::Cylinder) return 0.5 * size[0];
  return 0.5 * std::hypot(size[0], size[1]);
}

std::vector<ObjectClassConfig> Scenario::default_object_classes() {
  ObjectClassConfig dip;
  dip.name = "dip";
  dip.role = Role::Dip;
  dip.shape = Shape::Cylinder;
  dip.size = {0.04, 0.06};
  dip.mass = 0.08;
  dip.colour = {0.85, 0.10, 0.10};
  dip.friction = 0.8;
  dip.symmetry.continuous = true;
  dip.symmetry.period = 0.0;

  ObjectClassConfig place;
  place.name = "place";
  place.role = Role::Place;
  place.shape = Shape::Box;
  place.size = {0.04, 0.04, 0.04};
  place.mass = 0.06;
  place.colour = {0.10, 0.20, 0.90};
  place.friction = 0.8;
  place.symmetry.continuous = false;
  place.symmetry.period = 0.5 * 3.14159265358979323846;
  return {dip, place};
}

const ObjectClassConfig* Scenario::find_class(const std::string& n) const {
  for (const auto& c : object_classes)
    if (c.name == n) return &c;
  return nullptr;
}

std::string to_string(Shape s) { return s == Shape::Box ? "box" : "cylinder"; }
std::string to_string(Role r) { return r == Role::Dip ? "dip" : "place"; }

std::string resolve_urdf_path(const Scenario& s) {
  std::filesystem::path p(s.robot.urdf);
  if (p.is_absolute()) return p.string();
  return ersa::data::path((std::filesystem::path("assets") / p).string());
}

}  // namespace world
