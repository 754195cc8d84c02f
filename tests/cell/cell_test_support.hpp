// Shared set-up of the cell tests: the study scenario's world, the observation pose, one renderer.
#pragma once

#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "render/renderer.hpp"
#include "robot/inverse_kinematics.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace ersa::cell::test {

inline task::Scenario study_scenario() {
  auto s = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  if (!s) throw std::runtime_error(s.error().message);
  return *s;
}

inline std::unique_ptr<world::World> make_world(const task::Scenario& s = study_scenario()) {
  auto w = world::World::create(s);
  if (!w) throw std::runtime_error(w.error().message);
  return std::move(*w);
}

// One OSMesa context per test binary.
inline std::shared_ptr<render::Renderer> renderer() {
  static auto r = std::make_shared<render::Renderer>();
  return r;
}

inline std::string output_dir(const std::string& sub) { return std::string(ERSA_TEST_OUTPUT_DIR) + "/" + sub; }

inline Eigen::Isometry3d at(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// Gripper pointing down as the reference program teaches it (scenarios/programs/
// make_dip_or_place.py: R = Rx(pi), TCP x = world x, so the camera is on the operator's side).
// `yaw` turns the gripper about world z (pi: camera on the robot's side of the TCP).
inline Eigen::Isometry3d tcp_down(const Eigen::Vector3d& p, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())).toRotationMatrix();
  X.translation() = p;
  return X;
}

// Puts the arm (teleported, at rest) where the TCP is at X_world_tcp; fails the test if IK fails.
inline bool put_tcp(world::World& w, const Eigen::Isometry3d& X_world_tcp) {
  robot::RobotData data(w.robot_model());
  const auto ik = robot::solve_ik(w.robot_model(), data, w.X_world_base().inverse() * X_world_tcp, w.q());
  if (!ik.ok()) {
    ADD_FAILURE() << "IK: " << ik.message();
    return false;
  }
  w.reset_arm(ik.q);
  return true;
}

inline const Eigen::Vector3d kObservation(0.50, 0.05, 0.50);

}  // namespace ersa::cell::test
