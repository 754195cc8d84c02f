#include "ersa/update.hpp"

#include <string>

namespace ersa {

std::string_view to_string(UpdateKind k) {
  switch (k) {
    case UpdateKind::Absolute: return "absolute";
    case UpdateKind::Relative: return "relative";
    case UpdateKind::RelativeToObject: return "relative_to_object";
    case UpdateKind::Save: return "save";
    case UpdateKind::Restore: return "restore";
  }
  return "?";
}

std::optional<UpdateKind> update_kind_from_string(std::string_view s) {
  for (auto k : {UpdateKind::Absolute, UpdateKind::Relative, UpdateKind::RelativeToObject, UpdateKind::Save,
                 UpdateKind::Restore}) {
    if (to_string(k) == s) return k;
  }
  return std::nullopt;
}

Expected<Pose> apply_update(const Update& u, const Pose& p_a, PoseVariables& d,
                            const std::optional<Eigen::Isometry3d>& X_world_object) {
  switch (u.kind) {
    case UpdateKind::Absolute:
      return u.p_bar;
    case UpdateKind::Relative:
      return Pose{p_a.X_world_tcp * u.p_bar.X_world_tcp, u.p_bar.tool};
    case UpdateKind::RelativeToObject:
      if (!X_world_object) return make_error("relative-to-object update without an object pose (p_b)");
      return Pose{*X_world_object * u.p_bar.X_world_tcp, u.p_bar.tool};
    case UpdateKind::Save:
    case UpdateKind::Restore: {
      if (u.variable < 1 || u.variable > static_cast<int>(d.size())) {
        return make_error("pose variable index " + std::to_string(u.variable) + " outside 1.." +
                          std::to_string(d.size()));
      }
      auto& d_k = d[static_cast<size_t>(u.variable - 1)];
      if (u.kind == UpdateKind::Save) {
        d_k = p_a;
        return p_a;
      }
      if (!d_k) return make_error("restore of pose variable " + std::to_string(u.variable) + " which is not set");
      return *d_k;
    }
  }
  return make_error("unknown update kind");
}

}  // namespace ersa
