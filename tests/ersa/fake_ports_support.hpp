// Minimal RobotPort / PerceptionPort doubles: a robot that reaches every target instantly
// (plus a fixed move time) and a perception that returns a scripted scene.
#pragma once

#include <functional>
#include <vector>

#include "ersa/ports.hpp"

namespace ersa::testing {

class InstantRobot : public RobotPort {
 public:
  explicit InstantRobot(Pose start, double move_time = 1.0) : pose_(start), move_time_(move_time) {}
  Pose current_pose() const override { return pose_; }
  MoveOutcome move_to(const Pose& target) override {
    targets.push_back(target);
    t_ += move_time_;
    if (fail_next) { fail_next = false; return MoveOutcome::Unreachable; }
    pose_ = target;
    return MoveOutcome::Reached;
  }
  double now() const override { return t_; }
  void wait(double s) override { t_ += s; }

  std::vector<Pose> targets;
  bool fail_next = false;

 private:
  Pose pose_;
  double move_time_;
  double t_ = 0.0;
};

class ScriptedPerception : public PerceptionPort {
 public:
  std::function<PerceptionResult()> scene = [] { return PerceptionResult{}; };
  int calls = 0;
  PerceptionResult perceive() override {
    ++calls;
    return scene();
  }
};

inline Detection detection_at(const std::string& cls, double x, double y, double z, double yaw = 0.0,
                              double symmetry = 2.0 * M_PI) {
  Detection d;
  d.object_class = cls;
  d.X_world_object.setIdentity();
  d.X_world_object.translation() << x, y, z;
  d.X_world_object.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  d.symmetry_angle = symmetry;
  return d;
}

}  // namespace ersa::testing
