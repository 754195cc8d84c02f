#include "kinematic_cell_support.hpp"

#include <cmath>

namespace ersa::testing {

KinematicCell::KinematicCell(KinematicCellLayout layout, Pose start) : layout_(std::move(layout)), pose_(start) {}

void KinematicCell::add_static_object(const std::string& cls, double half_height, const Eigen::Vector3d& centre) {
  KinematicObject o;
  o.id = static_cast<int>(objects_.size());
  o.object_class = cls;
  o.half_height = half_height;
  o.X_world_object.translation() = centre;
  o.X_world_pickup = o.X_world_object;
  objects_.push_back(o);
}

void KinematicCell::schedule_arrival(const std::string& cls, double half_height, const Eigen::Vector3d& centre,
                                     double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = centre;
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pending_.push_back({cls, half_height, X});
  update_arrivals();
}

bool KinematicCell::arrival_in_rectangle() const {
  if (current_arrival_ < 0) return false;
  const KinematicObject& o = objects_[current_arrival_];
  if (o.removed) return false;
  // Gone from the rectangle once carried away (placed elsewhere) and released.
  const Eigen::Vector3d p = o.X_world_object.translation();
  return std::abs(p.x() - 0.50) <= 0.09 && std::abs(p.y() - 0.05) <= 0.07;
}

void KinematicCell::update_arrivals() {
  // Attendant: a returned, released dip object is taken away once the gripper is clear of it.
  if (current_arrival_ >= 0) {
    KinematicObject& o = objects_[current_arrival_];
    if (!o.removed && !o.attached && o.object_class == "dip" && o.dipped && o.grasped_once &&
        pose_.X_world_tcp.translation().z() > o.X_world_object.translation().z() + 0.08) {
      o.X_world_final = o.X_world_object;
      o.removed = true;
    }
  }
  if (!arrival_in_rectangle() && !pending_.empty() &&
      (current_arrival_ < 0 || !objects_[current_arrival_].attached)) {
    const Pending p = pending_.front();
    pending_.pop_front();
    KinematicObject o;
    o.id = static_cast<int>(objects_.size());
    o.object_class = p.cls;
    o.half_height = p.half_height;
    o.X_world_object = p.X;
    o.X_world_pickup = p.X;
    objects_.push_back(o);
    current_arrival_ = o.id;
  }
}

void KinematicCell::set_tool(ToolState tool) {
  if (tool == pose_.tool) return;
  pose_.tool = tool;
  if (tool == ToolState::Closed) {
    for (KinematicObject& o : objects_) {
      if (o.removed) continue;
      const Eigen::Vector3d d = pose_.X_world_tcp.inverse() * o.X_world_object.translation();
      if (std::hypot(d.x(), d.y()) < 0.01 && std::abs(d.z()) < 0.015) {
        o.attached = true;
        o.grasped_once = true;
        o.X_tcp_object = pose_.X_world_tcp.inverse() * o.X_world_object;
        break;
      }
    }
  } else {
    for (KinematicObject& o : objects_) {
      if (!o.attached) continue;
      o.attached = false;
      // Drops upright onto the table (or whatever it stands on: the table is all there is).
      const double yaw = yaw_of(o.X_world_object.linear());
      Eigen::Vector3d p = o.X_world_object.translation();
      p.z() = o.half_height;
      o.X_world_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      o.X_world_object.translation() = p;
      if (o.object_class == "place") o.X_world_final = o.X_world_object;
    }
  }
}

MoveOutcome KinematicCell::move_to(const Pose& target) {
  t_ += 1.0;
  pose_.X_world_tcp = target.X_world_tcp;
  for (KinematicObject& o : objects_) {
    if (!o.attached) continue;
    o.X_world_object = pose_.X_world_tcp * o.X_tcp_object;
    const Eigen::Vector3d p = o.X_world_object.translation();
    const bool inside = std::abs(p.x() - layout_.container_centre.x()) < layout_.container_half_inner &&
                        std::abs(p.y() - layout_.container_centre.y()) < layout_.container_half_inner;
    if (inside && p.z() - o.half_height <= layout_.rim_z - layout_.dip_depth) o.dipped = true;
  }
  set_tool(target.tool);
  update_arrivals();
  return MoveOutcome::Reached;
}

void KinematicCell::wait(double seconds) {
  t_ += seconds;
  update_arrivals();
}

PerceptionResult KinematicCell::perceive() {
  PerceptionResult r;
  r.X_world_camera = pose_.X_world_tcp * layout_.X_tcp_camera;
  for (const KinematicObject& o : objects_) {
    if (o.removed || o.attached) continue;
    const Eigen::Vector3d p_camera = r.X_world_camera.inverse() * o.X_world_object.translation();
    const double range = p_camera.norm();
    if (range < layout_.camera_min_range || p_camera.z() <= 0.0) continue;
    if (std::acos(p_camera.z() / range) > layout_.camera_half_fov) continue;
    Detection d;
    d.object_class = o.object_class;
    d.X_world_object = o.X_world_object;
    d.symmetry_angle = o.object_class == "place" ? M_PI / 2 : 0.0;
    r.detections.push_back(d);
  }
  return r;
}

}  // namespace ersa::testing
