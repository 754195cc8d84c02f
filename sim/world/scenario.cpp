#include "world/scenario.hpp"
#include "data/data_dir.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace world {

// The study cell: the arrival rectangle, the four crosses (right to left) and the green container.
// Drawn in this order; only the container is solid.
std::vector<FixtureConfig> CellConfig::default_fixtures() {
  FixtureConfig rectangle;
  rectangle.name = "rectangle";
  rectangle.kind = FixtureKind::Area;
  rectangle.center = {0.50, 0.05};
  rectangle.size = {0.16, 0.12};
  FixtureConfig crosses;
  crosses.name = "crosses";
  crosses.kind = FixtureKind::Marks;
  crosses.positions = {{0.30, -0.30}, {0.30, -0.40}, {0.30, -0.50}, {0.30, -0.60}};
  crosses.mark_size = 0.05;
  crosses.line_width = 0.005;
  crosses.occupied_class = "place";
  FixtureConfig container;
  container.name = "container";
  container.kind = FixtureKind::Container;
  container.center = {0.35, 0.40};
  container.size = {0.14, 0.14};
  container.colour = {0.10, 0.65, 0.20};
  return {rectangle, crosses, container};
}

std::vector<ObjectClassConfig> CellConfig::default_object_classes() {
  std::vector<ObjectClassConfig> classes;
  for (const ersa::ObjectClass& c : ersa::study_object_classes()) {
    ObjectClassConfig k;
    static_cast<ersa::ObjectClass&>(k) = c;
    k.role = c.name;  // the study's classes are named after their roles
    classes.push_back(k);
  }
  return classes;
}

const ObjectClassConfig* CellConfig::find_class(const std::string& n) const {
  for (const auto& c : object_classes)
    if (c.name == n) return &c;
  return nullptr;
}

const FixtureConfig* CellConfig::find_fixture(const std::string& n) const {
  for (const auto& f : fixtures)
    if (f.name == n) return &f;
  return nullptr;
}

const FixtureConfig& CellConfig::fixture(const std::string& n) const {
  if (const auto* f = find_fixture(n)) return *f;
  throw std::out_of_range("scenario '" + name + "' has no fixture '" + n + "'");
}

FixtureConfig& CellConfig::fixture(const std::string& n) {
  return const_cast<FixtureConfig&>(static_cast<const CellConfig&>(*this).fixture(n));
}

std::string to_string(Shape s) { return s == Shape::Box ? "box" : "cylinder"; }

std::string resolve_urdf_path(const CellConfig& s) {
  std::filesystem::path p(s.robot.urdf);
  if (p.is_absolute()) return p.string();
  return ersa::data::path((std::filesystem::path("assets") / p).string());
}

}  // namespace world
