#include "robot/kinematics.hpp"

#include <cmath>

namespace ersa::robot {

namespace {
void load(KDL::JntArray& out, const Vector7d& q) {
  for (int k = 0; k < 7; ++k) out(k) = q[k];
}

Eigen::Isometry3d to_eigen(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p[r];
  }
  return X;
}
}  // namespace

Eigen::Isometry3d X_base_flange(const RobotModel& model, RobotData& data, const Vector7d& q) {
  load(data.q, q);
  data.fk.JntToCart(data.q, data.frame, data.flange_segment);
  return to_eigen(data.frame);
}

Eigen::Isometry3d X_base_tcp(const RobotModel& model, RobotData& data, const Vector7d& q) {
  return X_base_flange(model, data, q) * model.X_flange_tcp();
}

Eigen::Isometry3d X_base_camera(const RobotModel& model, RobotData& data, const Vector7d& q) {
  return X_base_flange(model, data, q) * model.X_flange_camera();
}

void tcp_jacobian(const RobotModel& model, RobotData& data, const Vector7d& q, Matrix67d& J_base_tcp) {
  load(data.q, q);
  // The chain ends at the TCP, so KDL's reference point is already the TCP origin.
  data.jacobian.JntToJac(data.q, data.J);
  J_base_tcp = data.J.data;
}

void link_poses(const RobotModel& model, RobotData& data, const Vector7d& q, double finger) {
  const auto& links = model.links();
  const auto& joints = model.joints();
  const auto& arm = model.arm_joints();
  auto joint_q = [&](int j) {
    for (int k = 0; k < 7; ++k)
      if (arm[k] == j) return q[k];
    for (int f : model.finger_joints())
      if (f == j) return finger;
    if (joints[j].mimic) {
      const Mimic& m = *joints[j].mimic;
      for (int f : model.finger_joints())
        if (f == m.joint) return m.multiplier * finger + m.offset;
    }
    return 0.0;
  };
  // Links are stored parents first, so one pass suffices.
  for (size_t l = 0; l < links.size(); ++l) {
    const int j = links[l].parent_joint;
    if (j < 0) {
      data.X_base_link[l] = Eigen::Isometry3d::Identity();
      continue;
    }
    data.X_base_link[l] = data.X_base_link[joints[j].parent_link] * joint_transform(joints[j], joint_q(j));
  }
  // Express everything relative to the base link (which need not be the URDF root).
  const Eigen::Isometry3d X_base_root = data.X_base_link[model.base_link()].inverse();
  if (!X_base_root.isApprox(Eigen::Isometry3d::Identity()))
    for (auto& X : data.X_base_link) X = X_base_root * X;
}

PoseError pose_error(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_target) {
  PoseError e;
  e.position = (X.translation() - X_target.translation()).norm();
  e.orientation = Eigen::AngleAxisd(X_target.linear().transpose() * X.linear()).angle();
  return e;
}

}  // namespace ersa::robot
