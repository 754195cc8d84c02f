#include "operator/program_compare.hpp"

#include <algorithm>

#include "ersa/pose.hpp"

namespace ersa::op {

CompareReport compare_programs(const Program& a, const Program& b, const CompareTolerance& tol) {
  CompareReport r;
  auto diff = [&](std::string s) { r.differences.push_back(std::move(s)); };
  bool structure = true, poses = true;
  if (a.states().size() != b.states().size()) structure = false, diff("states: " + std::to_string(a.states().size()) + " vs " + std::to_string(b.states().size()));
  if (a.transitions().size() != b.transitions().size())
    structure = false, diff("transitions: " + std::to_string(a.transitions().size()) + " vs " + std::to_string(b.transitions().size()));
  if (a.inputs().size() != b.inputs().size()) structure = false, diff("inputs: " + std::to_string(a.inputs().size()) + " vs " + std::to_string(b.inputs().size()));
  if (a.variables() != b.variables()) structure = false, diff("variables differ");
  if (a.initial_state() != b.initial_state()) structure = false, diff("initial state differs");
  for (std::size_t i = 0; i < std::min(a.inputs().size(), b.inputs().size()); ++i) {
    const auto& ca = a.inputs()[i].conditions;
    const auto& cb = b.inputs()[i].conditions;
    if (ca.size() != cb.size() || (!ca.empty() && ca[0].object_class != cb[0].object_class))
      structure = false, diff("input " + b.inputs()[i].name + ": other condition");
  }
  // The transition that created a state (its first incoming one) decides where it was taught.
  std::vector<int> created_by(b.states().size(), -1);
  for (std::size_t k = 0; k < b.transitions().size(); ++k) {
    int& c = created_by[std::size_t(b.transitions()[k].to)];
    if (c < 0) c = int(k);
  }
  for (std::size_t i = 0; i < std::min(a.states().size(), b.states().size()); ++i) {
    const auto& sa = a.states()[i];
    const auto& sb = b.states()[i];
    if (tol.skip_taught_position.count(sb.name) || !sa.taught_position || !sb.taught_position) continue;
    if (tol.world_fixed_positions_only &&
        (created_by[i] < 0 || b.transitions()[std::size_t(created_by[i])].update.kind != UpdateKind::Absolute))
      continue;
    const double e = (*sa.taught_position - *sb.taught_position).norm();
    r.max_position_error_m = std::max(r.max_position_error_m, e);
    if (e > tol.position_m) poses = false, diff("state " + sb.name + " taught " + std::to_string(1000 * e) + " mm away");
  }
  for (std::size_t i = 0; i < std::min(a.transitions().size(), b.transitions().size()); ++i) {
    const Transition& x = a.transitions()[i];
    const Transition& y = b.transitions()[i];
    const std::string what = b.describe_transition(static_cast<TransitionId>(i));
    if (x.from != y.from || x.to != y.to) structure = false, diff(what + ": other states");
    if (!(x.input == y.input)) structure = false, diff(what + ": other input");
    if (x.update.kind != y.update.kind) structure = false, diff(what + ": other update kind");
    if (x.update.variable != y.update.variable) structure = false, diff(what + ": other variable");
    if (y.update.kind == UpdateKind::Save || y.update.kind == UpdateKind::Restore) continue;
    if (x.update.p_bar.tool != y.update.p_bar.tool) poses = false, diff(what + ": other tool state");
    Eigen::Isometry3d Y = y.update.p_bar.X_world_tcp;
    if (tol.heading_rad != 0.0) {
      Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
      H.linear() = Eigen::AngleAxisd(tol.heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      Y = y.update.kind == UpdateKind::Relative ? Eigen::Isometry3d(H.inverse() * Y * H) : Eigen::Isometry3d(Y * H);
    }
    const double dp = translation_distance(x.update.p_bar.X_world_tcp, Y);
    const double da = rotation_distance(x.update.p_bar.X_world_tcp, Y);
    r.max_position_error_m = std::max(r.max_position_error_m, dp);
    r.max_angle_error_rad = std::max(r.max_angle_error_rad, da);
    if (dp > tol.position_m || da > tol.angle_rad)
      poses = false, diff(what + ": pose off by " + std::to_string(1000 * dp) + " mm, " + std::to_string(da) + " rad");
  }
  r.same_structure = structure;
  r.poses_within_tolerance = poses;
  return r;
}

}  // namespace ersa::op
