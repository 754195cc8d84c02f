#include "ersa/input.hpp"

#include <cmath>

namespace ersa {
namespace {

double bearing_angle(const ConeRegion& cone, const Eigen::Vector3d& p_camera) {
  const double r = p_camera.norm();
  if (r <= 0.0) return M_PI;
  const double c = std::clamp(cone.bearing_camera.normalized().dot(p_camera / r), -1.0, 1.0);
  return std::acos(c);
}

}  // namespace

bool in_region(const AcceptanceRegion& region, const Eigen::Isometry3d& X_world_camera,
               const Eigen::Vector3d& p_world) {
  if (const auto* cone = std::get_if<ConeRegion>(&region)) {
    const Eigen::Vector3d p_camera = X_world_camera.inverse() * p_world;
    const double r = p_camera.norm();
    return r >= cone->range_min && r <= cone->range_max && bearing_angle(*cone, p_camera) <= cone->half_angle;
  }
  const auto& box = std::get<WorldBoxRegion>(region);
  return (p_world.array() >= box.min_world.array()).all() && (p_world.array() <= box.max_world.array()).all();
}

double region_score(const AcceptanceRegion& region, const Eigen::Isometry3d& X_world_camera,
                    const Eigen::Vector3d& p_world) {
  if (const auto* cone = std::get_if<ConeRegion>(&region)) {
    return bearing_angle(*cone, X_world_camera.inverse() * p_world);
  }
  const auto& box = std::get<WorldBoxRegion>(region);
  return (p_world - 0.5 * (box.min_world + box.max_world)).norm();
}

}  // namespace ersa
