// The update u^{q,sigma} of a transition, in the paper's five forms.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "ersa/expected.hpp"
#include "ersa/pose.hpp"

namespace ersa {

enum class UpdateKind {
  Absolute,          // (p_bar, d)
  Relative,          // (p_a * p_bar, d)
  RelativeToObject,  // (p_b * p_bar, d); not for s0 or epsilon
  Save,              // (p_a, d with d_k <- p_a)
  Restore,           // (d_k, d)
};

std::string_view to_string(UpdateKind k);
std::optional<UpdateKind> update_kind_from_string(std::string_view s);

struct Update {
  UpdateKind kind = UpdateKind::Relative;
  // p_bar for the three move forms. Its tool state is the absolute tool state after the move.
  Pose p_bar;
  int variable = 0;  // k, 1-based, for Save and Restore

  static Update absolute(const Pose& p) { return {UpdateKind::Absolute, p, 0}; }
  static Update relative(const Pose& p) { return {UpdateKind::Relative, p, 0}; }
  static Update relative_to_object(const Pose& p) { return {UpdateKind::RelativeToObject, p, 0}; }
  static Update save(int k) { return {UpdateKind::Save, Pose{}, k}; }
  static Update restore(int k) { return {UpdateKind::Restore, Pose{}, k}; }
  // The GRIPPER command: a relative move by identity with the tool state set to `tool`.
  static Update tool(ToolState tool) { return {UpdateKind::Relative, Pose{Eigen::Isometry3d::Identity(), tool}, 0}; }

  bool moves_robot() const { return kind != UpdateKind::Save; }
  bool is_identity_relative() const {
    return kind == UpdateKind::Relative && p_bar.X_world_tcp.isApprox(Eigen::Isometry3d::Identity(), 1e-12);
  }
};

// Pose variables d = (d_1 .. d_n); unset variables are empty.
using PoseVariables = std::vector<std::optional<Pose>>;

// Applies u to (p_a, d, p_b): returns the new pose and updates d in place. Errors: restore of a
// variable that is not set, k outside 1..n, object-relative without an object pose.
Expected<Pose> apply_update(const Update& u, const Pose& p_a, PoseVariables& d,
                            const std::optional<Eigen::Isometry3d>& X_world_object);

}  // namespace ersa
