#include "operator/hand.hpp"

#include <algorithm>
#include <cmath>


#include "ersa/stage_clock.hpp"
#include "world/world.hpp"

namespace ersa::op {
namespace {
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}
Eigen::Vector3d clamp_norm(const Eigen::Vector3d& v, double m) {
  const double n = v.norm();
  return n > m ? Eigen::Vector3d(v * (m / n)) : v;
}
}  // namespace

void Hand::apply(world::World& world, const HandTarget& target, const HandTarget& target_prev) {
  stage::Scope stage(stage::Stage::Operator);
  const double dt = world.dt();
  const Eigen::Isometry3d X = world.X_world_tcp();
  const Eigen::Vector3d p_grip = X * cfg_.p_tcp_grip;
  const Eigen::Matrix3d R = X.linear();
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  if (have_prev_) {
    v = (p_grip - p_prev_) / dt;
    w = rotation_vector(R * R_prev_.transpose()) / dt;
  }
  p_prev_ = p_grip;
  R_prev_ = R;
  have_prev_ = true;

  const Eigen::Matrix3d R_t = target.R_world_tcp(), R_tp = target_prev.R_world_tcp();
  const Eigen::Vector3d p_t = target.p_world_tcp + R_t * cfg_.p_tcp_grip;
  const Eigen::Vector3d p_tp = target_prev.p_world_tcp + R_tp * cfg_.p_tcp_grip;
  const Eigen::Vector3d v_t = (p_t - p_tp) / dt;
  const Eigen::Vector3d w_t = rotation_vector(R_t * R_tp.transpose()) / dt;

  f_ = clamp_norm(cfg_.stiffness * (p_t - p_grip) + cfg_.damping * (v_t - v), cfg_.max_force);
  tau_ = clamp_norm(cfg_.rot_stiffness * rotation_vector(R_t * R.transpose()) + cfg_.rot_damping * (w_t - w),
                    cfg_.max_torque);
  world.apply_flange_force(f_, p_grip);
  world.apply_flange_torque(tau_);
  apply_elbow(world);
}

void Hand::apply_elbow(world::World& world) {
  if (elbow_body_ == -2) elbow_body_ = world.body_tree().find_body("lwr_link4");
  if (elbow_body_ < 0 || cfg_.elbow_max_force <= 0) return;
  const Eigen::Vector3d S = world.X_world_link_bullet("lwr_link2").translation();
  const Eigen::Vector3d E = world.X_world_link_bullet("lwr_link4").translation();
  const Eigen::Vector3d W = world.X_world_link_bullet("lwr_link6").translation();
  const Eigen::Vector3d u = (W - S).normalized();
  Eigen::Vector3d r = (E - S) - (E - S).dot(u) * u;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - u.z() * u;
  if (r.norm() < 1e-3 || up.norm() < 1e-3) return;  // stretched arm or vertical shoulder-wrist line
  r.normalize();
  up.normalize();
  const Eigen::Vector3d t = u.cross(r);  // direction of increasing swivel angle
  const double phi = std::atan2(r.cross(up).dot(u), r.dot(up));
  double v = 0;
  if (have_elbow_prev_) v = (E - elbow_prev_).dot(t) / world.dt();
  elbow_prev_ = E;
  have_elbow_prev_ = true;
  const double f = std::clamp(cfg_.elbow_stiffness * phi - cfg_.elbow_damping * v, -cfg_.elbow_max_force, cfg_.elbow_max_force);
  const Eigen::Vector3d F = f * t;
  world.apply_body_force(elbow_body_, F);
}

void Hand::step(world::World& world, const HandPath& path) {
  const double t = world.time();
  apply(world, path.at(t), path.at(t - world.dt()));
  world.step();
}

}  // namespace ersa::op
