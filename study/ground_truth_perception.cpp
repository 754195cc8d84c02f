#include "study/ground_truth_perception.hpp"

#include <cmath>

#include "world/world.hpp"

namespace study {

GroundTruthPerception::GroundTruthPerception(const world::World& world, GroundTruthPerceptionConfig config)
    : world_(world), cfg_(std::move(config)) {}

ersa::PerceptionResult GroundTruthPerception::perceive() {
  ersa::PerceptionResult out;
  out.X_world_camera = world_.X_world_link_bullet(cfg_.camera_link);
  const Eigen::Isometry3d X_camera_world = out.X_world_camera.inverse();
  const int held = world_.held_object();
  for (const auto& o : world_.objects()) {
    if (o.id == held) continue;
    const auto* cls = world_.cell().find_class(o.class_name);
    if (!cls) continue;
    const Eigen::Vector3d p = o.X_world_object.translation();
    if (p.z() > 0.5 * cls->height() + cfg_.max_height_above_rest) continue;
    const double tilt = std::acos(std::clamp(o.X_world_object.linear()(2, 2), -1.0, 1.0));
    if (tilt > cfg_.max_tilt) continue;
    const Eigen::Vector3d pc = X_camera_world * p;
    if (pc.z() <= 0.05) continue;
    const double u = cfg_.fx * pc.x() / pc.z() + cfg_.cx, v = cfg_.fy * pc.y() / pc.z() + cfg_.cy;
    const double m = cfg_.border_margin_px;
    if (u < m || v < m || u > cfg_.width - m || v > cfg_.height - m) continue;
    ersa::Detection d;
    d.object_class = o.class_name;
    d.symmetry_angle = cls->symmetry_angle();
    // Upright pose at the object's centre, yaw folded into [-symmetry/2, symmetry/2) as the detector does.
    double yaw = std::atan2(o.X_world_object.linear()(1, 0), o.X_world_object.linear()(0, 0));
    if (d.symmetry_angle <= 0.0) yaw = 0.0;
    else if (d.symmetry_angle < 2 * M_PI - 1e-9) yaw -= d.symmetry_angle * std::floor(yaw / d.symmetry_angle + 0.5);
    d.X_world_object = Eigen::Isometry3d::Identity();
    d.X_world_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    d.X_world_object.translation() = p;
    out.detections.push_back(d);
  }
  return out;
}

}  // namespace study
