#include "ersa/pose.hpp"

#include <cmath>

namespace ersa {

std::string_view to_string(ToolState t) { return t == ToolState::Open ? "open" : "closed"; }

std::optional<ToolState> tool_state_from_string(std::string_view s) {
  if (s == "open") return ToolState::Open;
  if (s == "closed") return ToolState::Closed;
  return std::nullopt;
}

Pose make_pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, ToolState tool) {
  Pose pose;
  pose.X_world_tcp.setIdentity();
  pose.X_world_tcp.linear() = q.normalized().toRotationMatrix();
  pose.X_world_tcp.translation() = p;
  pose.tool = tool;
  return pose;
}

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

double translation_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

double rotation_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::AngleAxisd aa(a.linear().transpose() * b.linear());
  return std::abs(aa.angle());
}

}  // namespace ersa
