// Scripted pick-and-place moves shared by the world tests.
#pragma once

#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include "world/controllers/motion.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace world::test {

// The study cell as its scenario file gives it (the task's sections ride along; a World reads
// only its cell).
using Scenario = ::task::Scenario;
inline Scenario study_scenario() {
  auto s = ::task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

// Gripper pointing down (tool z = world -z), pads closing along world y rotated by yaw.
inline Eigen::Isometry3d down(const Eigen::Vector3d& p, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())).toRotationMatrix();
  X.translation() = p;
  return X;
}

// Height of the TCP above the table when grasping an object of this class resting on it: the
// pads (+-18.75 mm about the TCP) stay clear of the table.
inline double grasp_height(const ObjectClassConfig& c) { return std::max(0.5 * c.height(), 0.025); }

inline MoveResult go(World& w, const Eigen::Isometry3d& X, double tcp_speed = 0.0) {
  MoveOptions o;
  o.max_tcp_speed = tcp_speed;
  return move_to(w, X, o);
}

// The arm let go in guiding mode: how far the TCP moves in `seconds` (joint friction must hold
// what the gravity compensation does not know, e.g. a held object).
inline double guided_rest_drift(World& w, double seconds) {
  w.arm_guiding();
  const Eigen::Vector3d p_left = w.X_world_tcp().translation();
  w.step_for(seconds);
  return (w.X_world_tcp().translation() - p_left).norm();
}

// Pick object `id` (resting on the table) and lift it to `lift_z`. Returns true when held.
inline bool pick(World& w, int id, double lift_z = 0.20) {
  auto o = w.object(id);
  if (!o) return false;
  const auto* cls = w.cell().find_class(o->class_name);
  const Eigen::Vector3d p = o->X_world_object.translation();
  const double yaw = std::atan2(o->X_world_object.linear()(1, 0), o->X_world_object.linear()(0, 0));
  const double fold = cls->symmetry.continuous ? 0.0 : std::remainder(yaw, cls->symmetry.period);
  actuate_gripper(w, false, 1.5);
  if (go(w, down({p.x(), p.y(), lift_z}, fold)).status != MoveStatus::Reached) return false;
  if (go(w, down({p.x(), p.y(), grasp_height(*cls)}, fold), 0.2).status != MoveStatus::Reached) return false;
  if (!actuate_gripper(w, true, 2.0)) return false;
  if (go(w, down({p.x(), p.y(), lift_z}, fold), 0.3).status != MoveStatus::Reached) return false;
  return w.held_object() == id;
}

// Put the held object down with its centre at xy (yaw of the gripper kept), open, retreat.
inline bool put_down(World& w, double x, double y, double retreat_z = 0.20) {
  const int id = w.held_object();
  if (id < 0) return false;
  const auto* cls = w.cell().find_class(w.object(id)->class_name);
  const Eigen::Matrix3d R = w.X_world_tcp().linear();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  // Joint-space motions do not keep the TCP height between the end poses: transfer high.
  X.translation() = w.X_world_tcp().translation();
  X.translation().z() = 0.35;
  if (go(w, X).status != MoveStatus::Reached) return false;
  X.translation() = Eigen::Vector3d(x, y, 0.35);
  if (go(w, X).status != MoveStatus::Reached) return false;
  X.translation().z() = retreat_z;
  if (auto r = go(w, X); r.status != MoveStatus::Reached) {
    ADD_FAILURE() << "put_down: to above the target: " << to_string(r.status) << " " << r.message;
    return false;
  }
  // Down to 1 mm above the resting height, then release.
  X.translation().z() = grasp_height(*cls) + 0.001;
  if (auto r = go(w, X, 0.2); r.status != MoveStatus::Reached) {
    ADD_FAILURE() << "put_down: down: " << to_string(r.status) << " " << r.message << " err " << r.position_error
                  << " tcp " << w.X_world_tcp().translation().transpose() << " obj " << w.object(id)->X_world_object.translation().transpose();
    for (const auto& c : w.contacts()) ADD_FAILURE() << "contact body " << c.robot_body << " other " << int(c.other) << " obj " << c.object_id << " f " << c.normal_force << " pad " << c.pad;
    return false;
  }
  actuate_gripper(w, false, 1.5);
  X.translation().z() = retreat_z;
  return go(w, X, 0.3).status == MoveStatus::Reached;
}

}  // namespace world::test
