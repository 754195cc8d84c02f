// Roles: what the task does with an object, by class. A role is one of the registered rule kinds
// (role_kinds()) with its parameters, above all the fixture it refers to. A kind says what counts
// as done for an object (the task checker judges it, study/task_checker.cpp), what the attendant
// does afterwards (arrivals.cpp), what a participant checks after a step (the virtual operator)
// and which fields the run report fills (study/run_report.hpp). docs/tasks.md lists the kinds.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "ersa/fields.hpp"
#include "world/fixture.hpp"

namespace task {

enum class RoleKind { DipAndReturn, PlaceOnFirstFree, DeliverInto };
constexpr auto enum_table(RoleKind) {
  return std::array{std::pair{RoleKind::DipAndReturn, "dip_and_return"}, std::pair{RoleKind::PlaceOnFirstFree, "place_on_first_free"},
                    std::pair{RoleKind::DeliverInto, "deliver_into"}};
}

struct RoleConfig {
  std::string name;
  RoleKind kind = RoleKind::PlaceOnFirstFree;
  std::string fixture;           // the container (dip_and_return, deliver_into) or the marks (place_on_first_free)
  double depth = 0.03;           // dip_and_return: how far below the rim the object's bottom must go
  bool take_away = true;         // deliver_into: the attendant empties the fixture (takes a delivered object away once it rests)
  bool operator==(const RoleConfig&) const = default;
  template <class V>
  void describe(V& v) {
    v("name", name, {.required = true, .doc = "the role's name (object classes name it in `role`)"});
    v("kind", kind, {.required = true, .doc = "the rule kind: dip_and_return, place_on_first_free, deliver_into (docs/tasks.md)"});
    v("fixture", fixture, {.required = true, .doc = "the fixture the rule refers to (a container, or marks for place_on_first_free)"});
    if (ersa::fields::visits_every_field<V> || kind == RoleKind::DipAndReturn)
      v("depth", depth, {.unit = "m", .min = 0, .min_open = true, .doc = "dip_and_return: how far below the rim the object's bottom must go"});
    if (ersa::fields::visits_every_field<V> || kind == RoleKind::DeliverInto)
      v("take_away", take_away, {.doc = "deliver_into: the attendant takes a delivered object away once it rests in the fixture and the gripper is clear (the bin is emptied)"});
  }
};

// A registered rule kind: its name, the kind of fixture it needs, its parameters, and the
// properties the attendant and the participant read.
struct RoleKindInfo {
  RoleKind kind;
  std::string_view name;
  world::FixtureKind fixture_kind;
  std::vector<std::string> params;  // fields besides name, kind and fixture
  std::string_view judge;           // what counts as done (docs, `ersa config`)
  std::string_view attendant;       // what the attendant does afterwards
  // The object goes back to where it was picked up: while it is away the arrival area stays
  // reserved, and once it is back the attendant takes it away (attendant.remove_returned_dip).
  bool returns_to_pickup = false;
  // Judged against the first free mark: with none free the object is not counted.
  bool first_free_mark = false;
};
const std::vector<RoleKindInfo>& role_kinds();
const RoleKindInfo& role_kind(RoleKind k);
const RoleKindInfo* find_role_kind(std::string_view name);

}  // namespace task
