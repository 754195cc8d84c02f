// The operator's hand on the gravity-compensated arm (docs/operator.md): a spring-damper wrench on
// a grip point of the flange body that pulls the grip point towards where the hand path wants it
// (force) and turns the tool towards the wanted orientation (torque; twists are a torque about the
// flange axis). The arm is in guiding mode; the engine only ever sees the resulting joint states.
#pragma once

#include <Eigen/Geometry>

#include "operator/hand_path.hpp"

namespace world {
class World;
}

namespace ersa::op {

struct HandConfig {
  double stiffness = 3000.0;       // N/m, a firm grip (human arm stiffness 300-3000 N/m)
  double damping = 60.0;           // N s/m on the grip point's velocity error
  double rot_stiffness = 120.0;    // N m/rad, wrist holding the tool's orientation (slow big joints need it)
  double rot_damping = 0.4;        // N m s/rad
  double max_force = 150.0;        // N, what a standing person pushes with one hand
  double max_torque = 25.0;        // N m
  // Grip point in the TCP frame: on the gripper housing, 12 cm up from the fingertips.
  Eigen::Vector3d p_tcp_grip{0.0, 0.0, -0.12};
  // The other hand keeps the elbow up: a force on the elbow tangential to its swivel circle
  // about the shoulder-wrist line (the arm's null space), towards the highest swivel angle.
  // Without it the redundant arm's elbow wanders under guiding until a joint hits its limit.
  double elbow_stiffness = 25.0;   // N per rad of swivel error
  double elbow_damping = 15.0;     // N s/m on the elbow's swivel velocity
  double elbow_max_force = 20.0;   // N
};

class Hand {
 public:
  explicit Hand(const HandConfig& config = {}) : cfg_(config) {}

  // Let go / grip again: the next apply() starts without velocity history.
  void release() { have_prev_ = have_elbow_prev_ = false; }

  // Applies the wrench for the world's state now towards `target` (velocity from target_prev,
  // dt before). Call before each world.step().
  void apply(world::World& world, const HandTarget& target, const HandTarget& target_prev);
  // Convenience: target from the path at the world's time, then one physics step.
  void step(world::World& world, const HandPath& path);

  const Eigen::Vector3d& last_force() const { return f_; }
  const Eigen::Vector3d& last_torque() const { return tau_; }
  const HandConfig& config() const { return cfg_; }

 private:
  HandConfig cfg_;
  bool have_prev_ = false;
  Eigen::Vector3d p_prev_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_prev_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d f_ = Eigen::Vector3d::Zero(), tau_ = Eigen::Vector3d::Zero();
  int elbow_body_ = -2;
  bool have_elbow_prev_ = false;
  Eigen::Vector3d elbow_prev_ = Eigen::Vector3d::Zero();
  void apply_elbow(world::World& world);
};

}  // namespace ersa::op
