// A fixture: a named, fixed part of the cell the task refers to (an area taped on the table, a
// container or bin, a row of marks). The scenario lists them; the world builds the solid ones
// (fixture_solids) and the cell's drawing draws the same boxes and the tape, so every geometry
// exists once. What a fixture is for (where objects arrive, what goes in, where they are put) is
// the task's (sim/task): the world only simulates them.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "ersa/fields.hpp"

namespace world {

using Vec2 = std::array<double, 2>;
using Vec3 = std::array<double, 3>;
using Rgb = std::array<double, 3>;

enum class FixtureKind { Area, Container, Marks };
constexpr auto enum_table(FixtureKind) {
  return std::array{std::pair{FixtureKind::Area, "area"}, std::pair{FixtureKind::Container, "container"}, std::pair{FixtureKind::Marks, "marks"}};
}

// One flat description for every kind (the fields a kind does not use are refused by the
// scenario reader, docs/formats/scenario.md "Fixtures"). The fixture frame: origin at `center` on
// the table top (z = 0), x turned by `yaw` about world z.
struct FixtureConfig {
  std::string name;
  FixtureKind kind = FixtureKind::Area;
  Vec2 center{0.0, 0.0};
  double yaw = 0.0;
  Vec2 size{0.16, 0.12};          // area: outer extent of the tape; container: inner extent
  double line_width = 0.008;      // area and marks: width of the tape
  double rim_height = 0.10;       // container: top of the walls above the table
  double wall_thickness = 0.01;   // container
  double bottom_thickness = 0.01; // container
  std::vector<Vec2> positions;    // marks: xy of each mark in the fixture frame, in the task's order
  double mark_size = 0.05;        // marks: arm length of a cross
  std::vector<int> occupied;      // marks: indices that carry an object at the start (the task places it)
  std::string occupied_class;     // marks: class of those objects
  Rgb colour{0.05, 0.05, 0.05};
  bool operator==(const FixtureConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("name", name, {.required = true, .doc = "the fixture's name: roles, arrivals and plan places refer to it"});
    v("kind", kind, {.required = true, .doc = "area (tape outline on the table), container (bottom plate and four walls), marks (a row of crosses)"});
    v("center", center, {.unit = "m", .doc = "xy of the fixture frame's origin on the table top"});
    v("yaw", yaw, {.unit = "rad", .min = -3.2, .max = 3.2, .doc = "turn of the fixture frame about world z"});
    // The fields of this kind only (fixture_fields); the format's reference lists them all.
    const bool all = ersa::fields::visits_every_field<V>;
    const bool area = all || kind == FixtureKind::Area, container = all || kind == FixtureKind::Container, marks = all || kind == FixtureKind::Marks;
    if (area || container) v("size", size, {.unit = "m", .min = 0, .min_open = true, .doc = "area: outer extent of the tape along its own x and y; container: inner extent"});
    if (area || marks) v("line_width", line_width, {.unit = "m", .min = 0, .min_open = true, .doc = "area and marks: width of the tape"});
    if (container) {
      v("rim_height", rim_height, {.unit = "m", .min = 0, .min_open = true, .doc = "container: top of the walls above the table"});
      v("wall_thickness", wall_thickness, {.unit = "m", .min = 0, .min_open = true, .doc = "container: wall thickness"});
      v("bottom_thickness", bottom_thickness, {.unit = "m", .min = 0, .min_open = true, .doc = "container: bottom plate thickness"});
    }
    if (marks) {
      v("positions", positions, {.unit = "m", .doc = "marks: xy of each mark in the fixture frame, in the task's order (index 0 first)"});
      v("mark_size", mark_size, {.unit = "m", .min = 0, .min_open = true, .doc = "marks: arm length of a cross"});
      v("occupied", occupied, {.doc = "marks: indices of marks that carry an object at the start"});
      v("occupied_class", occupied_class, {.doc = "marks: class of the objects on the occupied marks"});
    }
    v("colour", colour, {.min = 0, .max = 1, .doc = "RGB"});
  }
};

// The fields each kind reads (besides name, kind, center, yaw, colour); the reader refuses others.
const std::vector<std::string>& fixture_fields(FixtureKind kind);

// X_world_fixture: its frame on the table top.
Eigen::Isometry3d X_world_fixture(const FixtureConfig& f);
// Mark i of a marks fixture in the world (xy; on the table top).
Eigen::Vector2d mark_xy(const FixtureConfig& f, std::size_t i);
// The centre of a container's rim opening in the world (z = rim_height).
Eigen::Vector3d rim_centre(const FixtureConfig& f);
// Whether a world point lies over a container's inner footprint (or inside an area's outline),
// `margin` m beyond its edges (negative: inside them).
bool over_footprint(const FixtureConfig& f, const Eigen::Vector3d& p_world, double margin = 0.0);
// The footprint a fixture covers on the table, as its four world corners (marks: the bounding
// box of its crosses), for the layout checks.
std::array<Eigen::Vector2d, 4> footprint_corners(const FixtureConfig& f);

// A solid box of a fixture: its pose and full extent. Only containers have any: the bottom plate,
// then the walls along y (spanning the corners), then the walls along x.
struct FixtureBox {
  Eigen::Isometry3d X_world_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};
std::vector<FixtureBox> fixture_solids(const FixtureConfig& f);

}  // namespace world
