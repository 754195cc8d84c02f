#include "operator/guiding_driver.hpp"

#include <cmath>

#include "robot/inverse_kinematics.hpp"
#include "robot/kinematics.hpp"

namespace ersa::op {

GuidingDriver::GuidingDriver(world::World& world, Hand& hand, double sample_period)
    : world_(world), hand_(hand), k_(std::max(1, static_cast<int>(std::lround(sample_period / world.dt())))) {}

void GuidingDriver::run_until(double t_end, const HandPath* path, const SampleFn& on_sample) {
  const double eps = 0.25 * world_.dt();
  while (world_.time() + eps < t_end) {
    if (path) {
      hand_.step(world_, *path);
    } else {
      world_.step();
    }
    if (++counter_ % k_ == 0 && on_sample) on_sample(world_);
  }
}

TcpKinematics::TcpKinematics(const robot::RobotModel& model, const Eigen::Isometry3d& X_world_base)
    : model_(model), data_(model), X_world_base_(X_world_base) {}

Eigen::Isometry3d TcpKinematics::X_world_tcp(const robot::Vector7d& q) {
  return X_world_base_ * robot::X_base_tcp(model_, data_, q);
}

std::optional<robot::Vector7d> guiding_posture(const robot::RobotModel& model, const Eigen::Isometry3d& X_world_base,
                                               const Eigen::Vector3d& p, double yaw) {
  robot::RobotData data(model);
  HandTarget h;
  h.yaw = yaw;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = h.R_world_tcp();
  X.translation() = p;
  robot::Vector7d seed;
  seed << 0.0, -0.5, 0.0, 1.4, 0.0, -1.24, 0.0;  // elbow up, reaching towards +x
  auto ik = robot::solve_ik(model, data, X_world_base.inverse() * X, seed);
  if (!ik.ok()) return std::nullopt;
  return ik.q;
}

HandTarget target_at(const Eigen::Isometry3d& X) {
  HandTarget h;
  h.p_world_tcp = X.translation();
  h.yaw = std::atan2(X.linear()(1, 0), X.linear()(0, 0));
  h.twist = 0.0;
  return h;
}

}  // namespace ersa::op
