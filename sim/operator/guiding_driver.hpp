// Runs the cell while the hand guides the arm: one physics step per dt with the hand's wrench,
// and a joint-state sample every `sample_period` (what a robot's state stream gives the engine).
#pragma once

#include <functional>
#include <optional>

#include "operator/hand.hpp"
#include "robot/robot_data.hpp"
#include "robot/robot_model.hpp"
#include "world/world.hpp"

namespace ersa::op {

class GuidingDriver {
 public:
  using SampleFn = std::function<void(const world::World&)>;
  GuidingDriver(world::World& world, Hand& hand, double sample_period = 0.005);

  // Steps until the world's time reaches t_end (hand following `path`; null: hands off),
  // calling on_sample after every sample-period-th step.
  void run_until(double t_end, const HandPath* path, const SampleFn& on_sample);
  int steps_per_sample() const { return k_; }

 private:
  world::World& world_;
  Hand& hand_;
  int k_ = 5;
  long counter_ = 0;
};

// The TCP pose of joint angles q in the world (the engine computes it from the joint stream).
class TcpKinematics {
 public:
  TcpKinematics(const robot::RobotModel& model, const Eigen::Isometry3d& X_world_base);
  Eigen::Isometry3d X_world_tcp(const robot::Vector7d& q);

 private:
  const robot::RobotModel& model_;
  robot::RobotData data_;
  Eigen::Isometry3d X_world_base_;
};

// Joint angles with the TCP at p (gripper down, heading yaw), elbow up, nearest a working posture
// in front of the robot (+x); empty when unreachable.
std::optional<robot::Vector7d> guiding_posture(const robot::RobotModel& model, const Eigen::Isometry3d& X_world_base,
                                               const Eigen::Vector3d& p_world_tcp, double yaw = 0.0);

// The hand target that holds the arm where it is (gripper heading from the TCP's x axis).
HandTarget target_at(const Eigen::Isometry3d& X_world_tcp);

}  // namespace ersa::op
