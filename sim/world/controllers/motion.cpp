#include "world/controllers/motion.hpp"

#include <cmath>

#include "robot/inverse_kinematics.hpp"
#include "world/world.hpp"

namespace world {

const char* to_string(MoveStatus s) {
  switch (s) {
    case MoveStatus::Reached: return "reached";
    case MoveStatus::Unreachable: return "unreachable";
    case MoveStatus::Collision: return "collision";
    case MoveStatus::Timeout: return "timeout";
  }
  return "?";
}

namespace {
bool colliding(const World& w, double threshold) {
  for (const auto& c : w.contacts()) {
    if (c.normal_force < threshold) continue;
    if (c.other == BodyKind::Table || c.other == BodyKind::Container) return true;
    if (c.other == BodyKind::Object && !c.pad) return true;
  }
  return false;
}
}  // namespace

MoveResult move_to(World& w, const Eigen::Isometry3d& X_world_tcp_target, const MoveOptions& opt) {
  MoveResult r;
  const auto& model = w.robot_model();
  ersa::robot::RobotData data(model);
  const Eigen::Isometry3d X_base_target = w.X_world_base().inverse() * X_world_tcp_target;
  const auto ik = ersa::robot::solve_ik(model, data, X_base_target, w.q());
  if (!ik.ok()) {
    r.status = MoveStatus::Unreachable;
    r.message = ik.message();
    const auto err = ersa::robot::pose_error(w.X_world_tcp(), X_world_tcp_target);
    r.position_error = err.position;
    r.orientation_error = err.orientation;
    return r;
  }
  const double t_start = w.time();
  const auto& cfg = w.arm().config();
  const Vector7d v = opt.speed_fraction * model.velocity_limits();
  const Vector7d a = cfg.accel_fraction * cfg.a_max;
  double min_T = 0.05;
  if (opt.max_tcp_speed > 0) {
    const double dist = (X_world_tcp_target.translation() - w.X_world_tcp().translation()).norm();
    min_T = std::max(min_T, 1.875 * dist / opt.max_tcp_speed);  // min-jerk peak speed 1.875 d / T
  }
  w.set_joint_friction_enabled(false);
  w.arm().follow(JointTrajectory::plan(w.q(), ik.q, v, a, w.time(), min_T));
  const double t_end = w.arm().trajectory().t_end();
  while (true) {
    w.step();
    if (opt.stop_on_collision && colliding(w, opt.collision_force)) {
      w.arm_hold();
      r.status = MoveStatus::Collision;
      r.message = "contact with the cell while moving";
      break;
    }
    if (w.time() >= t_end) {
      const auto err = ersa::robot::pose_error(w.X_world_tcp(), X_world_tcp_target);
      if (err.position <= opt.position_tolerance && err.orientation <= opt.orientation_tolerance && w.qd().norm() < 1e-2) {
        r.status = MoveStatus::Reached;
        break;
      }
      if (w.time() >= t_end + opt.settle_timeout) {
        r.status = MoveStatus::Timeout;
        r.message = "did not settle at the target";
        break;
      }
    }
  }
  const auto err = ersa::robot::pose_error(w.X_world_tcp(), X_world_tcp_target);
  r.position_error = err.position;
  r.orientation_error = err.orientation;
  r.duration = w.time() - t_start;
  return r;
}

bool actuate_gripper(World& w, bool close, double timeout) {
  w.set_gripper(close ? ersa::ToolState::Closed : ersa::ToolState::Open);
  const double t0 = w.time();
  double last = w.finger_opening();
  int still = 0;
  while (w.time() - t0 < timeout) {
    w.step();
    const double now = w.finger_opening();
    still = std::abs(now - last) < 1e-6 ? still + 1 : 0;  // < 1 mm/s for 50 ms
    last = now;
    if (still >= 50) break;
  }
  if (close) return w.held_object() >= 0;
  return w.finger_opening() > 0.08;
}

}  // namespace world
