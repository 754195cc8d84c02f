#include "operator/arrival_rectangle.hpp"

#include <cmath>

namespace ersa::op {

Eigen::Vector2d rectangle_local_abs(const world::FixtureConfig& r, const Eigen::Vector3d& p_world) {
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const double dx = p_world.x() - r.center[0], dy = p_world.y() - r.center[1];
  return {std::abs(c * dx + s * dy), std::abs(-s * dx + c * dy)};
}

bool inside_rectangle(const world::FixtureConfig& r, const Eigen::Vector3d& p_world) {
  const Eigen::Vector2d l = rectangle_local_abs(r, p_world);
  return l.x() < 0.5 * r.size[0] && l.y() < 0.5 * r.size[1];
}

std::vector<int> objects_to_take_away(const world::FixtureConfig& r, const std::vector<world::ObjectState>& objects,
                                      const std::string& keep, int held_id) {
  std::vector<int> ids;
  for (const auto& o : objects) {
    const Eigen::Vector3d p = o.X_world_object.translation();
    if (o.class_name != keep && inside_rectangle(r, p) && p.z() < kRestingHeight_m && o.id != held_id) ids.push_back(o.id);
  }
  return ids;
}

}  // namespace ersa::op
