#include "task/roles.hpp"

namespace task {

const std::vector<RoleKindInfo>& role_kinds() {
  static const std::vector<RoleKindInfo> kinds{
      {RoleKind::DipAndReturn, "dip_and_return", world::FixtureKind::Container, {"depth"},
       "grasped; while held its bottom went `depth` below the fixture's rim inside its inner footprint; at the end at rest, upright, "
       "released within the checker's dip tolerances of where it was picked up",
       "takes it away once it rests where it was picked up and the gripper is clear", true, false},
      {RoleKind::PlaceOnFirstFree, "place_on_first_free", world::FixtureKind::Marks, {},
       "at rest, upright, released, its centre within the checker's place tolerance (xy) of the fixture's first mark (in the "
       "fixture's order) that was free when it was released; with no free mark it is not counted",
       "leaves it", false, true},
      {RoleKind::DeliverInto, "deliver_into", world::FixtureKind::Container, {"take_away"},
       "grasped, released, at rest inside the fixture (its centre over the inner footprint, below the rim); it may lie on its side",
       "with take_away (the default) takes it out of the fixture once it rests there and the gripper is clear, so the next "
       "one does not land on it", false, false},
  };
  return kinds;
}

const RoleKindInfo& role_kind(RoleKind k) {
  for (const auto& i : role_kinds())
    if (i.kind == k) return i;
  return role_kinds().front();
}

const RoleKindInfo* find_role_kind(std::string_view name) {
  for (const auto& i : role_kinds())
    if (i.name == name) return &i;
  return nullptr;
}

}  // namespace task
