// The scenario's older sections for the study cell's three fixtures: `arrival_rectangle`,
// `container` (with `dip_depth`, now the dip role's `depth`) and `crosses`. A file that has them
// (and no `fixtures:`) is read as the fixtures `rectangle`, `container` and `crosses` and the roles
// `dip` and `place`; errors in them name these sections, as before (docs/formats/scenario.md).
#pragma once

#include <string>
#include <vector>

#include "ersa/fields.hpp"
#include "world/fixture.hpp"

namespace task {

using world::Rgb;
using world::Vec2;

struct LegacyRectangle {
  Vec2 center{0.50, 0.05};
  Vec2 size{0.16, 0.12};         // along the rectangle's own x and y
  double yaw = 0.0;              // rad about world z (layouts with a turned rectangle)
  Rgb colour{0.05, 0.05, 0.05};
  bool operator==(const LegacyRectangle&) const = default;
  template <class V>
  void describe(V& v) {
    v("center", center, {.unit = "m", .doc = "xy of the rectangle's centre"});
    v("size", size, {.unit = "m", .min = 0, .min_open = true, .doc = "extent along the rectangle's own x and y"});
    v("yaw", yaw, {.unit = "rad", .min = -3.2, .max = 3.2, .doc = "turn about world z"});
    v("colour", colour, {.min = 0, .max = 1, .doc = "RGB of the outline"});
  }
};

struct LegacyContainer {
  Vec2 center{0.35, 0.40};
  Vec2 inner_size{0.14, 0.14};
  double rim_height = 0.10;      // top of the walls above the table
  double wall_thickness = 0.01;
  double bottom_thickness = 0.01;
  double dip_depth = 0.03;       // how far below the rim an object's bottom must go to count as dipped
  Rgb colour{0.10, 0.65, 0.20};
  bool operator==(const LegacyContainer&) const = default;
  template <class V>
  void describe(V& v) {
    v("center", center, {.unit = "m", .doc = "xy of the container's centre"});
    v("inner_size", inner_size, {.unit = "m", .min = 0, .min_open = true, .doc = "inner extent along x and y"});
    v("rim_height", rim_height, {.unit = "m", .min = 0, .min_open = true, .doc = "top of the walls above the table"});
    v("wall_thickness", wall_thickness, {.unit = "m", .min = 0, .min_open = true, .doc = "wall thickness"});
    v("bottom_thickness", bottom_thickness, {.unit = "m", .min = 0, .min_open = true, .doc = "bottom thickness"});
    v("dip_depth", dip_depth, {.unit = "m", .min = 0, .min_open = true, .doc = "how far below the rim an object's bottom must go to count as dipped"});
    v("colour", colour, {.min = 0, .max = 1, .doc = "RGB"});
  }
};

struct LegacyCrosses {
  // Listed from right to left (the operator's right is +y): index 0 is the rightmost cross.
  std::vector<Vec2> positions{{0.30, -0.30}, {0.30, -0.40}, {0.30, -0.50}, {0.30, -0.60}};
  double size = 0.05;            // arm length of the cross
  double line_width = 0.005;
  std::vector<int> occupied;     // indices of crosses that carry a place-class object at the start
  std::string occupied_class = "place";
  Rgb colour{0.05, 0.05, 0.05};
  bool operator==(const LegacyCrosses&) const = default;
  template <class V>
  void describe(V& v) {
    v("positions", positions, {.unit = "m", .doc = "xy of each cross, right to left (index 0 is the rightmost)"});
    v("size", size, {.unit = "m", .min = 0, .min_open = true, .doc = "arm length of a cross"});
    v("line_width", line_width, {.unit = "m", .min = 0, .min_open = true, .doc = "line width of a cross"});
    v("occupied", occupied, {.doc = "indices of crosses that carry an object at the start"});
    v("occupied_class", occupied_class, {.doc = "class of the objects on the occupied crosses"});
    v("colour", colour, {.min = 0, .max = 1, .doc = "RGB"});
  }
};

}  // namespace task
