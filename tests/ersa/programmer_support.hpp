// A tiny kinematic cell for programmer tests: a robot that reaches every target at once (the
// operator guides it with guide_to), objects that a closing gripper picks up when the TCP is
// near them, and a wrist camera that reports the objects inside its field of view.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ersa/ports.hpp"

namespace ersa::testing {

inline Eigen::Isometry3d tcp_down(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() << x, y, z;
  return X;
}

struct CellObject {
  std::string object_class;
  Eigen::Isometry3d X_world_object = Eigen::Isometry3d::Identity();
  double symmetry_angle = 2.0 * M_PI;
  bool held = false;
  bool partial = false;
  Eigen::Isometry3d X_tcp_object = Eigen::Isometry3d::Identity();
};

class MiniCell : public RobotPort, public PerceptionPort {
 public:
  explicit MiniCell(const Eigen::Isometry3d& X_world_tcp, ToolState tool = ToolState::Open) {
    pose_.X_world_tcp = X_world_tcp;
    pose_.tool = tool;
    // Camera mount as in assets/robot/lwr4_2f85.urdf (and make_dip_or_place.py): 60 mm along
    // TCP x, 50 mm behind the TCP, yawed +90 deg about the TCP z axis.
    X_tcp_camera.setIdentity();
    X_tcp_camera.translation() << 0.06, 0.0, -0.05;
    X_tcp_camera.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }

  // --- RobotPort
  Pose current_pose() const override { return pose_; }
  MoveOutcome move_to(const Pose& target) override {
    targets.push_back(target);
    t_ += 1.0;
    if (fail_next) {
      fail_next = false;
      return MoveOutcome::Unreachable;
    }
    const ToolState before = pose_.tool;
    set_tcp(target.X_world_tcp);
    pose_.tool = target.tool;
    if (before == ToolState::Open && target.tool == ToolState::Closed) grasp();
    if (before == ToolState::Closed && target.tool == ToolState::Open)
      for (auto& o : objects)
        if (o.held) {
          o.held = false;
          if (on_release) on_release(o);
        }
    return MoveOutcome::Reached;
  }
  double now() const override { return t_; }
  void wait(double s) override { t_ += s; }

  // --- PerceptionPort
  PerceptionResult perceive() override {
    ++perceptions;
    PerceptionResult r;
    r.X_world_camera = pose_.X_world_tcp * X_tcp_camera;
    const Eigen::Isometry3d inv = r.X_world_camera.inverse();
    for (const auto& o : objects) {
      if (o.held) continue;
      const Eigen::Vector3d p = inv * o.X_world_object.translation();
      if (p.z() <= 0 || std::acos(p.normalized().z()) > fov_half_angle) continue;
      Detection d;
      d.object_class = o.object_class;
      d.X_world_object = o.X_world_object;
      d.symmetry_angle = o.symmetry_angle;
      d.partial = o.partial;
      r.detections.push_back(d);
    }
    return r;
  }

  // --- the operator and the researcher
  void guide_to(const Eigen::Isometry3d& X) { set_tcp(X); t_ += 1.0; }
  CellObject& add(const std::string& cls, double x, double y, double z, double yaw = 0.0, double symmetry = 2 * M_PI) {
    CellObject o;
    o.object_class = cls;
    o.X_world_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    o.X_world_object.translation() << x, y, z;
    o.symmetry_angle = symmetry;
    objects.push_back(o);
    return objects.back();
  }
  void clear() { objects.clear(); }

  Eigen::Isometry3d X_tcp_camera;
  double fov_half_angle = 25.0 * M_PI / 180.0;
  double grasp_radius = 0.02;
  std::vector<CellObject> objects;
  std::vector<Pose> targets;
  bool fail_next = false;
  std::function<void(CellObject&)> on_release;  // the researcher's reaction to a release
  int perceptions = 0;

 private:
  void set_tcp(const Eigen::Isometry3d& X) {
    pose_.X_world_tcp = X;
    for (auto& o : objects)
      if (o.held) o.X_world_object = X * o.X_tcp_object;
  }
  void grasp() {
    for (auto& o : objects) {
      if ((o.X_world_object.translation() - pose_.X_world_tcp.translation()).norm() > grasp_radius) continue;
      o.held = true;
      o.X_tcp_object = pose_.X_world_tcp.inverse() * o.X_world_object;
    }
  }

  Pose pose_;
  double t_ = 0.0;
};

}  // namespace ersa::testing
