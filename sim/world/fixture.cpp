#include "world/fixture.hpp"

#include <algorithm>
#include <cmath>

namespace world {

const std::vector<std::string>& fixture_fields(FixtureKind kind) {
  static const std::vector<std::string> area{"size", "line_width"};
  static const std::vector<std::string> container{"size", "rim_height", "wall_thickness", "bottom_thickness"};
  static const std::vector<std::string> marks{"positions", "mark_size", "line_width", "occupied", "occupied_class"};
  switch (kind) {
    case FixtureKind::Area: return area;
    case FixtureKind::Container: return container;
    case FixtureKind::Marks: return marks;
  }
  return area;
}

Eigen::Isometry3d X_world_fixture(const FixtureConfig& f) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(f.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(f.center[0], f.center[1], 0.0);
  return X;
}

namespace {
// A point of the fixture frame in the world. Unturned fixtures add the offset only, so a layout
// given in world coordinates (centre 0, positions absolute) keeps its numbers exactly.
Eigen::Vector3d to_world(const FixtureConfig& f, double x, double y, double z) {
  if (f.yaw == 0.0) return {f.center[0] + x, f.center[1] + y, z};
  return X_world_fixture(f) * Eigen::Vector3d(x, y, z);
}
}  // namespace

Eigen::Vector2d mark_xy(const FixtureConfig& f, std::size_t i) {
  const auto& p = f.positions.at(i);
  return to_world(f, p[0], p[1], 0.0).head<2>();
}

Eigen::Vector3d rim_centre(const FixtureConfig& f) { return {f.center[0], f.center[1], f.rim_height}; }

bool over_footprint(const FixtureConfig& f, const Eigen::Vector3d& p, double margin) {
  const double dx = p.x() - f.center[0], dy = p.y() - f.center[1];
  const double c = std::cos(f.yaw), s = std::sin(f.yaw);
  const double lx = f.yaw == 0.0 ? dx : c * dx + s * dy, ly = f.yaw == 0.0 ? dy : -s * dx + c * dy;
  return std::abs(lx) <= 0.5 * f.size[0] + margin && std::abs(ly) <= 0.5 * f.size[1] + margin;
}

std::array<Eigen::Vector2d, 4> footprint_corners(const FixtureConfig& f) {
  double x0, y0, x1, y1;
  if (f.kind == FixtureKind::Marks) {
    x0 = y0 = 1e9;
    x1 = y1 = -1e9;
    for (const auto& p : f.positions) {
      x0 = std::min(x0, p[0] - 0.5 * f.mark_size), x1 = std::max(x1, p[0] + 0.5 * f.mark_size);
      y0 = std::min(y0, p[1] - 0.5 * f.mark_size), y1 = std::max(y1, p[1] + 0.5 * f.mark_size);
    }
    if (f.positions.empty()) x0 = y0 = x1 = y1 = 0;
  } else {
    const double wt = f.kind == FixtureKind::Container ? f.wall_thickness : 0.0;
    x1 = 0.5 * f.size[0] + wt, y1 = 0.5 * f.size[1] + wt, x0 = -x1, y0 = -y1;
  }
  return {to_world(f, x0, y0, 0).head<2>(), to_world(f, x1, y0, 0).head<2>(), to_world(f, x1, y1, 0).head<2>(),
          to_world(f, x0, y1, 0).head<2>()};
}

std::vector<FixtureBox> fixture_solids(const FixtureConfig& f) {
  std::vector<FixtureBox> out;
  if (f.kind != FixtureKind::Container) return out;
  const double hx = 0.5 * f.size[0], hy = 0.5 * f.size[1], wt = f.wall_thickness, h = f.rim_height;
  const Eigen::Isometry3d X_world_f = X_world_fixture(f);
  // (a + b) + c as the sums are written below: an unturned container's boxes are at exactly the
  // numbers a layout in world coordinates gives.
  auto box = [&](double x0, double x1, double y0, double y1, double z, double sx, double sy, double sz) {
    FixtureBox b;
    if (f.yaw == 0.0) {
      b.X_world_box.translation() = Eigen::Vector3d(f.center[0] + x0 + x1, f.center[1] + y0 + y1, z);
    } else {
      b.X_world_box = X_world_f;
      b.X_world_box.translation() = X_world_f * Eigen::Vector3d(x0 + x1, y0 + y1, z);
    }
    b.size = Eigen::Vector3d(sx, sy, sz);
    out.push_back(b);
  };
  box(0, 0, 0, 0, 0.5 * f.bottom_thickness, 2 * hx, 2 * hy, f.bottom_thickness);
  box(0, 0, hy, 0.5 * wt, 0.5 * h, 2 * (hx + wt), wt, h);
  box(0, 0, -hy, -0.5 * wt, 0.5 * h, 2 * (hx + wt), wt, h);
  box(hx, 0.5 * wt, 0, 0, 0.5 * h, wt, 2 * hy, h);
  box(-hx, -0.5 * wt, 0, 0, 0.5 * h, wt, 2 * hy, h);
  return out;
}

}  // namespace world
