#include "task/scenario.hpp"

namespace task {

// The study's two roles: dip objects into the container and back, place objects on the first free
// cross from the right.
std::vector<RoleConfig> Scenario::default_roles() {
  RoleConfig dip;
  dip.name = "dip";
  dip.kind = RoleKind::DipAndReturn;
  dip.fixture = "container";
  RoleConfig place;
  place.name = "place";
  place.kind = RoleKind::PlaceOnFirstFree;
  place.fixture = "crosses";
  return {dip, place};
}

const RoleConfig* Scenario::find_role(const std::string& n) const {
  for (const auto& r : roles)
    if (r.name == n) return &r;
  return nullptr;
}

const RoleConfig* Scenario::role_of_class(const std::string& class_name) const {
  const auto* cls = find_class(class_name);
  return cls ? find_role(cls->role) : nullptr;
}

}  // namespace task
