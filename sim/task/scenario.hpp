// The scenario: the cell the world simulates (world::CellConfig: table, robot, fixtures, object
// classes, physics, cameras) and the task done in it: the roles (what counts as done for an
// object of each class, roles.hpp), the arrivals and the attendant. One YAML file
// (docs/formats/scenario.md, docs/tasks.md); scenario_yaml.hpp reads and writes it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ersa/fields.hpp"
#include "task/roles.hpp"
#include "world/scenario.hpp"

namespace task {

using world::Vec2;

struct ArrivalsConfig {
  enum class Mode { List, Random };
  friend constexpr auto enum_table(Mode) { return std::array{std::pair{Mode::List, "list"}, std::pair{Mode::Random, "random"}}; }
  std::string area = "rectangle";  // the area fixture objects arrive in
  Mode mode = Mode::List;
  std::vector<std::string> sequence{"dip", "place", "dip", "place"};  // Mode::List
  std::uint64_t seed = 1;        // Mode::Random: classes drawn uniformly from the object classes
  int count = 4;                 // Mode::Random
  Vec2 position_range{0.02, 0.02};  // half-widths of the uniform offset from the arrival area's centre
  Vec2 yaw_range{-0.3, 0.3};        // radians
  double first_delay = 0.5;      // s after the start until the first object appears
  double delay = 1.0;            // s the area must have been clear before the next object
  bool operator==(const ArrivalsConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("area", area, {.doc = "name of the area fixture objects arrive in"});
    v("mode", mode, {.doc = "list: the classes of `sequence` in order; random: `count` classes drawn with `seed`"});
    v("sequence", sequence, {.doc = "classes in order of arrival (mode list)"});
    v("seed", seed, {.doc = "random stream of the classes and poses (mode random)"});
    v("count", count, {.min = 0, .max = 10000, .doc = "number of arrivals (mode random)"});
    v("position_range", position_range, {.unit = "m", .min = 0, .doc = "half-widths of the uniform offset from the arrival area's centre, in its own frame"});
    v("yaw_range", yaw_range, {.unit = "rad", .doc = "[min, max] yaw of an arriving object"});
    v("first_delay", first_delay, {.unit = "s", .min = 0, .doc = "time from the start until the first object appears"});
    v("delay", delay, {.unit = "s", .min = 0, .doc = "time the arrival area must have been clear before the next object"});
  }
};

struct AttendantConfig {
  bool remove_returned_dip = true;  // take an object of a returning role (dip_and_return) away once put back
  double gripper_clear_distance = 0.08;  // m from the TCP to the object before it is taken away
  double lift_height = 0.02;     // an object counts as picked once it rose this far above its rest
  double settle_time = 0.3;      // s the returned object must rest before it is taken away
  double rest_speed = 0.005;     // m/s below which an object counts as at rest
  bool operator==(const AttendantConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("remove_returned_dip", remove_returned_dip, {.doc = "take an object of a returning role (dip_and_return) away once it was put back and released"});
    v("gripper_clear_distance", gripper_clear_distance, {.unit = "m", .min = 0, .doc = "distance of the TCP from the object before it is taken away"});
    v("lift_height", lift_height, {.unit = "m", .min = 0, .min_open = true, .doc = "an object counts as picked once it rose this far above its rest"});
    v("settle_time", settle_time, {.unit = "s", .min = 0, .doc = "time a returned object must rest before it is taken away"});
    v("rest_speed", rest_speed, {.unit = "m/s", .min = 0, .min_open = true, .doc = "below this an object counts as at rest"});
  }
};

struct Scenario : world::CellConfig {
  std::vector<RoleConfig> roles = default_roles();
  ArrivalsConfig arrivals;
  AttendantConfig attendant;
  bool operator==(const Scenario&) const = default;
  template <class V>
  void describe(V& v) {
    world::CellConfig::describe(v, [this](V& vv) {
      vv("roles", roles, {.doc = "what the task does with the objects of each role (registered kinds with their fixture)"});
      vv("arrivals", arrivals, {.doc = "which objects arrive when, and where"});
      vv("attendant", attendant, {.doc = "the simulated person who takes returned objects away"});
    });
  }
  static std::vector<RoleConfig> default_roles();
  const RoleConfig* find_role(const std::string& name) const;
  // The role of a class (nullptr: unknown class or role; a checked scenario has none).
  const RoleConfig* role_of_class(const std::string& class_name) const;
  // The fixture objects arrive in (arrivals.area).
  const world::FixtureConfig& arrival_area() const { return fixture(arrivals.area); }
};

}  // namespace task
