// Robot poses in the paper's sense: the transform world -> TCP ("NSA" frame) plus the tool state.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <optional>

namespace ersa {

enum class ToolState { Open, Closed };

std::string_view to_string(ToolState t);
std::optional<ToolState> tool_state_from_string(std::string_view s);
inline ToolState toggled(ToolState t) { return t == ToolState::Open ? ToolState::Closed : ToolState::Open; }

struct Pose {
  Eigen::Isometry3d X_world_tcp = Eigen::Isometry3d::Identity();
  // Always absolute: relative and object-relative updates carry the tool state they were taught with.
  ToolState tool = ToolState::Open;
};

Pose make_pose(const Eigen::Vector3d& p_world_tcp, const Eigen::Quaterniond& q_world_tcp,
               ToolState tool = ToolState::Open);

// Yaw of a frame about world z: the heading of its x axis projected on the xy plane.
double yaw_of(const Eigen::Matrix3d& R_world_object);

// Wrap an angle to (-pi, pi].
double wrap_angle(double a);

// Distances used by tests and tolerances: translation in metres, rotation angle in radians.
double translation_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double rotation_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace ersa
